"""score_viewpoints gives the planner's scores; heatmap2d gives what
`coexplore heatmap` writes; plans have the documented fields."""

import math

import numpy as np
import pytest

import coexplore
from conftest import EXAMPLE, read_observation_pose, read_ply_xyz, run_cli


@pytest.fixture(scope="module")
def planned():
    ex = coexplore.Explorer(coexplore.load_config(EXAMPLE / "config.yaml"), "oavi")
    ex.add_human_view(0.0, read_observation_pose(EXAMPLE / "human.yaml"), points=read_ply_xyz(EXAMPLE / "human_cloud.ply"))
    plan = ex.plan(0.0, [1.0, 0.0, 1.6], 0.0)
    return ex, plan


def test_plan_fields(planned):
    ex, plan = planned
    assert plan.outcome in {"best", "uninformative", "fallback_turn", "fallback_hover", "no_safe_motion"}
    forward = [c for c in plan.candidates if c.kind == "forward"]
    assert len(plan.candidates) == len(forward) + 3  # two turns in place, then hover
    assert [c.kind for c in plan.candidates[len(forward):]] == ["turn_in_place", "turn_in_place", "hover"]
    assert any(c.feasible for c in forward)
    for c in forward:
        assert c.feasible == (c.reason == "none")
        assert c.feasible == (not math.isnan(c.score))  # every feasible forward motion is scored
    if plan.outcome == "best":
        best = max(range(len(forward)), key=lambda i: (forward[i].score if forward[i].feasible else -math.inf, -i))
        assert plan.chosen == best and plan.score == forward[best].score
    traj = plan.trajectory
    assert traj.ndim == 2 and traj.shape[1] == 4 and len(traj) == len(plan.times)
    np.testing.assert_allclose(traj[0, :3], [1.0, 0.0, 1.6], atol=1e-12)
    np.testing.assert_allclose(np.diff(plan.times)[:-1], 1.0 / ex.config.mapping_rate_hz, rtol=1e-9)
    # The trajectory's end is where the chosen motion was scored.
    end = plan.candidates[plan.chosen].end_pose if plan.chosen >= 0 else None
    if end is not None:
        np.testing.assert_allclose(traj[-1, :3], end[:3, 3], atol=1e-9)
        np.testing.assert_allclose(coexplore.camera_pose_from_yaw(traj[-1, :3], traj[-1, 3]), end, atol=1e-9)
    assert plan.plan_ms > 0
    state = ex.reference_state(plan.times[-1])
    np.testing.assert_allclose(state.position, traj[-1, :3], atol=1e-9)


def test_score_viewpoints_are_the_planners_scores(planned):
    ex, plan = planned
    scored = [c for c in plan.candidates if c.feasible and not math.isnan(c.score)]
    assert len(scored) > 3
    poses = np.stack([c.end_pose for c in scored])
    scores = coexplore.score_viewpoints(ex.map, "oavi", poses)
    assert scores.dtype == np.float64 and scores.shape == (len(scored),)
    np.testing.assert_array_equal(scores, [c.score for c in scored])  # bit for bit
    # A list of poses works too, and the other objectives differ.
    assert coexplore.score_viewpoints(ex.map, "oavi", list(poses))[0] == scores[0]
    csqmi = coexplore.score_viewpoints(ex.map, "csqmi", poses)
    assert np.all(np.isfinite(csqmi)) and not np.array_equal(csqmi, scores)


def test_oavi_scores_need_a_map_that_keeps_distances(planned):
    """A CSQMI engine skips eq. 1, so OAVI on its map is refused, not silently wrong;
    with always_update_distance its map scores as the OAVI engine's."""
    ex, plan = planned
    poses = np.stack([c.end_pose for c in plan.candidates if c.feasible and not math.isnan(c.score)])
    human = (read_observation_pose(EXAMPLE / "human.yaml"), read_ply_xyz(EXAMPLE / "human_cloud.ply"))
    config = coexplore.load_config(EXAMPLE / "config.yaml")
    csqmi = coexplore.Explorer(config, "csqmi")
    csqmi.add_human_view(0.0, human[0], points=human[1])
    assert np.isinf(csqmi.map.distance).all()
    with pytest.raises(ValueError, match="reads eq. 1's distances"):
        coexplore.score_viewpoints(csqmi.map, "oavi", poses)
    config.always_update_distance = True
    kept = coexplore.Explorer(config, "csqmi")
    kept.add_human_view(0.0, human[0], points=human[1])
    np.testing.assert_array_equal(kept.map.distance, ex.map.distance)
    np.testing.assert_array_equal(coexplore.score_viewpoints(kept.map, "oavi", poses),
                                  coexplore.score_viewpoints(ex.map, "oavi", poses))


def test_heatmap2d_equals_the_cli_csvs(cli, tmp_path):
    maps = coexplore.heatmap2d()
    names = ["csqmi", "roi_csqmi", "uncertainty", "roi", "proximity", "oavi"]
    assert list(maps) == names
    run_cli(cli, "heatmap", "--no-plots", "--out", tmp_path)
    for name in names:
        a = maps[name]
        assert a.shape == (100, 100) and a.dtype == np.float64
        text = "".join(",".join("" if math.isnan(v) else "%.10g" % v for v in row) + "\n" for row in a)
        assert text == (tmp_path / f"{name}.csv").read_text(), name
    occupied = np.loadtxt(tmp_path / "map.csv", delimiter=",") == 3
    assert occupied.any()
    for name in names:
        np.testing.assert_array_equal(np.isnan(maps[name]), occupied)
