"""Wear and friction laws written in Python, run by the kernel like the C++ plugins."""
import copy

import numpy as np
import pytest

import tribosim
from conftest import SMALL, with_plugin


def coupled_with_wear(document):
    """Paper D with the wear node inside the contact-thermal-friction group."""
    document = copy.deepcopy(document)
    group = document["loop"]["coupling"][0]
    group["nodes"].append("wear")
    return document


def test_python_archard_reproduces_wear_archard_bit_for_bit(paper_c, tmp_path):
    cxx = tribosim.run(paper_c, out=tmp_path / "cxx")
    py = tribosim.run(with_plugin(paper_c, "wear", "wear.py_archard"), out=tmp_path / "py")
    # the pin does not move: dh = k p dS cell by cell, the same operations in the same order
    assert np.array_equal(py.field("wear_depth.pin"), cxx.field("wear_depth.pin"))
    assert py.field("wear_depth.pin").max() > 0
    for name in ("wear.wear_volume", "wear.max_wear_depth", "contact.max_pressure", "thermal.max_temperature"):
        assert py.scalars[name] == pytest.approx(cxx.scalars[name], rel=1e-14, abs=0), name


def test_python_archard_splits_and_spreads_like_wear_archard(paper_c, tmp_path):
    # half of the wear to the moving disk: spread uniformly along its track (Paper C eq. 26)
    params = {"coefficient": "$wear_coefficient", "body": "pin", "split": 0.5}
    paper_c["nodes"]["wear"]["params"] = params
    paper_c["outputs"]["fields"].append({"name": "wear_depth.disk", "at": "last"})
    cxx = tribosim.run(paper_c, out=tmp_path / "cxx")
    py = tribosim.run(with_plugin(paper_c, "wear", "wear.py_archard"), out=tmp_path / "py")
    # the disk's line sums are added in another order than Eigen's (1e-16), and the worn disk feeds
    # back into the next contact solve (CG to 1e-6): agreement to 1e-10 of the largest depth
    for name in ("wear_depth.pin", "wear_depth.disk"):
        expected = cxx.field(name)
        assert np.max(np.abs(py.field(name) - expected)) <= 1e-10 * expected.max(), name
    disk = py.field("wear_depth.disk")
    assert np.ptp(disk, axis=0).max() <= 1e-15 * disk.max()  # uniform along x
    # the volume is split in half: sum of the depths times the cell area
    cell = SMALL["pixel_size"] ** 2
    assert disk.sum() * cell == pytest.approx(py.field("wear_depth.pin").sum() * cell, rel=1e-12)


def test_accumulated_wear_is_not_double_counted_in_a_coupled_group(paper_d, tmp_path):
    coupled = coupled_with_wear(paper_d)
    cxx = tribosim.run(coupled, out=tmp_path / "cxx")
    py = tribosim.run(with_plugin(coupled, "wear", "wear.py_archard"), out=tmp_path / "py")
    assert cxx.status == py.status == "ok"
    group = py.summary["convergence"]["coupling.0"]
    assert group["total_iterations"] > py.summary["increments"]  # the group ran the wear node again
    assert py.summary["node_stats"]["wear"]["runs"] == group["total_iterations"]
    assert np.max(np.abs(py.field("wear_depth.pin") - cxx.field("wear_depth.pin"))) <= 1e-14 * cxx.field(
        "wear_depth.pin").max()
    assert py.scalars["wear.wear_volume"] == pytest.approx(cxx.scalars["wear.wear_volume"], rel=1e-12)
    # Archard's global law W = k sum_i F_i dS_i (Paper C eq. 25): each increment counted once; F
    # the load on the strip of the cylinder that the line-contact grid holds
    strip = SMALL["grid_points"] * SMALL["pixel_size"] / paper_d["nodes"]["contact"]["params"]["contact_length"]
    series = py.series
    sliding = np.diff(np.concatenate([[0.0], series["sliding_distance"].to_numpy()]))
    k = paper_d["parameters"]["wear_coefficient"]
    expected = k * strip * np.sum(series["contact.load"].to_numpy() * sliding)
    assert py.scalars["wear.wear_volume"] == pytest.approx(expected, rel=1e-5)  # contact tolerance 1e-6
    cell = SMALL["pixel_size"] ** 2
    assert py.field("wear_depth.pin").sum() * cell == pytest.approx(expected, rel=1e-5)


