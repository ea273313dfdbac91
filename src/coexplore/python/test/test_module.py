"""The module as a Python module: the stub matches it name for name, every
function has a docstring; the camera and config values."""

import ast
import math
import pathlib

import numpy as np
import pytest

import coexplore
from conftest import EXAMPLE, SOURCE_DIR

STUB = SOURCE_DIR / "src" / "coexplore" / "python" / "coexplore.pyi"


def stub_names():
    """{name: set of member names} for the stub's classes, and its top-level functions."""
    tree = ast.parse(STUB.read_text())
    classes, functions = {}, set()
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            classes[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
        elif isinstance(node, ast.FunctionDef):
            functions.add(node.name)
    return classes, functions


def public(obj):
    return {n for n in dir(obj) if not n.startswith("_")}


def test_the_stub_matches_the_module():
    classes, functions = stub_names()
    module_classes = {n for n in public(coexplore) if isinstance(getattr(coexplore, n), type)}
    module_functions = public(coexplore) - module_classes
    assert set(classes) == module_classes
    assert functions == module_functions
    for name, members in classes.items():
        assert public(getattr(coexplore, name)) == members - {"__init__"}, name
    # The build tree holds it as installed: a stub-only package beside the module.
    assert (pathlib.Path(coexplore.__file__).parent / "coexplore-stubs" / "__init__.pyi").read_text() == STUB.read_text()


def test_every_function_has_a_docstring():
    assert coexplore.__doc__
    for name in public(coexplore):
        obj = getattr(coexplore, name)
        assert obj.__doc__ and len(obj.__doc__.strip()) > 10, name
        if isinstance(obj, type):
            for member in public(obj):
                attr = getattr(obj, member)
                doc = attr.__doc__ or ""
                # pybind11 puts the signature first; the text after it must say something.
                assert len(doc.split("\n", 1)[-1].strip()) > 5 or (isinstance(attr, property) and len(doc) > 5), \
                    f"{name}.{member}"


def test_camera_and_config_values():
    cam = coexplore.Camera.d455(5.0, 2)
    assert (cam.width, cam.height, cam.downsample, cam.max_range, cam.depth_scale) == (848, 480, 2, 5.0, 0.001)
    assert cam.fx == pytest.approx(0.5 * 848 / math.tan(math.radians(87) / 2))
    custom = coexplore.Camera(64, 48, 50.0, 50.0, 31.5, 23.5, max_range=4.0, depth_scale=0.0002)
    assert (custom.width, custom.depth_scale, custom.max_range) == (64, 0.0002, 4.0)
    with pytest.raises(ValueError):
        coexplore.Camera(64, 48, -1.0, 50.0, 31.5, 23.5)
    with pytest.raises(ValueError):
        coexplore.Camera(64, 48, 50.0, 50.0, 31.5, 23.5, depth_scale=0.0)
    c = coexplore.load_config(EXAMPLE / "config.yaml")
    assert c.resolution == 0.3 and c.robot_camera.max_range == 5.0 and c.human_camera.max_range == 10.0
    np.testing.assert_array_equal(c.grid_min, [-1.5, -6.0, -0.9])
