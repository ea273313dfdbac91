"""Hostile arguments a careful tester tries: ragged lists, non-finite times,
cameras no pinhole model holds, depth images of NaN and infinities. Each is a
ValueError with a one-line message (never a crash), or, for NaN and 0 depths, no return."""

import math

import numpy as np
import pytest

import coexplore
from conftest import EXAMPLE, read_observation_pose, read_ply_xyz

HUMAN_POSE = read_observation_pose(EXAMPLE / "human.yaml")
ROBOT_POSE = read_observation_pose(EXAMPLE / "robot.yaml")
CLOUD = read_ply_xyz(EXAMPLE / "human_cloud.ply").astype(np.float32)


@pytest.fixture()
def seen():
    ex = coexplore.Explorer(coexplore.load_config(EXAMPLE / "config.yaml"), "oavi")
    ex.add_human_view(0.0, HUMAN_POSE, points=CLOUD)
    return ex


def raises_one_line(fn, *needles):
    with pytest.raises(ValueError) as e:
        fn()
    text = str(e.value)
    assert "\n" not in text, text
    for n in needles:
        assert n in text, f"{n!r} not in {text!r}"


RAGGED = [[0.0, 0.0, 1.0], [1.0, 2.0]]  # numpy refuses to make an array of it (a null array, if used, is a SIGSEGV)


def test_ragged_lists_are_value_errors(seen):
    cam = seen.config.robot_camera
    raises_one_line(lambda: seen.add_robot_frame(1.0, ROBOT_POSE, points=RAGGED), "add_robot_frame: points",
                    "not an array of numbers")
    raises_one_line(lambda: seen.add_robot_frame(1.0, ROBOT_POSE, depth=[[1.0] * cam.width, [1.0]], camera=cam),
                    "add_robot_frame: depth")
    raises_one_line(lambda: seen.add_robot_frame(1.0, [[1, 0, 0, 0], [0, 1, 0]], points=CLOUD), "pose")
    raises_one_line(lambda: seen.plan(1.0, [0.0, [0.0], 1.6], 0.0), "plan: position")
    raises_one_line(lambda: coexplore.score_viewpoints(seen.map, "oavi", [np.eye(4), [[1]]]), "poses")
    raises_one_line(lambda: seen.map.world_to_cell(RAGGED), "world_to_cell")


def test_reference_state_needs_a_finite_time(seen):
    seen.plan(1.0, [0.0, 0.0, 1.6], 0.0)
    for t in (math.nan, math.inf, -math.inf):
        raises_one_line(lambda: seen.reference_state(t), "reference_state: time stamp is not finite")
    assert seen.reference_state(1.5).position.shape == (3,)


@pytest.mark.parametrize("args, needles", [
    ((4, 3, 1e-300, 2.5, 1.5, 1.0), ["off the optical axis"]),
    ((4, 3, 2.5, 2.5, 1e300, 1.0), ["off the optical axis"]),
    ((100000, 100000, 5e4, 5e4, 5e4, 5e4), ["beyond 65536 a side"]),
    ((4, 3, math.nan, 2.5, 1.5, 1.0), ["focal lengths"]),
])
def test_cameras_no_pinhole_model_holds(args, needles):
    raises_one_line(lambda: coexplore.Camera(*args), *needles)


def test_depths_of_nan_and_zero_are_no_return_infinities_are_refused(seen):
    cam = seen.config.robot_camera
    before = seen.map.log_odds.copy()
    depth = np.full((cam.height, cam.width), 2.0, np.float32)
    depth[0::3] = np.nan
    depth[1::3] = 0.0
    seen.add_robot_frame(1.0, ROBOT_POSE, depth=depth, camera=cam)
    after = seen.map.log_odds.copy()
    assert np.isfinite(after).all()
    assert (after != before).any()  # the rows at 2 m still map
    for bad in (np.inf, -np.inf, -1.0):
        depth[1::3] = bad
        raises_one_line(lambda: seen.add_robot_frame(2.0, ROBOT_POSE, depth=depth, camera=cam),
                        "add_robot_frame: depth: pixel (row 1, column 0)")
    assert (seen.map.log_odds == after).all()  # a refused frame changes nothing


@pytest.mark.parametrize("scale", [math.nan, -0.001, 0.0, 2.0, 1e300, math.inf])
def test_depth_scales_no_camera_has_are_refused(scale):
    # Accepted, every uint16 depth would be "no return" and clear free space to max range.
    raises_one_line(lambda: coexplore.Camera.d455(5.0, 2, depth_scale=scale), "Camera.d455: depth_scale must be "
                    "positive, at most 1 m per unit")
    raises_one_line(lambda: coexplore.Camera(4, 3, 2.5, 2.5, 1.5, 1.0, depth_scale=scale), "Camera: depth_scale")
    assert coexplore.Camera.d455(5.0, 2, depth_scale=1.0).depth_scale == 1.0


def test_camera_intrinsic_errors_name_the_camera():
    raises_one_line(lambda: coexplore.Camera(4, 3, 1e-300, 2.5, 1.5, 1.0), "Camera: an image corner lies")


