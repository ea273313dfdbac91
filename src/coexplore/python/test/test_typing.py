"""Type checkers see the stub: mypy (Debian's python3-mypy) finds the stub-only
package coexplore-stubs beside the module, accepts a script that uses the API
as documented and flags each wrong call. check_with_mypy is also run on the
installed tree (test_install.py)."""

import os
import pathlib
import subprocess

import pytest

import coexplore

GOOD = '''\
import numpy as np
import numpy.typing as npt
import coexplore

config = coexplore.load_config("config.yaml")
config.always_update_distance = True
ex = coexplore.Explorer(config, objective="roi_csqmi")
again = coexplore.Explorer(ex.config)
keeps: bool = ex.map.config.always_update_distance
report = ex.add_human_view(0.0, np.eye(4), points=np.zeros((10, 3), np.float32))
ex.add_robot_frame(0.1, np.eye(4), depth=np.zeros((48, 64), np.uint16), camera=config.robot_camera)
plan: coexplore.Plan = ex.plan(0.1, [1.0, 0.0, 1.6], 0.0, velocity=None)
plan = ex.plan(0.2, ex.reference_state(0.2))
chosen: int = plan.chosen
trajectory: npt.NDArray[np.float64] = plan.trajectory
feasible = [c.feasible for c in plan.candidates]
m = ex.map
log_odds: npt.NDArray[np.float32] = m.log_odds
cells: npt.NDArray[np.int64] = m.world_to_cell([[0.0, 0.0, 1.0]])
stats: dict = m.stats()
scores = coexplore.score_viewpoints(m, "oavi", np.stack([np.eye(4)]))
maps = coexplore.heatmap2d()
world = coexplore.load_world("single_wall")
depth: npt.NDArray[np.float32] = world.render_depth(world.human_pose, coexplore.Camera.d455(10.0, 4))
series, summary = coexplore.run_trial(world, "oavi", 0, 10.0)
t: npt.NDArray[np.float64] = series["t"]
final: float = summary["roi_entropy_final"]
trial_map: coexplore.Map = coexplore.simulate_trial("cave", "csqmi", 1, config="study.yaml").map
ex.save("out")
'''

# Each line a wrong call or a wrong use of a result.
BAD = '''\
import numpy as np
import coexplore

ex = coexplore.Explorer("config.yaml", objective="ovai")
ex.plan("soon", [1.0, 0.0, 1.6], 0.0)
ex.add_human_view(0.0, np.eye(4), cloud=np.zeros((10, 3)))
coexplore.score_viewpoints(ex, "oavi", np.eye(4))
ex.map.resolution = 0.5
coexplore.run_trial("single_wall", "oavi", 0, 1.0).map
name: int = ex.objective
coexplore.load_world()
ex.config.always_update_distance = True
'''
BAD_LINES = set(range(4, 13))


def check_with_mypy(site, tmp_path):
    """Runs mypy on GOOD and BAD with only `site` on the module path: no
    error in GOOD, an error on each of BAD_LINES and on no other line."""
    try:
        import mypy  # noqa: F401
    except ImportError:
        pytest.fail("needs Debian's python3-mypy (scripts/setup.sh installs it)")
    (tmp_path / "good.py").write_text(GOOD)
    (tmp_path / "bad.py").write_text(BAD)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "MYPYPATH")}
    env["PYTHONPATH"] = str(site)
    r = subprocess.run(["/usr/bin/python3", "-m", "mypy", "--cache-dir", os.devnull, "--no-error-summary",
                        "--hide-error-context", "good.py", "bad.py"],
                       capture_output=True, text=True, env=env, cwd=tmp_path)
    errors = [line for line in r.stdout.splitlines() if ": error: " in line]
    assert not [e for e in errors if not e.startswith("bad.py:")], r.stdout
    flagged = {int(e.split(":")[1]) for e in errors}
    assert flagged == BAD_LINES, r.stdout


def test_mypy_checks_calls_against_the_stub(tmp_path):
    check_with_mypy(pathlib.Path(coexplore.__file__).parent, tmp_path)
