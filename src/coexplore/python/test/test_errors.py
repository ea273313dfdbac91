"""Bad arguments raise ValueError, calls out of order RuntimeError, each with
the C++ one-line message naming what is wrong; a failed call changes nothing."""

import json

import numpy as np
import pytest

import coexplore
from conftest import EXAMPLE, SOURCE_DIR, read_observation_pose, read_ply_xyz

HUMAN_POSE = read_observation_pose(EXAMPLE / "human.yaml")
CLOUD = read_ply_xyz(EXAMPLE / "human_cloud.ply")


@pytest.fixture()
def ex():
    return coexplore.Explorer(coexplore.load_config(EXAMPLE / "config.yaml"), "oavi")


@pytest.fixture()
def seen(ex):
    ex.add_human_view(0.0, HUMAN_POSE, points=CLOUD)
    return ex


def one_line(excinfo, *needles):
    text = str(excinfo.value)
    assert "\n" not in text, text
    for n in needles:
        assert n in text, f"{n!r} not in {text!r}"


def scaled(pose, s):
    p = pose.copy()
    p[:3, :3] *= s
    return p


def sheared(pose):
    p = pose.copy()
    p[0, 1] += 0.05
    return p


@pytest.mark.parametrize("points, needles", [
    (np.zeros((5, 2), np.float32), ["add_human_view: points", "(N, 3)", "(5, 2)"]),
    (np.zeros(3, np.float32), ["(N, 3)", "(3,)"]),
    (np.zeros((5, 3, 1), np.float32), ["(N, 3)", "(5, 3, 1)"]),
    (np.zeros((5, 3), np.int32), ["float32 or float64", "int32"]),
    (np.zeros((5, 3), np.float16), ["float32 or float64", "float16"]),
    (np.array([["a", "b", "c"]]), ["float32 or float64", "<U1"]),
    (np.array([[0, 0, 1], [np.nan, 0, 1]], np.float32), ["point 1 of 2 is not finite"]),
    (np.array([[0, 0, np.inf]]), ["point 0 of 1 is not finite"]),
])
def test_bad_points(ex, points, needles):
    before = ex.map.log_odds.copy()
    with pytest.raises(ValueError) as e:
        ex.add_human_view(0.0, HUMAN_POSE, points=points)
    one_line(e, *needles)
    np.testing.assert_array_equal(ex.map.log_odds, before)
    assert not ex.map.roi.any()


@pytest.mark.parametrize("pose, needles", [
    (np.eye(3), ["pose", "(4, 4)", "(3, 3)"]),
    (np.eye(4)[:3], ["(4, 4)", "(3, 4)"]),
    (np.full((4, 4), np.nan), ["the pose is not finite"]),
    (scaled(HUMAN_POSE, 1.01), ["not a rotation"]),
    (sheared(HUMAN_POSE), ["not a rotation"]),
    (np.diag([1.0, 1.0, -1.0, 1.0]), ["not a rotation"]),  # a reflection
    (np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0.5, 1]], float), ["bottom row"]),
    (np.array([["a"] * 4] * 4), ["real numbers", "<U1"]),
])
def test_bad_pose(ex, pose, needles):
    with pytest.raises(ValueError) as e:
        ex.add_human_view(0.0, pose, points=CLOUD)
    one_line(e, "add_human_view", *needles)


def test_pose_outside_the_map(ex):
    pose = HUMAN_POSE.copy()
    pose[:3, 3] = [100.0, 0.0, 0.0]
    with pytest.raises(ValueError) as e:
        ex.add_human_view(0.0, pose, points=CLOUD)
    one_line(e, "outside the map")


