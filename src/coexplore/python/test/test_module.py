"""The module as a Python module: the stub matches it name for name, every
function has a docstring; the camera and config values."""

import ast
import inspect
import math
import pathlib
import re

import numpy as np
import pytest

import coexplore
from conftest import EXAMPLE, SOURCE_DIR

STUB = SOURCE_DIR / "src" / "coexplore" / "python" / "coexplore.pyi"


def stub_names():
    """{name: set of member names, its stub base classes' included} for the
    stub's classes, and its top-level functions."""
    tree = ast.parse(STUB.read_text())
    classes, functions = {}, set()
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            classes[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
            for base in node.bases:
                classes[node.name] |= classes.get(ast.unparse(base), set())
        elif isinstance(node, ast.FunctionDef):
            functions.add(node.name)
    return classes, functions


def public(obj):
    return {n for n in dir(obj) if not n.startswith("_")}


def stub_signature(node):
    """A stub def's arguments as (name, has a default) pairs, without self."""
    args = node.args.args
    defaulted = len(args) - len(node.args.defaults)
    return tuple((a.arg, i >= defaulted) for i, a in enumerate(args) if a.arg != "self")


def split_top_level(text):
    """The comma-separated parts of a pybind11 argument list, commas inside brackets kept."""
    parts, depth, current = [], 0, ""
    for ch in text:
        depth += ch in "([{"
        depth -= ch in ")]}"
        if ch == "," and depth == 0:
            parts.append(current.strip())
            current = ""
        else:
            current += ch
    return [p for p in parts + [current.strip()] if p]


def module_signatures(name, obj):
    """The (name, has a default) pairs of every signature pybind11 wrote for
    `obj` (one per overload), from the first lines of its docstring."""
    pattern = re.compile(rf"^(?:\d+\. )?{re.escape(name)}\((.*)\) -> .*$", re.M)
    signatures = set()
    for args in pattern.findall(obj.__doc__ or ""):
        parts = [p for p in split_top_level(args) if not p.startswith("self:")]
        signatures.add(tuple((p.split(":")[0].strip(), " = " in p) for p in parts))
    return signatures


def stub_members(body):
    """{name: [signatures]} of the defs in `body`, and {property name: has a setter}."""
    functions, properties = {}, {}
    for node in body:
        if not isinstance(node, ast.FunctionDef):
            continue
        decorators = [ast.unparse(d) for d in node.decorator_list]
        if "property" in decorators:
            properties[node.name] = False
        elif f"{node.name}.setter" in decorators:
            properties[node.name] = True
        else:
            functions.setdefault(node.name, set()).add(stub_signature(node))
    return functions, properties


def test_the_stub_has_the_modules_signatures():
    # Argument names and which have defaults, overload by overload; properties
    # as properties, settable where the module's are.
    tree = ast.parse(STUB.read_text())
    functions, _ = stub_members(tree.body)
    for name, signatures in functions.items():
        assert module_signatures(name, getattr(coexplore, name)) == signatures, name
    for node in (n for n in tree.body if isinstance(n, ast.ClassDef)):
        cls = getattr(coexplore, node.name)
        methods, properties = stub_members(node.body)
        for name, signatures in methods.items():
            assert module_signatures(name, getattr(cls, name)) == signatures, f"{node.name}.{name}"
        for name, settable in properties.items():
            attr = inspect.getattr_static(cls, name)
            assert isinstance(attr, property), f"{node.name}.{name} is no property"
            assert (attr.fset is not None) == settable, f"{node.name}.{name}"
        module_methods = {n for n in public(cls) if not isinstance(inspect.getattr_static(cls, n), property)}
        assert module_methods == set(methods) - {"__init__"}, node.name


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


def documented(name, doc):
    """Whether each signature pybind11 wrote at the head of `doc` (one per
    overload) is followed by a description of a few words."""
    pieces = re.split(rf"^(?:\d+\. )?{re.escape(name)}\(.*\) -> .*$", doc or "", flags=re.M)
    return len(pieces) > 1 and all(len(p.strip()) > 10 for p in pieces[1:])


def test_every_function_has_a_docstring():
    assert coexplore.__doc__
    constructible = {name for name, members in stub_names()[0].items() if "__init__" in members}
    for name in public(coexplore):
        obj = getattr(coexplore, name)
        if not isinstance(obj, type):
            assert documented(name, obj.__doc__), name
            continue
        assert obj.__doc__ and len(obj.__doc__.strip()) > 10, name
        members = public(obj) | ({"__init__"} if name in constructible else set())
        for member in members:
            attr = inspect.getattr_static(obj, member)
            if isinstance(attr, property):
                assert attr.__doc__ and len(attr.__doc__.strip()) > 5, f"{name}.{member}"
            else:
                assert documented(member, getattr(obj, member).__doc__), f"{name}.{member}"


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
