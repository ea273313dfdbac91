"""`cmake --install` puts the module where /usr/bin/python3 finds it under the
prefix, with its stub where type checkers find it; it imports and type-checks
from there with nothing of the build tree on the path."""

import os
import pathlib
import subprocess
import sysconfig

import pytest

from conftest import EXAMPLE
from test_typing import check_with_mypy


def test_import_from_an_installed_tree(tmp_path):
    build = os.environ.get("COEXPLORE_BUILD_DIR")
    rel = os.environ.get("COEXPLORE_PYTHON_INSTALL_DIR")
    if not build or not rel:
        pytest.fail("run through ctest: COEXPLORE_BUILD_DIR and COEXPLORE_PYTHON_INSTALL_DIR are not set")
    prefix = tmp_path / "prefix"
    r = subprocess.run(["cmake", "--install", build, "--prefix", str(prefix)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    site = prefix / rel
    names = sorted(p.name for p in site.iterdir())
    assert names == sorted(["coexplore" + sysconfig.get_config_var("EXT_SUFFIX"), "coexplore-stubs"])
    assert [p.name for p in (site / "coexplore-stubs").iterdir()] == ["__init__.pyi"]
    script = (
        "import coexplore, sys\n"
        "print(coexplore.__file__)\n"
        f"ex = coexplore.Explorer(coexplore.load_config({str(EXAMPLE / 'config.yaml')!r}))\n"
        "print(ex.map.shape)\n")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env["PYTHONPATH"] = str(site)
    r = subprocess.run(["/usr/bin/python3", "-c", script], capture_output=True, text=True, env=env, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert pathlib.Path(lines[0]).resolve().parent == site.resolve()
    assert lines[1] == "(40, 40, 16)"
    # Type checkers find the installed stub.
    (tmp_path / "typing").mkdir()
    check_with_mypy(site, tmp_path / "typing")


def test_the_default_prefix_is_on_debians_path():
    """The install directory, under /usr/local (CMake's default prefix) and
    /usr, is one /usr/bin/python3 searches without PYTHONPATH."""
    rel = os.environ["COEXPLORE_PYTHON_INSTALL_DIR"]
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    r = subprocess.run(["/usr/bin/python3", "-c", "import sys; print('\\n'.join(sys.path))"], capture_output=True,
                       text=True, env=env)
    path = set(r.stdout.splitlines())
    assert f"/usr/local/{rel}" in path and f"/usr/{rel}" in path
