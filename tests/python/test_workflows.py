"""Loading, validating, running workflows and reading run folders through the Python package."""
import json
import subprocess

import numpy as np
import pytest

import tribosim
import tribosim.laws
from conftest import PAPER_C, SMALL, small


def test_run_matches_the_cli_summary(cli, tmp_path):
    # the same workflow file and overrides through `tribosim run` and tribosim.run: the same numbers
    overrides = {f"parameters.{k}": v for k, v in SMALL.items()}
    document = json.loads(PAPER_C.read_text())
    document.pop("sweep")
    workflow_file = tmp_path / "paper_c.json"
    workflow_file.write_text(json.dumps(document))
    sets = [arg for path, value in overrides.items() for arg in ("--set", f"{path}={json.dumps(value)}")]
    subprocess.run([cli, "run", str(workflow_file), "--out", str(tmp_path / "cli"), "--quiet", *sets], check=True,
                   capture_output=True)
    cli_run = tribosim.read_run(tmp_path / "cli")
    py_run = tribosim.run(workflow_file, out=tmp_path / "py", set=overrides)
    assert cli_run.status == py_run.status == "ok"
    # the same code; FFTW may pick other (measured) plans in another process: agreement to
    # rounding, amplified by the iterative contact solver (tolerance 1e-6)
    assert py_run.scalars.keys() == cli_run.scalars.keys()
    for name, value in cli_run.scalars.items():
        if name.endswith(".residual"):  # the solver's residual: below its tolerance in both
            assert max(value, py_run.scalars[name]) < 1e-6, name
        else:
            assert py_run.scalars[name] == pytest.approx(value, rel=1e-9, abs=1e-300), name
    assert py_run.summary["nodes_run"] == cli_run.summary["nodes_run"]
    assert py_run.summary["nodes_skipped"] == cli_run.summary["nodes_skipped"]
    assert py_run.summary["increments"] == cli_run.summary["increments"] == SMALL["increments"]
    assert list(py_run.series.columns) == list(cli_run.series.columns)
    for column in cli_run.series.columns:
        py_values, cli_values = py_run.series[column].to_numpy(), cli_run.series[column].to_numpy()
        if column.endswith(".residual"):
            assert max(py_values.max(), cli_values.max()) < 1e-6, column
        else:
            assert np.allclose(py_values, cli_values, rtol=1e-9, atol=0), column
    for name in ("pressure", "temperature.pin", "wear_depth.pin"):
        expected = cli_run.field(name)
        assert np.max(np.abs(py_run.field(name) - expected)) <= 1e-9 * np.max(np.abs(expected)), name


def test_fields_are_arrays_of_the_grid_shape(paper_c, tmp_path):
    result = tribosim.run(paper_c, out=tmp_path / "run")
    n = SMALL["grid_points"]
    pressure = result.field("pressure")
    assert isinstance(pressure, np.ndarray) and pressure.shape == (n, n) and pressure.dtype == np.float64
    assert isinstance(pressure, np.memmap)  # read from the run folder without a copy
    # the pressure carries the load of the last increment on the strip of the cylinder that the
    # line-contact grid holds (load x grid width / contact length)
    strip = n * SMALL["pixel_size"] / paper_c["nodes"]["contact"]["params"]["contact_length"]
    load = result.series["contact.load"].iloc[-1]
    cell = SMALL["pixel_size"] ** 2
    assert pressure.sum() * cell == pytest.approx(load * strip, rel=1e-6)
    assert set(result.fields) == {"pressure", "temperature.pin", "wear_depth.pin"}


def test_series_without_pandas_is_a_dict_of_arrays(paper_c, tmp_path, monkeypatch):
    result = tribosim.run(paper_c, out=tmp_path / "run")
    frame = result.series
    monkeypatch.setattr(tribosim._results, "_pandas", None)
    arrays = result.series
    assert isinstance(arrays, dict) and set(arrays) == set(frame.columns)
    for column in frame.columns:
        assert np.array_equal(arrays[column], frame[column].to_numpy())


