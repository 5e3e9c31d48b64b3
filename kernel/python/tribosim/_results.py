"""Run folders as written by `tribosim run`: summary.json, series.csv, fields/*.npy, sweep tables."""
import csv as _csv
import json as _json
import pathlib as _pathlib
import re as _re

import numpy as _np

try:
    import pandas as _pandas
except ImportError:  # series come back as a dict of numpy arrays
    _pandas = None


class RunError(RuntimeError):
    """A run that failed (exit code 1 of the CLI); `folder` is its kept partial folder."""

    def __init__(self, message, folder=None):
        super().__init__(message)
        self.folder = folder


def _read_csv(path):
    if _pandas is not None:
        return _pandas.read_csv(path, float_precision="round_trip")  # the numbers exactly as written
    with open(path, newline="") as handle:
        rows = list(_csv.reader(handle))
    columns = {}
    for index, name in enumerate(rows[0]):
        values = [row[index] if index < len(row) else "" for row in rows[1:]]
        try:
            columns[name] = _np.array([float(v) if v != "" else _np.nan for v in values])
        except ValueError:
            columns[name] = _np.array(values, dtype=object)
    return columns


def _safe_name(quantity):
    return _re.sub(r"[^A-Za-z0-9_.\-]", "_", quantity)


class Run:
    """An existing run folder. Fields are memory-mapped .npy files (no copy), shape (nx, ny), or
    (nz, nx, ny) for a volume field."""

    def __init__(self, path):
        self.path = _pathlib.Path(path)
        if not self.path.is_dir():
            raise FileNotFoundError(f"{self.path}: no such run folder")
        summary = self.path / "summary.json"
        self.summary = _json.loads(summary.read_text()) if summary.is_file() else {}

    @property
    def status(self):
        """"ok", "not_converged", "bad_input" or "failed" of a single run; of a sweep or variants
        run (no summary.json): "ok" when the folder is complete."""
        if self.summary:
            return self.summary.get("status")
        return "incomplete" if (self.path / "INCOMPLETE").exists() else "ok"

    @property
    def message(self):
        return self.summary.get("message", "")

    @property
    def scalars(self):
        """Final scalars {"<node>.<quantity>": value}."""
        return dict(self.summary.get("scalars", {}))

    @property
    def workflow(self):
        """The resolved workflow the run used (workflow.json)."""
        return _json.loads((self.path / "workflow.json").read_text())

    @property
    def series(self):
        """series.csv: a pandas DataFrame (a dict of numpy arrays without pandas)."""
        return self.table("series.csv")

    def table(self, name):
        """Any CSV of the folder: series.csv, cycles.csv, sweep.csv, transition.csv,
        evaluations.csv, variants.csv."""
        path = self.path / name
        if not path.is_file():
            raise FileNotFoundError(f"{path}: no such table in the run folder")
        return _read_csv(path)

    def field(self, name):
        """A field written at the end (outputs.fields), memory-mapped read-only."""
        path = self.path / "fields" / (_safe_name(name) + ".npy")
        if not path.is_file():
            known = ", ".join(sorted(self.fields)) or "none"
            raise KeyError(f"{name}: no such field in {self.path / 'fields'} (fields: {known})")
        return _np.load(path, mmap_mode="r")

    @property
    def fields(self):
        """{file stem: memory-mapped array} of every .npy file under fields/."""
        folder = self.path / "fields"
        if not folder.is_dir():
            return {}
        return {p.stem: _np.load(p, mmap_mode="r") for p in sorted(folder.glob("*.npy"))}

    @property
    def points(self):
        """The run folders of a sweep's points or of variants, {name: Run}."""
        found = {}
        for sub in ("points", "variants"):
            folder = self.path / sub
            if folder.is_dir():
                for summary in sorted(folder.rglob("summary.json")):
                    found[str(summary.parent.relative_to(folder))] = Run(summary.parent)
        return found

    def __repr__(self):
        return f"Run({str(self.path)!r}, status={self.status!r})"


def read_run(path):
    """The Run of an existing run folder."""
    return Run(path)