def test_bad_depth(seen):
    cam = seen.config.robot_camera
    pose = read_observation_pose(EXAMPLE / "robot.yaml")
    with pytest.raises(ValueError) as e:
        seen.add_robot_frame(1.0, pose, depth=np.zeros((cam.width, cam.height), np.uint16), camera=cam)
    one_line(e, "add_robot_frame: depth", f"({cam.height}, {cam.width})", f"({cam.width}, {cam.height})")
    with pytest.raises(ValueError) as e:
        seen.add_robot_frame(1.0, pose, depth=np.zeros((cam.height, cam.width), np.uint8), camera=cam)
    one_line(e, "uint16", "float32", "uint8")
    for bad, text in [(np.inf, "inf m"), (-np.inf, "-inf m"), (-0.5, "-0.5 m")]:
        metres = np.zeros((cam.height, cam.width), np.float32)
        metres[3, 7] = bad
        with pytest.raises(ValueError) as e:
            seen.add_robot_frame(1.0, pose, depth=metres, camera=cam)
        one_line(e, "add_robot_frame: depth", "(row 3, column 7)", text)
    metres = np.full((cam.height, cam.width), np.nan, np.float32)  # NaN (like 0): no return
    assert seen.add_robot_frame(1.0, pose, depth=metres, camera=cam)["points"] > 0  # max_range: clears free space
    with pytest.raises(ValueError) as e:
        seen.add_robot_frame(1.0, pose, depth=np.zeros((cam.height, cam.width), np.uint16))
    one_line(e, "depth needs its camera")
    with pytest.raises(ValueError) as e:
        seen.add_robot_frame(1.0, pose, depth=np.zeros((cam.height, cam.width), np.uint16), camera=seen.config.human_camera)
    one_line(e, "max range")
    with pytest.raises(ValueError) as e:
        seen.add_robot_frame(1.0, pose, points=CLOUD, depth=np.zeros((cam.height, cam.width), np.uint16), camera=cam)
    one_line(e, "exactly one")
    with pytest.raises(ValueError) as e:
        seen.add_robot_frame(1.0, pose, points=CLOUD, frame="body")
    one_line(e, "'camera' or 'world'", "body")


def test_calls_out_of_order(ex):
    with pytest.raises(RuntimeError) as e:
        ex.add_robot_frame(0.0, HUMAN_POSE, points=CLOUD)
    one_line(e, "no human view yet")
    with pytest.raises(RuntimeError) as e:
        ex.plan(0.0, [0.0, 0.0, 1.6], 0.0)
    one_line(e, "no human view yet")
    with pytest.raises(RuntimeError) as e:
        ex.reference_state(0.0)
    one_line(e, "no plan yet")
    for t in [np.nan, np.inf, -np.inf]:
        with pytest.raises(ValueError) as e:
            ex.reference_state(t)
        one_line(e, "reference_state", "not finite")
    ex.add_human_view(5.0, HUMAN_POSE, points=CLOUD)
    with pytest.raises(ValueError) as e:
        ex.add_human_view(4.0, HUMAN_POSE, points=CLOUD)
    one_line(e, "older than the last human view")


def test_bad_plan_state(seen):
    with pytest.raises(ValueError) as e:
        seen.plan(0.0, [0.0, 0.0], 0.0)
    one_line(e, "plan: position", "(3,)", "(2,)")
    with pytest.raises(ValueError) as e:
        seen.plan(0.0, [0.0, np.nan, 1.6], 0.0)
    one_line(e, "plan: position", "not finite")
    with pytest.raises(ValueError) as e:
        seen.plan(0.0, [0.0, 0.0, 1.6], 0.0, velocity=[1.0, 0.0, np.inf])
    one_line(e, "plan: velocity")
    with pytest.raises(ValueError):
        seen.plan(0.0, [100.0, 0.0, 1.6], 0.0)  # outside the map (the planner's message)


