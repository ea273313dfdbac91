"""Threads: the long calls release the GIL, and a call that waits for an
engine busy on another thread waits without it, so other Python threads run.

With a huge switch interval a thread gives up the GIL only by blocking or by
releasing it, so the main thread runs while another thread is inside a call
only if that call released the GIL."""

import contextlib
import sys
import threading
import time

import numpy as np
import pytest

import coexplore
from conftest import EXAMPLE, read_depth_png, read_observation_pose, read_ply_xyz


@contextlib.contextmanager
def no_preemption():
    old = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    try:
        yield
    finally:
        sys.setswitchinterval(old)


class Worker:
    """`call` on a thread of its own; start() returns once the thread has
    entered it and given up the GIL (by releasing it, or by finishing)."""

    def __init__(self, call):
        self.call, self.entered, self.done, self.error = call, threading.Event(), False, None
        self.thread = threading.Thread(target=self.run)

    def run(self):
        self.entered.set()
        try:
            self.call()
        except BaseException as e:  # reported by join(), not lost with the thread
            self.error = e
        self.done = True

    def start(self):
        self.thread.start()
        self.entered.wait()
        return self

    def join(self):
        self.thread.join()
        if self.error is not None:
            raise self.error


def released(call, attempts=20):
    """True if the main thread ran while `call` was unfinished. A short call
    may end before the main thread is scheduled, hence the attempts; a call
    holding the GIL fails every one. A call that raises fails the test."""
    with no_preemption():
        for _ in range(attempts):
            w = Worker(call).start()
            seen_running = not w.done
            w.join()
            if seen_running:
                return True
    return False


def released_from_the_start(call, attempts=5):
    """True if the main thread ran within the first half of `call`: a call
    that holds the GIL through its first part (loading a world) and releases
    it only for the rest fails every attempt, which `released` cannot tell."""
    with no_preemption():
        for _ in range(attempts):
            t0 = time.perf_counter()
            w = Worker(call).start()
            t1 = time.perf_counter()
            w.join()
            if t1 - t0 < 0.5 * (time.perf_counter() - t0):
                return True
    return False


def waits_without_gil(busy, call, attempts=10):
    """True if `call`, made while `busy` holds the engine on another thread,
    waits for it with the GIL released: the main thread runs while `busy` is
    still running and `call` is unfinished. A call that holds the GIL while
    it waits (or takes no lock and holds it throughout) fails every attempt."""
    with no_preemption():
        for _ in range(attempts):
            a = Worker(busy).start()
            time.sleep(0.01)  # lets `busy` take the engine's lock
            b = Worker(call).start()
            seen_waiting = not a.done and not b.done
            a.join()
            b.join()
            if seen_waiting:
                return True
    return False


@pytest.fixture
def ex():
    e = coexplore.Explorer(coexplore.load_config(EXAMPLE / "config.yaml"))
    e.add_human_view(0.0, read_observation_pose(EXAMPLE / "human.yaml"), points=read_ply_xyz(EXAMPLE / "human_cloud.ply"))
    e.plan(0.0, [1.0, 0.0, 1.6], 0.0)
    return e


def test_long_calls_release_the_gil(ex):
    robot = read_observation_pose(EXAMPLE / "robot.yaml")
    depth = read_depth_png(EXAMPLE / "robot_depth.png")
    cloud = read_ply_xyz(EXAMPLE / "human_cloud.ply")
    human = read_observation_pose(EXAMPLE / "human.yaml")
    assert released(lambda: ex.add_human_view(0.5, human, points=cloud))
    assert released(lambda: ex.add_robot_frame(1.0, robot, depth=depth, camera=ex.config.robot_camera))
    assert released(lambda: ex.plan(1.0, [1.0, 0.0, 1.6], 0.0))
    poses = np.stack([human] * 200)
    assert released(lambda: coexplore.score_viewpoints(ex.map, "csqmi", poses))
    assert released(lambda: coexplore.heatmap2d())
    world = coexplore.load_world("single_wall")
    cam = coexplore.Camera.d455(10.0, 1)
    assert released(lambda: world.render_depth(world.human_pose, cam))
    assert released(lambda: coexplore.run_trial(world, "csqmi", 0, duration=1.0))


def test_building_a_large_map_releases_the_gil(tmp_path):
    # The example's box at 0.05 m: 240 x 240 x 96 cells, a few tenths of a second to fill.
    text = (EXAMPLE / "config.yaml").read_text().replace("resolution: 0.3", "resolution: 0.05")
    assert "resolution: 0.05" in text
    (tmp_path / "fine.yaml").write_text(text)
    config = coexplore.load_config(tmp_path / "fine.yaml")
    assert released_from_the_start(lambda: coexplore.Explorer(config, "oavi"))


def test_run_trial_loads_a_named_world_without_the_gil():
    def load_cave_then_fail():  # loading the cave takes most of a second, the refused duration nothing
        with pytest.raises(ValueError, match="duration"):
            coexplore.run_trial("cave", "csqmi", 0, duration=-1.0)
    assert released_from_the_start(load_cave_then_fail)


def test_map_queries_release_the_gil(ex):
    m = ex.map
    rng = np.random.default_rng(0)
    points = m.origin + rng.uniform(0.0, 1.0, (1_000_000, 3)) * np.array(m.shape) * m.resolution
    cells = m.world_to_cell(points)
    assert released(lambda: m.world_to_cell(points))
    assert released(lambda: m.cell_to_world(cells))
    assert released(lambda: m.contains(points))


def test_a_call_that_raises_is_not_taken_for_released(ex):
    with pytest.raises(ValueError):
        released(lambda: ex.plan(1.0, "bad", 0.0))


def test_calls_wait_for_a_busy_engine_without_the_gil(ex):
    # A fraction of a second of scoring under the engine's lock.
    poses = np.stack([read_observation_pose(EXAMPLE / "human.yaml")] * 1000)
    busy = lambda: coexplore.score_viewpoints(ex.map, "csqmi", poses)  # noqa: E731
    m = ex.map
    reads = {
        "reference_state": lambda: ex.reference_state(0.5),
        "roi_contains": lambda: ex.roi_contains([2.0, 0.0, 1.6]),
        "config": lambda: ex.config,
        "objective": lambda: ex.objective,
        "stats": lambda: ex.stats(),
        "map_entropy_bits": lambda: m.map_entropy_bits,
        "roi_entropy_bits": lambda: m.roi_entropy_bits,
        "state": lambda: m.state(),
    }
    for name, call in reads.items():
        assert waits_without_gil(busy, call), name
    assert ex.roi_contains([2.0, 0.0, 1.6]) and not ex.roi_contains([-1.0, 0.0, 1.6])
