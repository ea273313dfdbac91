"""The module as a Python module: the stub matches it name for name, every
function has a docstring, and the long calls release the GIL."""

import ast
import math
import pathlib
import sys
import threading

import numpy as np
import pytest

import coexplore
from conftest import EXAMPLE, SOURCE_DIR, read_depth_png, read_observation_pose, read_ply_xyz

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
    assert (pathlib.Path(coexplore.__file__).parent / "coexplore.pyi").read_text() == STUB.read_text()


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


def released(call, attempts=20):
    """True if another Python thread ran while `call` was inside C++. With a
    huge switch interval a thread gives up the GIL only by blocking or by
    releasing it, so the main thread can see the call unfinished only if the
    call released it. A short call may end before the main thread is
    scheduled, hence the attempts; a call holding the GIL fails every one."""
    old = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    try:
        for _ in range(attempts):
            entered, done = threading.Event(), []

            def run():
                entered.set()
                call()
                done.append(True)
            t = threading.Thread(target=run)
            t.start()
            entered.wait()
            seen_running = not done
            t.join()
            if seen_running:
                return True
    finally:
        sys.setswitchinterval(old)
    return False


def test_long_calls_release_the_gil():
    ex = coexplore.Explorer(coexplore.load_config(EXAMPLE / "config.yaml"))
    human = read_observation_pose(EXAMPLE / "human.yaml")
    cloud = read_ply_xyz(EXAMPLE / "human_cloud.ply")
    assert released(lambda: ex.add_human_view(0.0, human, points=cloud))
    robot = read_observation_pose(EXAMPLE / "robot.yaml")
    depth = read_depth_png(EXAMPLE / "robot_depth.png")
    assert released(lambda: ex.add_robot_frame(1.0, robot, depth=depth, camera=ex.config.robot_camera))
    assert released(lambda: ex.plan(1.0, [1.0, 0.0, 1.6], 0.0))
    poses = np.stack([human] * 200)
    assert released(lambda: coexplore.score_viewpoints(ex.map, "csqmi", poses))
    assert released(lambda: coexplore.heatmap2d())
    world = coexplore.load_world("single_wall")
    cam = coexplore.Camera.d455(10.0, 1)
    assert released(lambda: world.render_depth(world.human_pose, cam))
    assert released(lambda: coexplore.run_trial(world, "csqmi", 0, duration=1.0))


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