def test_bad_key_raises_an_error_naming_it(paper_c):
    paper_c["nodes"]["contact"]["params"]["tolerence"] = 1e-6
    with pytest.raises(tribosim.InputError, match=r"nodes\.contact\.params\.tolerence.*did you mean 'tolerance'"):
        tribosim.validate(paper_c)
    with pytest.raises(tribosim.InputError, match=r"scene\.grid\.points\.0: unknown parameter 'grid_point' "
                                                  r"\(did you mean 'grid_points'\?\)"):
        tribosim.run(small(PAPER_C), set={"scene.grid.points": ["$grid_point", 48]})


def test_out_of_range_parameter_of_a_python_plugin_is_named(paper_c):
    paper_c["nodes"]["wear"] = {"plugin": "wear.py_archard", "params": {"coefficient": -1.0, "body": "pin"}}
    with pytest.raises(tribosim.InputError, match=r"nodes\.wear\.params\.coefficient"):
        tribosim.validate(paper_c)
    paper_c["nodes"]["wear"]["params"] = {"coefficient": 1e-15, "body": "pin", "spilt": 1.0}
    with pytest.raises(tribosim.InputError, match=r"nodes\.wear\.params\.spilt.*did you mean 'split'"):
        tribosim.validate(paper_c)


def test_overrides_as_set_strings_and_validate_lists_nodes(paper_c):
    workflow = tribosim.load(paper_c, set=["parameters.load=300"]).set("parameters.speed", 2.0)
    nodes = {node["id"]: node for node in workflow.validate()}
    assert nodes["wear"]["plugin"] == "wear.archard" and nodes["wear"]["run"]
    assert workflow.overrides == [("parameters.load", 300), ("parameters.speed", 2.0)]


def test_progress_is_told_every_increment(paper_c, tmp_path):
    events = []
    tribosim.run(paper_c, out=tmp_path / "run", progress=events.append)
    assert [e["increment"] for e in events] == list(range(1, SMALL["increments"] + 1))
    assert {e["total"] for e in events} == {SMALL["increments"]}


def test_existing_folder_is_refused_without_force(paper_c, tmp_path):
    tribosim.run(paper_c, out=tmp_path / "run")
    with pytest.raises(tribosim.InputError, match="exists"):
        tribosim.run(paper_c, out=tmp_path / "run")
    assert tribosim.run(paper_c, out=tmp_path / "run", force=True).status == "ok"


def test_plugins_and_their_schemas():
    names = tribosim.plugins()
    assert "wear.archard" in names and "wear.py_archard" in names
    archard = tribosim.plugin_info("wear.archard")
    python = tribosim.plugin_info("wear.py_archard")
    assert not archard["in_process"] and python["in_process"]
    units = {p["name"]: p.get("unit") for p in python["parameters"]}
    assert units["coefficient"] == "m^2/N" and units["split"] == "1" and units["track_length"] == "m"
    # the Python law has wear.archard's parameters, without the coefficient node
    assert {p["name"] for p in archard["parameters"]} - set(units) == {"coefficient_node"}
    # the README table of the Python law, generated from its schema as for a C++ plugin
    table = tribosim.plugin_markdown("wear.py_archard")
    assert "| `coefficient` | number | m^2/N | `0` | >= 0 |" in table and "| `body` | body |" in table
    with pytest.raises(tribosim.InputError, match="provided by"):
        tribosim.register_plugin("wear.archard", tribosim.laws.ArchardWear)


def test_the_gil_is_released_while_the_kernel_runs(paper_c, tmp_path):
    # a Python thread counts while the kernel runs in the main thread: it can only advance
    # between two increments if the run does not hold the GIL
    import threading
    import time
    count, stop, seen = [0], threading.Event(), []

    def counter():
        while not stop.is_set():
            count[0] += 1
            time.sleep(0.0005)

    thread = threading.Thread(target=counter)
    paper_c["parameters"]["grid_points"] = 96
    thread.start()
    try:
        tribosim.run(paper_c, out=tmp_path / "run", progress=lambda event: seen.append(count[0]))
    finally:
        stop.set()
        thread.join()
    assert len(seen) == SMALL["increments"]
    # about 50 counts per increment (tens of ms) here; with the GIL held at most one per increment
    # (the thread could only take it while the progress callback runs)
    assert seen[-1] - seen[0] >= 5 * (SMALL["increments"] - 1)
