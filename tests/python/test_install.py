"""The package after `cmake --install`: found in site-packages, loading the installed plugins."""
import json
import os
import pathlib
import subprocess
import sys

import pytest


def test_installed_package_finds_the_installed_plugins(tmp_path):
    build = os.environ.get("TRIBOSIM_BUILD_DIR")
    site = os.environ.get("TRIBOSIM_PYTHON_INSTALL_DIR")
    if not build or not site:
        pytest.skip("needs TRIBOSIM_BUILD_DIR and TRIBOSIM_PYTHON_INSTALL_DIR (set by ctest)")
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build, "--prefix", str(prefix)], check=True, capture_output=True)
    site_dir = pathlib.Path(site) if os.path.isabs(site) else prefix / site
    assert (site_dir / "tribosim" / "__init__.py").is_file()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "TRIBOSIM_PLUGIN_PATH")}
    env["PYTHONPATH"] = str(site_dir)
    probe = ("import json, tribosim; print(json.dumps({'file': tribosim.__file__, "
             "'directories': tribosim._tribosim._plugin_directories(), 'plugins': tribosim.plugins(), "
             "'archard': tribosim.plugin_info('wear.archard')['file']}))")
    out = subprocess.run([sys.executable, "-c", probe], check=True, capture_output=True, text=True, env=env,
                         cwd=tmp_path).stdout
    found = json.loads(out)
    assert pathlib.Path(found["file"]).resolve().is_relative_to(prefix.resolve())
    assert pathlib.Path(found["archard"]).resolve().is_relative_to(prefix.resolve() / "lib" / "tribosim" / "plugins")
    built = sorted(p.stem for p in (pathlib.Path(build) / "lib" / "tribosim" / "plugins").glob("*.so"))
    assert sorted(found["plugins"]) == built
