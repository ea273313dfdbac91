"""The bundled example fused from numpy equals what `coexplore map` writes for
it, cell for cell: the numpy pipeline reads the PLY, the PNG and the poses
itself, and the CLI's map.bt and cells.ply are decoded independently."""

import json

import numpy as np
import pytest

import coexplore
from conftest import (EXAMPLE, decode_bt, read_cells_ply, read_depth_png, read_observation_pose, read_ply_xyz,
                      run_cli)

ROI_RGB = {(40, 200, 70), (240, 200, 30)}  # io/map_writers.h: ROI, ROI and occupied
OCCUPIED_RGB = {(220, 40, 40), (240, 200, 30)}


@pytest.fixture(scope="module")
def cli_map(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "map"
    run_cli(cli, "map", "--config", EXAMPLE / "config.yaml", "--human", EXAMPLE / "human.yaml",
            "--robot", EXAMPLE / "robot.yaml", "--out", out)
    return out


@pytest.fixture(scope="module")
def explorer():
    ex = coexplore.Explorer(coexplore.load_config(EXAMPLE / "config.yaml"), "oavi")
    cloud = read_ply_xyz(EXAMPLE / "human_cloud.ply")  # camera frame, float32
    ex.add_human_view(0.0, read_observation_pose(EXAMPLE / "human.yaml"), points=cloud)
    camera = ex.config.robot_camera  # depth_scale 0.001, as robot.yaml says
    ex.add_robot_frame(1.0, read_observation_pose(EXAMPLE / "robot.yaml"),
                       depth=read_depth_png(EXAMPLE / "robot_depth.png"), camera=camera)
    return ex


def test_states_equal_the_cli_octree(explorer, cli_map):
    m = explorer.map
    bt = decode_bt(cli_map / "map.bt", m.shape, m.origin, m.resolution)
    state = m.state()
    assert (bt != 0).sum() > 1000, "the example observes cells"
    np.testing.assert_array_equal(state, bt)
    # The log-odds view says the same: an observed cell at or above 0 is occupied.
    np.testing.assert_array_equal(np.where(bt == 0, 0, np.where(m.log_odds >= 0, 2, 1)), bt)
    assert np.all(m.log_odds[bt == 0] == 0)


def test_roi_and_occupied_cells_equal_the_cli_cells_ply(explorer, cli_map):
    m = explorer.map
    centres, colours = read_cells_ply(cli_map / "cells.ply")
    cells = m.world_to_cell(centres.astype(np.float64))
    np.testing.assert_allclose(m.cell_to_world(cells), centres, atol=1e-5)
    roi = np.zeros(m.shape, dtype=bool)
    occupied = np.zeros(m.shape, dtype=bool)
    for (ix, iy, iz), c in zip(cells, map(tuple, colours)):
        roi[ix, iy, iz] = c in ROI_RGB
        occupied[ix, iy, iz] = c in OCCUPIED_RGB
    assert roi.sum() > 1000
    np.testing.assert_array_equal(m.roi, roi)
    np.testing.assert_array_equal(m.state() == 2, occupied)


def test_stats_equal_the_cli_stats(explorer, cli_map, tmp_path):
    """stats() has the keys of stats.json, whoever writes it: `coexplore map`,
    Explorer.save, and a finished trial's map; here the values are equal too
    (the same inputs into the same engine)."""
    cli = json.loads((cli_map / "stats.json").read_text())
    ours = explorer.map.stats()
    explorer.save(tmp_path / "saved")
    saved = json.loads((tmp_path / "saved" / "stats.json").read_text())
    trial = coexplore.simulate_trial("single_wall", "csqmi", 0, duration=1.0).map.stats()
    assert set(ours) == set(cli) == set(saved) == set(explorer.stats()) == set(trial), \
        (set(ours) ^ set(cli), set(ours) ^ set(saved), set(ours) ^ set(trial))
    assert ours == cli == saved
    assert ours["observations"] == 2 and ours["skipped_nonfinite"] == 0 and trial["observations"] > 10
    # The running entropy sum the engine keeps is the sum over the view's cells.
    a = np.abs(explorer.map.log_odds.astype(np.float64))
    e = np.exp(-a)
    h = (np.log1p(e) + a * e / (1 + e)) / np.log(2)  # H of a log-odds (map/entropy.h)
    assert h.sum() == pytest.approx(cli["map_entropy_bits"], rel=1e-9)
    assert h[explorer.map.roi].sum() == pytest.approx(cli["roi_entropy_bits"], rel=1e-9)


def test_save_writes_the_cli_files(explorer, cli_map, tmp_path):
    explorer.save(tmp_path / "saved")
    for name in ["map.bt", "cells.ply"]:
        assert (tmp_path / "saved" / name).read_bytes() == (cli_map / name).read_bytes(), name
    saved = json.loads((tmp_path / "saved" / "stats.json").read_text())
    assert saved == explorer.stats()
    assert saved["human_views"]["frames"] == 1 and saved["robot_frames"]["frames"] == 1


def test_layout_indexes_cells_by_x_y_z(explorer):
    m = explorer.map
    nx, ny, nz = m.shape
    assert m.log_odds.strides == (4, 4 * nx, 4 * nx * ny)
    assert m.log_odds.flags.f_contiguous and m.distance.flags.f_contiguous and m.roi.flags.f_contiguous
    # The wall of the example stands at x = 6.15 m, |y| <= 4.5 m, 3 m high, in
    # front of the human at the origin: the cell holding its face is occupied,
    # the cell between the human and the box is free.
    wall = m.world_to_cell([6.2, 0.9, 2.0])
    assert m.state()[tuple(wall)] == 2
    assert m.log_odds[tuple(wall)] > 0
    np.testing.assert_allclose(m.cell_to_world(wall), m.origin + (wall + 0.5) * m.resolution)
    free = m.world_to_cell([2.0, 0.0, 1.6])
    assert m.state()[tuple(free)] == 1
    # distance (eq. 1): 0 at the hit cell, growing away from it along the rays.
    assert m.distance[tuple(wall)] == 0.0
    assert 0.0 < m.distance[tuple(free)] < np.inf