def test_plan_refuses_a_state_beyond_the_speed_bound(seen):
    """A huge but finite speed or acceleration (which made the planner sample
    each motion for minutes) is the engine's one-line ValueError naming the
    value; the refused plan changes nothing, and a sane one still plans."""
    at = [0.0, 0.0, 1.6]
    for call, needles in [
        (lambda: seen.plan(0.0, at, 0.0, velocity=[0.0, 0.0, 1e6]), ["v_z = 1e+06 m/s", "bound 7.5 m/s"]),
        (lambda: seen.plan(0.0, at, 0.0, velocity=[1e5, 0.0, 0.0]), ["v_x = 100000 m/s"]),
        (lambda: seen.plan(0.0, coexplore.RobotState(at, 0.0, a_x=1e9)), ["a_x = 1e+09 m/s^2"]),
        (lambda: seen.plan(0.0, coexplore.RobotState(at, 0.0, yaw_rate=-1e3)), ["yaw_rate = -1000 rad/s"]),
    ]:
        with pytest.raises(ValueError) as e:
            call()
        one_line(e, "planner: start state", *needles)
    assert seen.stats()["plans"] == 0
    seen.plan(0.0, at, 0.0, velocity=[0.5, 0.0, 0.1])
    assert seen.stats()["plans"] == 1


