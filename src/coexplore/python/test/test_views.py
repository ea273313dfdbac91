"""The map's arrays are views: the same numpy objects show what later frames
fused, they are read-only, and they keep the engine alive."""

import gc
import weakref

import numpy as np
import pytest

import coexplore
from conftest import EXAMPLE, read_depth_png, read_observation_pose, read_ply_xyz


def human_only():
    ex = coexplore.Explorer(EXAMPLE / "config.yaml")  # a path works as the config too
    ex.add_human_view(0.0, read_observation_pose(EXAMPLE / "human.yaml"), points=read_ply_xyz(EXAMPLE / "human_cloud.ply"))
    return ex


def robot_frame(ex, t=1.0):
    return ex.add_robot_frame(t, read_observation_pose(EXAMPLE / "robot.yaml"),
                              depth=read_depth_png(EXAMPLE / "robot_depth.png"), camera=ex.config.robot_camera)


def test_views_show_later_frames():
    ex = human_only()
    m = ex.map
    log_odds, distance, roi = m.log_odds, m.distance, m.roi
    before_l, before_d, before_r = log_odds.copy(), distance.copy(), roi.copy()
    report = robot_frame(ex)
    assert report["points"] > 0 and report["scan"]["rays"] > 0
    # The same objects, new values: the robot's frame changed cells.
    changed = np.count_nonzero(log_odds != before_l)
    assert changed > 100
    assert np.count_nonzero(distance != before_d) > 0
    np.testing.assert_array_equal(log_odds, ex.map.log_odds)
    np.testing.assert_array_equal(distance, ex.map.distance)
    # A robot frame leaves the ROI alone; a second human view grows it in place.
    np.testing.assert_array_equal(roi, before_r)
    turned = read_observation_pose(EXAMPLE / "robot.yaml")
    ex.add_human_view(2.0, turned, points=np.zeros((0, 3), np.float32))
    assert roi.sum() > before_r.sum()
    assert np.all(roi[before_r])  # a union of frusta
    assert ex.map.stats()["roi"] == roi.sum()


def test_views_are_read_only_and_zero_copy():
    ex = human_only()
    m = ex.map
    assert m is ex.map  # one map object per engine
    for view, dtype in [(m.log_odds, np.float32), (m.distance, np.float32), (m.roi, np.bool_)]:
        assert view.dtype == dtype and view.shape == m.shape
        assert not view.flags.writeable and not view.flags.owndata
        with pytest.raises(ValueError):
            view[0, 0, 0] = 1
    assert m.log_odds.__array_interface__["data"][0] == ex.map.log_odds.__array_interface__["data"][0]
    assert m.state().flags.owndata  # state() is a fresh array of codes


def test_a_view_keeps_the_engine_alive():
    ex = human_only()
    view = ex.map.log_odds
    expected = view.copy()
    roi_cells = ex.map.stats()["roi"]
    del ex
    gc.collect()
    clutter = [np.full(1 << 20, 7.0, np.float32) for _ in range(64)]  # reuse any memory that was freed
    np.testing.assert_array_equal(view, expected)
    assert isinstance(view.base, coexplore.Map)  # the view's owner, which holds the engine
    assert view.base.stats()["roi"] == roi_cells
    map_ref = weakref.ref(view.base)
    del view, clutter
    gc.collect()
    assert map_ref() is None  # nothing else held it


def test_a_finished_trial_map_is_viewed_too():
    trial = coexplore.simulate_trial("single_wall", "oavi", 0, duration=1.0)
    m = trial.map
    assert m.log_odds.shape == m.shape and not m.log_odds.flags.writeable
    assert m.stats()["roi"] == m.roi.sum() > 0
    assert m.map_entropy_bits == trial.summary["map_entropy_final"]