def test_python_friction_law_in_a_coupled_group_matches_the_cxx_law(paper_d, tmp_path):
    cxx = tribosim.run(paper_d, out=tmp_path / "cxx")
    py = tribosim.run(with_plugin(paper_d, "friction", "friction.py_thermal_switch"), out=tmp_path / "py")
    assert cxx.status == py.status == "ok"
    assert py.summary["convergence"]["coupling.0"]["total_iterations"] == \
        cxx.summary["convergence"]["coupling.0"]["total_iterations"]
    for name in ("criterion.friction_above", "friction.mean_friction", "thermal.max_temperature",
                 "wear.wear_volume"):
        if name in cxx.scalars:
            assert py.scalars[name] == pytest.approx(cxx.scalars[name], rel=1e-10), name
    assert np.allclose(py.series["friction.mean_friction"], cxx.series["friction.mean_friction"], rtol=1e-10,
                       atol=0)


def test_arrhenius_law_without_activation_is_archard(paper_c, tmp_path):
    arrhenius = {"k0": "$wear_coefficient", "activation_energy": 0.0, "temperature_body": "pin", "body": "pin"}
    cxx = tribosim.run(paper_c, out=tmp_path / "cxx")
    py = tribosim.run(with_plugin(paper_c, "wear", "wear.py_arrhenius", arrhenius), out=tmp_path / "py")
    assert py.scalars["wear.wear_volume"] == pytest.approx(cxx.scalars["wear.wear_volume"], rel=1e-12)
    # with an activation energy the coefficient is k0 exp(-Ea/(R T)) < k0 at every hot cell
    arrhenius["activation_energy"] = 20e3
    hot = tribosim.run(with_plugin(paper_c, "wear", "wear.py_arrhenius", arrhenius), out=tmp_path / "hot")
    t_max = hot.scalars["thermal.max_temperature"]
    ratio = hot.scalars["wear.wear_volume"] / cxx.scalars["wear.wear_volume"]
    bulk = paper_c["scene"]["bodies"]["pin"]["bulk_temperature"]
    r = tribosim.laws.GAS_CONSTANT
    assert np.exp(-20e3 / (r * bulk)) <= ratio <= np.exp(-20e3 / (r * t_max))


class Failing:
    """A wear law whose run() raises."""
    schema = [tribosim.body("body", "worn body")]

    def configure(self, params, scene):
        self.field = "wear_depth." + params["body"]

    def io(self):
        return {"reads": ["pressure"], "accumulates": [self.field]}

    def run(self, ctx):
        if ctx.increment == 2:
            raise ZeroDivisionError("the law divided by zero")


class WritesReadOnly(Failing):
    def run(self, ctx):
        ctx.field("pressure")[0, 0] = 1.0


class Shapes(Failing):
    seen = []

    def run(self, ctx):
        pressure, depth = ctx.field("pressure"), ctx.output(self.field)
        Shapes.seen.append((pressure.shape, depth.shape, ctx.scene.grid.shape, pressure.flags.writeable,
                            depth.flags.writeable, pressure.flags.c_contiguous))
        for scalar in ("wear_volume", "max_wear_depth"):  # what the workflow's outputs ask of node wear
            ctx.set_scalar(scalar, 0.0)


def test_exception_in_a_python_law_is_a_clean_error_naming_the_node(paper_c, tmp_path):
    tribosim.register_plugin("wear.py_failing", Failing)
    document = with_plugin(paper_c, "wear", "wear.py_failing", {"body": "pin"})
    with pytest.raises(tribosim.RunError, match=r"wear \(wear\.py_failing\) failed: .*ZeroDivisionError: the law divided "
                                                r"by zero \(.*test_python_laws\.py:\d+ in run\)") as error:
        tribosim.run(document, out=tmp_path / "run")
    assert error.value.folder is not None and (error.value.folder / "INCOMPLETE").is_file()
    tribosim.register_plugin("wear.py_failing", WritesReadOnly)
    with pytest.raises(tribosim.RunError, match=r"wear \(wear\.py_failing\) failed: .*ValueError: assignment destination is read-only"):
        tribosim.run(document, out=tmp_path / "again")