def test_paths_with_a_nul_byte_are_refused(seen, tmp_path):
    # The C++ side reads a path up to its NUL: "single\0wall" would load the world "single".
    raises_one_line(lambda: coexplore.load_world("single\x00wall"), "path 'single' holds a NUL byte at 6")
    raises_one_line(lambda: seen.save(str(tmp_path / "a\x00b")), "holds a NUL byte")
    raises_one_line(lambda: coexplore.load_config(str(EXAMPLE) + "\x00/config.yaml"), "holds a NUL byte")


def test_errors_name_the_argument(seen):
    raises_one_line(lambda: seen.plan(1.0, [0.0, 0.0, 1.6], math.nan), "plan: yaw is not finite (nan)")
    far = np.eye(4)
    far[:3, 3] = [1000.0, 0.0, 1.6]
    raises_one_line(lambda: coexplore.score_viewpoints(seen.map, "oavi", [np.eye(4), far]),
                    "score_viewpoints: poses[1]: viewpoint (1000, 0, 1.6) is outside the map")


@pytest.mark.parametrize("seed, needles", [
    (-1, ["seed: expected an int in [0, 2^64), got -1"]),
    (1 << 64, ["seed: expected an int in [0, 2^64)"]),
    ("3", ["seed: expected an int >= 0, got '3' (str)"]),
    (2.0, ["seed: expected an int >= 0, got 2.0 (float)"]),
    (True, ["seed: expected an int >= 0, got True (bool)"]),
    (np.True_, ["seed: expected an int >= 0, got True (bool"]),
    (np.arange(3), ["seed: expected an int >= 0, got array([0, 1, 2]) (ndarray)"]),
    # "an unprintable int" where Python limits int-to-str digits (the default), digits where it does not
    pytest.param(-(10 ** 5000), ["seed: expected an int in [0, 2^64), got "], id="5001-digits"),
])
def test_seeds_are_ints_in_range(seed, needles):
    """A seed out of range or of another type is a one-line ValueError naming
    the call and the value (pybind11's own conversion gives a many-line TypeError)."""
    world = coexplore.load_world("single_wall")
    cam = coexplore.Camera.d455(5.0, 8)
    pose = world.human_pose
    raises_one_line(lambda: coexplore.trial_seed(seed, 1), "trial_seed: " + needles[0])
    raises_one_line(lambda: coexplore.trial_seed(1, seed), "trial_seed: " + needles[0].replace("seed:", "stream:"))
    raises_one_line(lambda: world.render_depth(pose, cam, seed=seed), "render_depth: " + needles[0])
    raises_one_line(lambda: world.capture(pose, cam, seed=seed), "capture: " + needles[0])
    raises_one_line(lambda: coexplore.load_trial_config().robot_start(world, seed), "robot_start: " + needles[0])
    raises_one_line(lambda: coexplore.run_trial(world, "oavi", seed, duration=1.0), "run_trial: " + needles[0])
    raises_one_line(lambda: coexplore.simulate_trial(world, "oavi", seed, duration=1.0),
                    "simulate_trial: " + needles[0])


def test_numpy_integer_seeds_are_seeds():
    assert coexplore.trial_seed(np.int64(5), np.uint8(1)) == coexplore.trial_seed(5, 1)
    assert coexplore.trial_seed((1 << 64) - 1, 0) == coexplore.trial_seed(np.uint64((1 << 64) - 1), 0)


class LoudInt(int):
    def __repr__(self):
        raise RuntimeError("no repr")


def test_a_valid_seed_is_never_printed():
    assert coexplore.trial_seed(LoudInt(3), 1) == coexplore.trial_seed(3, 1)


def test_camera_sizes_are_ints():
    raises_one_line(lambda: coexplore.Camera("4", 3, 2.5, 2.5, 1.5, 1.0), "Camera: width: expected an int, got '4'")
    raises_one_line(lambda: coexplore.Camera(4, 3.0, 2.5, 2.5, 1.5, 1.0), "Camera: height: expected an int, got 3.0")
    raises_one_line(lambda: coexplore.Camera(4, 3, 2.5, 2.5, 1.5, 1.0, downsample=1 << 40),
                    "Camera: downsample: expected an int in [-2^31, 2^31)")
    raises_one_line(lambda: coexplore.Camera.d455(5.0, True), "Camera.d455: downsample: expected an int, got True")
    assert coexplore.Camera.d455(5.0, np.int32(2)).downsample == 2
    world = coexplore.load_world("single_wall")
    raises_one_line(lambda: world.capture(world.human_pose, coexplore.Camera.d455(5.0, 8), extra_downsample=2.0),
                    "capture: extra_downsample: expected an int, got 2.0")


class InterruptingIndex:
    def __index__(self):
        raise KeyboardInterrupt


def test_an_interrupt_in_index_is_not_a_value_error():
    with pytest.raises(KeyboardInterrupt):
        coexplore.trial_seed(InterruptingIndex(), 1)
