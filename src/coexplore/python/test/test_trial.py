"""A 60 s trial driven from Python, step by step through Explorer and World,
equals `coexplore trial` with the same seed bit for bit; run_trial equals both.

The loop is experiments/trial.cc's: the human's view at t = 0, the robot's
seeded start, a plan every planning period, a robot frame at every mapping
step from the flown reference state, and the reference state one mapping
period on. Bit for bit holds with the frames as World.capture returns them
(world-frame points, what the trial fuses). Through World.render_depth the
same frames arrive as depth images, which the engine turns back into points
with DepthCamera::depth_to_points: z = range * cos in float, back-projected in
double and transformed by the pose, where the simulator computed origin +
direction * range in float. The points differ in their last bits; a hit on a
surface that lies on a plane of cell faces then lands in the cell on the other
side, the maps differ in those cells, and a plan scored on them may choose
another motion (test_render_depth_path).
"""

import json

import numpy as np
import pytest

import coexplore
from conftest import read_ply_xyz, run_cli

ENV, OBJECTIVE, SEED, DURATION = "single_wall", "oavi", 3, 60.0
TIMING = {"wall_s", "plan_ms_mean", "plan_ms_std"}  # summary keys of wall-clock time


def drive(world, tc, objective, seed, duration, depth=False):
    """experiments/trial.cc's loop from Python. Returns the engine, the
    per-second rows (t, roi_entropy, map_entropy, x, y, z, yaw), the float32
    position at every mapping step and the distance flown."""
    cfg = tc.explorer_config(world)
    ex = coexplore.Explorer(cfg, objective)
    human_cam, robot_cam = cfg.human_camera, cfg.robot_camera

    def frame(add, t, pose, cam, noise, seed, extra=1):
        if depth:
            assert extra == 1, "a depth image holds the camera's every downsample-th pixel"
            add(t, pose, depth=world.render_depth(pose, cam, noise_stddev=noise, seed=seed), camera=cam)
        else:
            points = world.capture(pose, cam, noise_stddev=noise, seed=seed, extra_downsample=extra)
            add(t, pose, points=points, frame="world")

    frame(ex.add_human_view, 0.0, world.human_pose, human_cam, tc.human_noise_stddev, coexplore.trial_seed(seed, 2))
    state = coexplore.RobotState(tc.robot_start(world, seed), world.human_yaw)
    rate = round(cfg.mapping_rate_hz)
    plan_every = round(cfg.mapping_rate_hz / cfg.planning_rate_hz)
    steps = round(duration * rate)
    rows, trajectory, distance = [], [], 0.0
    drive.frames = []  # (t, pose) of every robot frame
    for k in range(steps + 1):
        t = k / rate
        if k % plan_every == 0 and k < steps:
            ex.plan(t, state)
        if k % rate == 0:
            rows.append((t, ex.map.roi_entropy_bits, ex.map.map_entropy_bits, *state.position, state.yaw))
        trajectory.append(state.position.astype(np.float32))
        if k == steps:
            break
        pose = coexplore.camera_pose_from_yaw(state.position, state.yaw)
        drive.frames.append((t, pose))
        frame(ex.add_robot_frame, t, pose, robot_cam, tc.robot_noise_stddev, coexplore.trial_seed(seed, 1000 + k),
              tc.robot_extra_downsample)
        following = ex.reference_state(t + 1.0 / rate)
        distance += float(np.sqrt(np.sum((following.position - state.position) ** 2)))
        state = following
    return ex, np.array(rows), np.array(trajectory), distance


@pytest.fixture(scope="module")
def world():
    return coexplore.load_world(ENV)


@pytest.fixture(scope="module")
def trial_config():
    return coexplore.load_trial_config()  # the defaults `coexplore trial` runs without --config


