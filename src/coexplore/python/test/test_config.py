"""load_config reads the config files the commands take: `coexplore map`'s
(the example) and `coexplore replay`'s (a recording's config.yaml, with its
objective, planning and replay sections), and refuses what the commands refuse,
with their one-line message."""

import json
import subprocess

import pytest

import coexplore
from conftest import EXAMPLE, SOURCE_DIR, run_cli

RECORDING = SOURCE_DIR / "examples" / "recorded_trial" / "recording"


def replay_config(tmp_path):
    """The recording's config with its replay section's every key set."""
    path = tmp_path / "replay.yaml"
    text = (RECORDING / "config.yaml").read_text().replace("replay:\n  objective: oavi\n", "")
    path.write_text(text + "replay:\n  objective: csqmi\n  max_pose_gap: 0.1\n")
    return path


def test_what_map_and_replay_take_loads(cli, tmp_path):
    replay = replay_config(tmp_path)
    for i, config in enumerate([EXAMPLE / "config.yaml", RECORDING / "config.yaml", replay]):
        out = tmp_path / f"map{i}"
        run_cli(cli, "map", "--config", config, "--human", EXAMPLE / "human.yaml", "--out", out)
        c = coexplore.load_config(config)
        # The same grid the command built from it.
        grid = json.loads((out / "stats.json").read_text())["grid"]
        ex = coexplore.Explorer(c)
        assert ex.map.stats()["grid"] == grid, config
        assert list(ex.map.shape) == grid["dims"], config
    run_cli(cli, "replay", "--config", replay, "--human", RECORDING / "human", "--robot", RECORDING / "robot",
            "--out", tmp_path / "replayed")
    c = coexplore.load_config(replay)
    # The sections beside the map's are read, not skipped: the recording's planner and cameras.
    assert c.planning_rate_hz == 1.0 and c.mapping_rate_hz == 10.0
    assert (c.robot_camera.width, c.human_camera.width) == (48, 96)


def refused(cli, command, config, *args):
    """The one line `coexplore COMMAND` prints for a config it refuses (exit 1)."""
    r = subprocess.run([cli, command, "--config", str(config), *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 1, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    return lines[0]


@pytest.mark.parametrize("extra, line, needle", [
    ("repaly:\n  objective: oavi\n", 1, "repaly: unknown top-level key (known: grid, human, objective, planning, "
                                     "replay, robot, sim, study)"),
    ("objective:\n  alpha: 1\n", 2, "objective.alpha: unknown key"),
])
def test_what_the_commands_refuse_is_refused_with_their_message(cli, tmp_path, extra, line, needle):
    bad = tmp_path / "bad.yaml"
    bad.write_text((EXAMPLE / "config.yaml").read_text() + extra)
    where = f"{bad}:{(EXAMPLE / 'config.yaml').read_text().count(chr(10)) + line}: {needle}"
    with pytest.raises(ValueError) as e:
        coexplore.load_config(bad)
    assert str(e.value).startswith(where), str(e.value)
    assert "\n" not in str(e.value)
    mapped = refused(cli, "map", bad, "--human", EXAMPLE / "human.yaml", "--out", tmp_path / "m")
    replayed = refused(cli, "replay", bad, "--human", RECORDING / "human", "--robot", RECORDING / "robot",
                       "--out", tmp_path / "r")
    assert str(e.value) in mapped and str(e.value) in replayed
