"""Fixtures of the Python package tests: the source tree, the CLI, and small workflows (reduced
Paper C / Paper D cases that run in well under a second each)."""
import copy
import json
import os
import pathlib
import shutil

import pytest

import tribosim
from tribosim.laws import ArchardWear, ArrheniusWear, ThermalSwitchFriction

SOURCE = pathlib.Path(os.environ.get("TRIBOSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
PAPER_C = SOURCE / "workflows" / "validation" / "transition_paper_c.json"
PAPER_D = SOURCE / "workflows" / "validation" / "transition_paper_d.json"
# 48 x 48 cells of 3 um, 6 increments: the contact of Paper C, a tenth of the increments
SMALL = {"grid_points": 48, "pixel_size": 3e-6, "increments": 6}


def small(path, **parameters):
    """The workflow at `path` without its sweep, on the small grid, parameters overridden."""
    document = json.loads(pathlib.Path(path).read_text())
    document.pop("sweep", None)
    document["parameters"].update(SMALL)
    document["parameters"].update(parameters)
    return document


@pytest.fixture(scope="session", autouse=True)
def python_laws():
    tribosim.register_plugin("wear.py_archard", ArchardWear)
    tribosim.register_plugin("wear.py_arrhenius", ArrheniusWear)
    tribosim.register_plugin("friction.py_thermal_switch", ThermalSwitchFriction)
    yield


@pytest.fixture
def cli():
    path = os.environ.get("TRIBOSIM_CLI") or shutil.which("tribosim")
    if not path:
        pytest.skip("no tribosim executable (TRIBOSIM_CLI)")
    return path


@pytest.fixture
def paper_c():
    return small(PAPER_C)


@pytest.fixture
def paper_d():
    return small(PAPER_D)


def with_plugin(document, node, plugin, params=None):
    document = copy.deepcopy(document)
    document["nodes"][node]["plugin"] = plugin
    if params is not None:
        document["nodes"][node]["params"] = params
    return document