@pytest.fixture(scope="module")
def cli_trial(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("trial")
    run_cli(cli, "trial", "--env", ENV, "--objective", OBJECTIVE, "--seed", SEED, "--duration", DURATION, "--out", out)
    return out


@pytest.fixture(scope="module")
def driven(world, trial_config):
    return drive(world, trial_config, OBJECTIVE, SEED, DURATION)


def cli_rows(path):
    lines = path.read_text().splitlines()
    assert lines[0] == "t,roi_entropy,map_entropy,x,y,z,yaw,plan_ms"
    return [line.split(",") for line in lines[1:]]


def test_the_python_loop_equals_coexplore_trial(driven, cli_trial, tmp_path):
    ex, rows, trajectory, distance = driven
    assert len(rows) == DURATION + 1
    # Every mapping step's position, as trajectory.ply stores it (float32).
    np.testing.assert_array_equal(trajectory, read_ply_xyz(cli_trial / "trajectory.ply"))
    assert np.ptp(trajectory[:, 0]) + np.ptp(trajectory[:, 1]) > 1.0, "the robot flew"
    # The per-second series as timeseries.csv prints it (all but the planning times).
    for ours, theirs in zip(rows, cli_rows(cli_trial / "timeseries.csv")):
        t, roi, total, x, y, z, yaw = ours
        assert float(theirs[0]) == t
        assert theirs[1:7] == ["%.6f" % roi, "%.6f" % total, "%.4f" % x, "%.4f" % y, "%.4f" % z, "%.5f" % yaw]
    # The entropies in full (summary.json keeps doubles exactly) and the map.
    summary = json.loads((cli_trial / "summary.json").read_text())
    assert summary["roi_entropy_initial"] == rows[0][1] and summary["map_entropy_initial"] == rows[0][2]
    assert summary["roi_entropy_final"] == ex.map.roi_entropy_bits
    assert summary["map_entropy_final"] == ex.map.map_entropy_bits
    # Eigen's norm sums the squares in its own order: equal to the last bits only.
    assert distance == pytest.approx(summary["distance_m"], rel=1e-12)
    ex.save(tmp_path / "map")
    assert (tmp_path / "map" / "map.bt").read_bytes() == (cli_trial / "map.bt").read_bytes()


def test_simulate_trial_equals_the_loop_and_the_cli(world, driven, cli_trial):
    ex, rows, trajectory, _ = driven
    r = coexplore.simulate_trial(world, OBJECTIVE, SEED, DURATION)
    for i, name in enumerate(["t", "roi_entropy", "map_entropy", "x", "y", "z", "yaw"]):
        np.testing.assert_array_equal(r.series[name], rows[:, i], err_msg=name)
    assert r.series["plan_ms"][:-1].min() > 0 and r.series["plan_ms"][-1] == 0  # no plan at the end
    np.testing.assert_array_equal(r.trajectory, trajectory)
    for name in ["log_odds", "distance", "roi"]:
        np.testing.assert_array_equal(getattr(r.map, name), getattr(ex.map, name), err_msg=name)
    summary = json.loads((cli_trial / "summary.json").read_text())
    assert {k: v for k, v in r.summary.items() if k not in TIMING} == \
        {k: v for k, v in summary.items() if k not in TIMING}


def test_run_trial_returns_arrays_and_a_dict(world):
    result = coexplore.run_trial(world, OBJECTIVE, SEED, 3.0)
    assert type(result) is tuple and len(result) == 2
    series, summary = result
    full = coexplore.simulate_trial(world, OBJECTIVE, SEED, 3.0)
    assert type(series) is dict and sorted(series) == sorted(full.series)
    for name, column in series.items():
        assert isinstance(column, np.ndarray) and column.dtype == np.float64 and column.shape == (4,), name
        if name != "plan_ms":
            np.testing.assert_array_equal(column, full.series[name], err_msg=name)
    assert type(summary) is dict
    assert {k: v for k, v in summary.items() if k not in TIMING} == \
        {k: v for k, v in full.summary.items() if k not in TIMING}


def test_render_depth_path(world, tmp_path):
    """The same frames as depth images: not bit for bit (see the module's
    docstring) but the same map to within a few cells. Measured: 62 of 44666
    observed cells differ, all just behind the wall's far face (y = -4.8 m),
    which is also a plane of cell faces, so the last bit of a hit there decides
    its cell (free from the points, occupied from the depth images); the final
    ROI entropy differs by 0.04%. The frames are taken
    along the exact loop's path: a robot planning on the depth-fused map flies
    the same path only until the first cell that differs changes a score (at
    seed 3, 19.4 s), and then explores differently. The trial's robot camera
    casts rays at every 4th of its used pixels (robot_extra_downsample), which
    no depth image holds: both maps here cast as many rays from every 8th pixel."""
    config = tmp_path / "every_8th_pixel.yaml"
    config.write_text("trial:\n  robot_extra_downsample: 1\nrobot:\n  downsample: 8\n")
    tc = coexplore.load_trial_config(config)
    exact, rows, _, _ = drive(world, tc, OBJECTIVE, SEED, DURATION)
    cfg = tc.explorer_config(world)
    ex = coexplore.Explorer(cfg, OBJECTIVE)
    cam = cfg.human_camera
    ex.add_human_view(0.0, world.human_pose, depth=world.render_depth(world.human_pose, cam), camera=cam)
    cam = cfg.robot_camera
    for t, pose in drive.frames:
        ex.add_robot_frame(t, pose, depth=world.render_depth(pose, cam), camera=cam)
    np.testing.assert_array_equal(ex.map.roi, exact.map.roi)  # the ROI is the view's frustum: no rays involved
    state = exact.map.state()
    differing = np.count_nonzero(state != ex.map.state())
    observed = np.count_nonzero(state != 0)
    relative = abs(ex.map.roi_entropy_bits - exact.map.roi_entropy_bits) / exact.map.roi_entropy_bits
    print(f"depth path: {differing} of {observed} observed cells differ, ROI entropy off by {relative:.2g}")
    assert differing <= 5e-3 * observed, (differing, observed)
    assert relative < 5e-3
