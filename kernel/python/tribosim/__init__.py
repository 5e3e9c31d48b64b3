"""tribosim: contact, flash temperature, friction and mild wear of rough, boundary-lubricated
contacts. The Python interface of the kernel: load, validate and run workflows as `tribosim run`
does, read run folders, and write wear and friction laws in Python (docs/python.md)."""
import atexit as _atexit
import datetime as _datetime
import json as _json
import os as _os
import pathlib as _pathlib

from . import _location
from . import _tribosim
from ._plugins import (boolean, body, file, integer, number, number_list, plugin_info, plugin_markdown, plugins,
                       register_plugin, string, unregister_plugin)
from ._results import Run, RunError, read_run
from ._tribosim import Body, ConvergenceError, Context, Grid, InputError, Material, ParameterError, Scene

__all__ = ["Workflow", "load", "validate", "run", "read_run", "Run", "RunError", "InputError", "ParameterError",
           "ConvergenceError", "register_plugin", "unregister_plugin", "plugins", "plugin_info", "plugin_markdown", "number",
           "integer", "boolean", "string", "number_list", "body", "file", "Grid", "Material", "Body", "Scene",
           "Context"]


def _plugin_directories():
    """TRIBOSIM_PLUGIN_PATH (':'-separated), then the plugin folder of this build or install tree,
    the same order as the CLI."""
    directories = [d for d in _os.environ.get("TRIBOSIM_PLUGIN_PATH", "").split(":") if d]
    plugin_dir = _location.PLUGIN_DIR
    if _location.RELATIVE:
        plugin_dir = _os.path.normpath(_os.path.join(_os.path.dirname(__file__), plugin_dir))
    directories.append(plugin_dir)
    return directories


_tribosim._init(_plugin_directories())
# Python plugins are released while the interpreter still runs.
_atexit.register(_tribosim._clear_in_process)


def _overrides(set):
    """`set` as [(path, value)]: a dict {path: value} or "PATH=VALUE" strings as `--set` takes."""
    if set is None:
        return []
    if isinstance(set, dict):
        return [(str(path), value) for path, value in set.items()]
    if isinstance(set, str):
        set = [set]
    return [_tribosim._parse_override(item) if isinstance(item, str) else tuple(item) for item in set]


class Workflow:
    """A workflow: a JSON file, or a dict (relative paths in it resolve against `base_dir`,
    default the current folder), with `--set` overrides."""

    def __init__(self, source, set=None, base_dir=None, name="workflow"):
        if isinstance(source, Workflow):
            self.path, self.document, self.overrides = source.path, source.document, list(source.overrides)
        elif isinstance(source, dict):
            folder = _pathlib.Path(base_dir) if base_dir is not None else _pathlib.Path.cwd()
            self.path = folder.absolute() / (name + ".json")
            self.document = _json.loads(_json.dumps(source))  # a copy, checked to be JSON
            self.overrides = []
        else:
            self.path = _pathlib.Path(source)
            if not self.path.is_file():
                raise InputError(f"{self.path}: no such workflow file")
            self.document = None
            self.overrides = []
        self.overrides += _overrides(set)

    def set(self, path, value):
        """Adds an override (as `--set path=value`); returns the workflow."""
        self.overrides.append((str(path), value))
        return self

    def raw(self):
        """The document as given (before overrides and parameter substitution)."""
        if self.document is not None:
            return self.document
        with open(self.path) as handle:
            return _json.load(handle)

    def validate(self):
        """Every check of `tribosim validate`; raises InputError naming the key. Returns the nodes
        [{id, plugin, kind, run, reason}] (run False: pruned, and why)."""
        return _tribosim._validate(str(self.path), self.document, self.overrides)

    def run(self, out=None, threads=1, progress=None, force=False, quiet=True, log_level="info"):
        """Runs it as `tribosim run` does; see tribosim.run."""
        return run(self, out=out, threads=threads, progress=progress, force=force, quiet=quiet,
                   log_level=log_level)

    def __repr__(self):
        return f"Workflow({str(self.path)!r}, {len(self.overrides)} override(s))"


def load(source, set=None, base_dir=None):
    """A Workflow from a file path or a dict."""
    return Workflow(source, set=set, base_dir=base_dir)


def validate(workflow, set=None):
    """Validates a workflow (path, dict or Workflow) as `tribosim validate`; returns its nodes."""
    return Workflow(workflow, set=set).validate()


def _default_out(workflow):
    stem = _pathlib.Path(workflow.path).stem
    base = _pathlib.Path("runs") / f"{stem}-{_datetime.datetime.now().strftime('%Y%m%d-%H%M%S')}"
    out, n = base, 1
    while out.exists():
        out, n = base.with_name(f"{base.name}-{n}"), n + 1
    return out


def run(workflow, out=None, set=None, threads=1, progress=None, force=False, quiet=True, log_level="info"):
    """Runs a workflow (path, dict or Workflow) into the run folder `out` (default
    runs/<stem>-<timestamp>) exactly as `tribosim run` does, and returns the Run read from it.

    threads: as --threads (FFT threads of a single run; parallel points of a sweep).
    progress: called with a dict per finished increment of a single run
        ({"event": "increment", "increment": i, "total": n}) and per finished sweep point or
        variant ({"event": "point", "name", "status", "seconds"}).
    The GIL is released while the kernel runs (Python plugins take it for their calls).
    Raises InputError (bad input, naming the key) and RunError (a run that failed: its partial
    folder is kept as <out>.failed-<pid>). A run that did not converge returns its Run with
    status "not_converged", as the CLI writes it with exit code 3.
    """
    workflow = Workflow(workflow, set=set)
    workflow.validate()
    out = _pathlib.Path(out) if out is not None else _default_out(workflow)
    if out.exists() and not force:
        raise InputError(f"{out}: the run folder exists; give force=True to replace it")
    code, error = _tribosim._run(str(workflow.path), workflow.document, workflow.overrides, str(out), bool(force),
                          int(threads), bool(quiet), str(log_level), progress)
    if code == 1:
        kept = out.with_name(f"{out.name}.failed-{_os.getpid()}")
        reason = (kept / "INCOMPLETE").read_text().strip() if (kept / "INCOMPLETE").is_file() else error
        raise RunError(reason or "the run failed (see its log)", kept if kept.exists() else None)
    if code == 2:
        summary = out / "summary.json"
        if summary.is_file():
            error = _json.loads(summary.read_text()).get("message", error)
        raise InputError(error or f"{workflow.path}: bad input")
    return Run(out)