def test_replay_lists_a_recorded_state_beyond_the_bound(cli, tmp_path):
    """`coexplore replay` of a state.txt row with v_z = 1e6 finishes (it hung)
    and lists that plan as invalid_state, naming the value."""
    import shutil
    import subprocess
    rec = tmp_path / "recording"
    shutil.copytree(SOURCE_DIR / "examples" / "recorded_trial" / "recording", rec)
    state = rec / "robot" / "state.txt"
    lines = state.read_text().splitlines()
    first = next(i for i, line in enumerate(lines) if not line.startswith("#"))
    row = lines[first].split()
    assert float(row[0]) == 0.0  # the first plan's state
    row[6] = "1e6"  # v_z
    lines[first] = " ".join(row)
    state.write_text("\n".join(lines) + "\n")
    r = subprocess.run([cli, "replay", "--config", rec / "config.yaml", "--human", rec / "human", "--robot",
                        rec / "robot", "--out", tmp_path / "out"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    plans = json.loads((tmp_path / "out" / "stats.json").read_text())["replay"]["plans"]
    assert plans["invalid_state"] == 1, plans
    assert "v_z = 1e+06" in plans["first_invalid_state"], plans
    rows = (tmp_path / "out" / "plans.csv").read_text().splitlines()
    assert rows[1].split(",")[6] == "invalid_state" and "invalid_state" not in "".join(rows[2:]), rows


def test_an_engines_config_is_read_only(seen):
    """Explorer.config and Map.config are copies of what the engine was built
    with: setting always_update_distance on them would change nothing, so they
    refuse it (AttributeError); the Config of load_config takes it."""
    for config in [seen.config, seen.map.config]:
        assert isinstance(config, coexplore.FrozenConfig) and isinstance(config, coexplore.Config)
        with pytest.raises(AttributeError, match="always_update_distance"):
            config.always_update_distance = True
        assert config.always_update_distance is False
    config = coexplore.load_config(EXAMPLE / "config.yaml")
    config.always_update_distance = True
    ex = coexplore.Explorer(config, "csqmi")
    assert ex.config.always_update_distance is True
    assert coexplore.Explorer(ex.config, "csqmi").config.always_update_distance is True  # a FrozenConfig builds too


def test_bad_names_and_files(tmp_path):
    with pytest.raises(ValueError) as e:
        coexplore.Explorer(coexplore.load_config(EXAMPLE / "config.yaml"), "ovai")
    one_line(e, "ovai")
    bad = tmp_path / "bad.yaml"
    bad.write_text((EXAMPLE / "config.yaml").read_text().replace("resolution: 0.3", "resolutoin: 0.3"))
    with pytest.raises(ValueError) as e:
        coexplore.load_config(bad)
    one_line(e, str(bad), "resolutoin")
    with pytest.raises(ValueError) as e:
        coexplore.load_config(tmp_path / "missing.yaml")
    one_line(e, "missing.yaml")
    with pytest.raises(ValueError) as e:
        coexplore.load_world("no_such_world")
    one_line(e, "no_such_world")
    with pytest.raises(TypeError):
        coexplore.load_config(42)


def test_bad_map_queries(seen):
    m = seen.map
    with pytest.raises(ValueError) as e:
        m.world_to_cell([[0.0, 0.0, 1.0], [50.0, 0.0, 0.0]])
    one_line(e, "point 1", "outside the map")
    with pytest.raises(ValueError) as e:
        m.cell_to_world([m.shape[0], 0, 0])
    one_line(e, "not a cell")
    with pytest.raises(ValueError) as e:
        m.cell_to_world([0.5, 0, 0])
    one_line(e, "not a cell")
    with pytest.raises(ValueError):
        m.world_to_cell(np.zeros((2, 2)))
    with pytest.raises(ValueError) as e:
        coexplore.score_viewpoints(m, "oavi", np.eye(4))
    one_line(e, "(K, 4, 4)", "(4, 4)")
    with pytest.raises(ValueError) as e:
        coexplore.score_viewpoints(m, "oavi", [scaled(HUMAN_POSE, 2.0)])
    one_line(e, "poses[0]", "not a rotation")
    with pytest.raises(ValueError) as e:
        coexplore.score_viewpoints(m, "nope", [HUMAN_POSE])
    one_line(e, "nope")


@pytest.mark.parametrize("cast", [
    lambda c: c.astype(">f4"),                       # byte-swapped float32
    lambda c: np.frombuffer(c.astype(np.float32).tobytes(), np.dtype("f4")).reshape(-1, 3),
    lambda c: c.astype(np.float64)[:, :],            # float64, rounded to float32
])
def test_equal_dtypes_are_accepted(cast):
    """A dtype equal to float32 but not numpy's own object (unpickled, byte-swapped)
    fuses the same map as the native array."""
    native = coexplore.Explorer(coexplore.load_config(EXAMPLE / "config.yaml"), "oavi")
    native.add_human_view(0.0, HUMAN_POSE, points=CLOUD.astype(np.float32))
    other = coexplore.Explorer(coexplore.load_config(EXAMPLE / "config.yaml"), "oavi")
    other.add_human_view(0.0, HUMAN_POSE, points=cast(CLOUD.astype(np.float32)))
    np.testing.assert_array_equal(other.map.log_odds, native.map.log_odds)


class RaisingArray:
    """An object whose __array__ raises: numpy's conversion of it fails."""

    def __array__(self, *args, **kwargs):
        raise RuntimeError("boom")


RAGGED = [[0.0, 0.0, 1.0], [0.0, 1.0]]  # numpy cannot make an array of it


def unconvertible_calls(seen):
    """(name, call, argument name) for every argument path that converts an array."""
    m, cam = seen.map, seen.config.robot_camera
    world = coexplore.load_world("single_wall")
    return [
        ("points ragged", lambda bad: seen.add_human_view(1.0, HUMAN_POSE, points=bad), "add_human_view: points"),
        ("robot points", lambda bad: seen.add_robot_frame(1.0, HUMAN_POSE, points=bad), "add_robot_frame: points"),
        ("pose", lambda bad: seen.add_human_view(1.0, bad, points=CLOUD), "add_human_view: pose"),
        ("depth", lambda bad: seen.add_robot_frame(1.0, HUMAN_POSE, depth=bad, camera=cam), "add_robot_frame: depth"),
        ("position", lambda bad: seen.plan(1.0, bad, 0.0), "plan: position"),
        ("velocity", lambda bad: seen.plan(1.0, [0.0, 0.0, 1.6], 0.0, velocity=bad), "plan: velocity"),
        ("state", lambda bad: coexplore.RobotState(bad, 0.0), "RobotState: position"),
        ("camera pose", lambda bad: coexplore.camera_pose_from_yaw(bad, 0.0), "camera_pose_from_yaw: position"),
        ("roi", lambda bad: seen.roi_contains(bad), "roi_contains: point"),
        ("poses", lambda bad: coexplore.score_viewpoints(m, "oavi", bad), "score_viewpoints: poses"),
        ("cells", lambda bad: m.world_to_cell(bad), "world_to_cell: points"),
        ("centres", lambda bad: m.cell_to_world(bad), "cell_to_world: cells"),
        ("contains", lambda bad: m.contains(bad), "contains: points"),
        ("render", lambda bad: world.render_depth(bad, cam), "render_depth: pose"),
        ("capture", lambda bad: world.capture(bad, cam), "capture: pose"),
        ("contact", lambda bad: world.sphere_contact(bad, 0.3), "sphere_contact: point"),
    ]


def test_unconvertible_arrays(seen):
    """Every array argument numpy cannot convert (a ragged list, an object whose
    __array__ raises) is a one-line ValueError naming the argument and numpy's
    reason, never a crash; a list of poses with one ragged pose is too."""
    before = seen.map.log_odds.copy()
    for name, call, what in unconvertible_calls(seen):
        for bad, reason in [(RAGGED, "inhomogeneous"), (RaisingArray(), "boom")]:
            with pytest.raises(ValueError) as e:
                call(bad)
            one_line(e, what, "not an array of numbers", reason)
    with pytest.raises(ValueError) as e:
        coexplore.score_viewpoints(seen.map, "oavi", [HUMAN_POSE, HUMAN_POSE[:3]])
    one_line(e, "score_viewpoints: poses", "not an array of numbers")
    np.testing.assert_array_equal(seen.map.log_odds, before)


def test_failed_copy_is_a_memory_error(tmp_path):
    """A conversion whose copy cannot be allocated (here a zero-stride view of
    2^40 rows, under a 3 GB address-space limit) raises MemoryError naming the
    argument instead of crashing, and a map too large for memory (2e9 cells:
    its first array, 8.2 GB, already fails) one naming the map's array, and a
    camera of 2^28 pixels one naming its buffers. Run in a child, which the
    limit confines."""
    big = tmp_path / "big_grid.yaml"
    text = (EXAMPLE / "config.yaml").read_text()
    for old, new in [("min: [-1.5, -6.0, -0.9]", "min: [-20.0, -20.0, -10.0]"),
                     ("max: [10.5, 6.0, 3.9]", "max: [20.0, 20.0, 10.0]"),
                     ("resolution: 0.3", "resolution: 0.025")]:
        assert old in text, old
        text = text.replace(old, new)
    big.write_text(text)
    import subprocess
    import sys
    import textwrap
    script = textwrap.dedent(f"""
        import resource
        resource.setrlimit(resource.RLIMIT_AS, (3 << 30, 3 << 30))
        import numpy as np
        import coexplore
        ex = coexplore.Explorer(coexplore.load_config({str(EXAMPLE / "config.yaml")!r}), "oavi")
        pose = np.eye(4)
        pose[:3, 3] = {HUMAN_POSE[:3, 3].tolist()!r}
        huge = np.broadcast_to(np.float32([0, 0, 4]), (1 << 40, 3))  # a view: no memory
        world = coexplore.load_world("single_wall")
        wide = coexplore.Camera(16384, 16384, 8000.0, 8000.0, 8192.0, 8192.0)  # 2^28 rays: 6 GB of buffers
        for name, call in [("add_human_view: points", lambda: ex.add_human_view(0.0, pose, points=huge)),
                           ("contains: points", lambda: ex.map.contains(huge)),
                           ("score_viewpoints: poses",
                            lambda: coexplore.score_viewpoints(ex.map, "oavi", np.broadcast_to(pose, (1 << 40, 4, 4)))),
                           ("out of memory for the map's",
                            lambda: coexplore.Explorer(coexplore.load_config({str(big)!r}), "oavi")),
                           ("out of memory for the per-pixel buffers of a 16384 x 16384 camera",
                            lambda: world.render_depth(world.human_pose, wide))]:
            try:
                call()
            except MemoryError as e:
                assert name in str(e) and "\\n" not in str(e), str(e)
                print("MemoryError:", e)
            else:
                raise SystemExit(name + ": no MemoryError")
    """)
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, f"rc {r.returncode}: {r.stdout} {r.stderr}"
    assert r.stdout.count("MemoryError:") == 5, r.stdout