def test_context_hands_out_views_of_the_grid_shape(paper_c, tmp_path):
    tribosim.register_plugin("wear.py_shapes", Shapes)
    Shapes.seen.clear()
    tribosim.run(with_plugin(paper_c, "wear", "wear.py_shapes", {"body": "pin"}), out=tmp_path / "run")
    n = SMALL["grid_points"]
    assert len(Shapes.seen) == SMALL["increments"]
    assert set(Shapes.seen) == {((n, n), (n, n), (n, n), False, True, True)}


def test_python_law_in_a_sweep_runs_in_the_point_processes(paper_c, tmp_path):
    # a grid sweep: each point runs in a forked process, which calls the Python law
    sweep = {"grid": {"parameters.load": [200, 400]}}
    cxx_doc = dict(paper_c, sweep=sweep)
    py_doc = dict(with_plugin(paper_c, "wear", "wear.py_archard"), sweep=sweep)
    events = []
    cxx = tribosim.run(cxx_doc, out=tmp_path / "cxx", threads=2)
    py = tribosim.run(py_doc, out=tmp_path / "py", threads=2, progress=events.append)
    assert sorted(e["name"] for e in events) == ["point_0000", "point_0001"]
    assert {e["status"] for e in events} == {"ok"}
    assert py.points.keys() == cxx.points.keys() and len(py.points) == 2
    for name, point in py.points.items():
        assert np.array_equal(point.field("wear_depth.pin"), cxx.points[name].field("wear_depth.pin"))
    volumes = [p.scalars["wear.wear_volume"] for p in py.points.values()]
    assert volumes[1] > volumes[0] > 0  # more load, more wear


def test_scalar_missing_after_the_run_is_bad_input_with_its_message(paper_c, tmp_path):
    tribosim.register_plugin("wear.py_failing", type("Silent", (Failing,), {"run": lambda self, ctx: None}))
    with pytest.raises(tribosim.InputError, match="outputs.scalars: node 'wear' produces no scalar 'wear_volume'"):
        tribosim.run(with_plugin(paper_c, "wear", "wear.py_failing", {"body": "pin"}), out=tmp_path / "run")


def test_python_plugin_of_a_service_kind_is_refused():
    with pytest.raises(tribosim.InputError, match="cannot be written in Python"):
        tribosim.register_plugin("growth.py_parabolic", Failing)
    with pytest.raises(tribosim.InputError, match="states its SI unit"):
        class NoUnit(Failing):
            schema = [{"name": "k", "type": "number", "description": "a coefficient", "unit": ""}]
        tribosim.register_plugin("wear.py_no_unit", NoUnit)


def test_parameter_error_raised_in_configure_names_the_parameter(paper_d):
    document = with_plugin(paper_d, "friction", "friction.py_thermal_switch",
                           {"critical_temperature": 403.15, "mu_low": 0.4, "mu_high": 0.1})
    with pytest.raises(tribosim.InputError, match=r"nodes\.friction\.params\.mu_high: must not be below mu_low"):
        tribosim.validate(document)


def test_other_exception_in_configure_names_the_node(paper_c):
    class Broken(Failing):
        def configure(self, params, scene):
            raise KeyError("no_such_thing")
    tribosim.register_plugin("wear.py_broken", Broken)
    with pytest.raises(tribosim.InputError, match=r"nodes\.wear: wear\.py_broken failed in configure: python plugin "
                                                  r"wear\.py_broken in configure\(\): KeyError: 'no_such_thing'"):
        tribosim.validate(with_plugin(paper_c, "wear", "wear.py_broken", {"body": "pin"}))
