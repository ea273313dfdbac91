#!/usr/bin/python3
"""Explore a simulated world from Python: the human's one depth view marks the
region of interest, then the robot plans 30 times, flying each plan and fusing
its depth frames, and the script plots the ROI and the map entropy.

    /usr/bin/python3 examples/python/explore.py [--world room_small_single_wall]
        [--objective oavi] [--steps 30] [--out explore.png]

Needs the coexplore module on the path (installed, or PYTHONPATH pointing at
build/src/coexplore/python) and Debian's python3-matplotlib.
"""

import argparse

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import coexplore  # noqa: E402


def explore(world_name, objective, steps):
    """Runs the loop; returns the world, the engine and the per-step records."""
    world = coexplore.load_world(world_name)
    config = coexplore.load_trial_config().explorer_config(world)
    ex = coexplore.Explorer(config, objective)
    human_cam = config.human_camera
    # The robot's D455 at every 8th pixel: about the rays a study's trial casts
    # (every 2nd pixel, then every 4th ray), at the configured robot range.
    robot_cam = coexplore.Camera.d455(config.robot_camera.max_range, 8)

    # The human's view, as a depth image in metres (a real camera's uint16
    # image would be passed the same way, scaled by camera.depth_scale).
    depth = world.render_depth(world.human_pose, human_cam)
    ex.add_human_view(0.0, world.human_pose, depth=depth, camera=human_cam)

    # The robot starts where a trial with seed 0 starts (near the human, in
    # space the human saw free), looking where the human looks.
    position = coexplore.load_trial_config().robot_start(world, seed=0)
    state = coexplore.RobotState(position, world.human_yaw)
    t, period = 0.0, 1.0 / config.planning_rate_hz
    records = [(t, ex.map.roi_entropy_bits, ex.map.map_entropy_bits, *position)]
    for _ in range(steps):
        plan = ex.plan(t, state)
        # Fly one planning period of the plan, taking a frame at each sample.
        for tk, (x, y, z, yk) in zip(plan.times, plan.trajectory):
            if tk >= t + period - 1e-9:
                break
            pose = coexplore.camera_pose_from_yaw([x, y, z], yk)
            ex.add_robot_frame(tk, pose, depth=world.render_depth(pose, robot_cam), camera=robot_cam)
        t += period
        state = ex.reference_state(t)
        records.append((t, ex.map.roi_entropy_bits, ex.map.map_entropy_bits, *state.position))
        print(f"t = {t:4.1f} s: {plan.outcome:13s} score {plan.score:9.3f}, "
              f"ROI entropy {ex.map.roi_entropy_bits:8.1f} bits")
    return world, ex, np.array(records)


def plot(world, ex, records, out):
    """Left: ROI and map entropy over time. Right: a top-down view of the map
    (ROI cells, occupied cells) and the robot's path."""
    m = ex.map
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.5))
    a.plot(records[:, 0], records[:, 1], "g-", label="ROI entropy")
    a.set_xlabel("time (s)")
    a.set_ylabel("ROI entropy (bits)", color="g")
    a2 = a.twinx()  # the map holds far more cells than the ROI
    a2.plot(records[:, 0], records[:, 2], "k--", label="map entropy")
    a2.set_ylabel("map entropy (bits)")
    a.set_title(f"{ex.objective}: entropy while exploring")
    # Views are (nx, ny, nz), indexed [ix, iy, iz]; the cells 0.5 to 3 m above
    # the floor, reduced over z, give (nx, ny) images, drawn with x across.
    z = m.origin[2] + (np.arange(m.shape[2]) + 0.5) * m.resolution - world.box_min[2]
    band = (z > 0.5) & (z < 3.0)
    state = m.state()[:, :, band]
    image = np.zeros(m.shape[:2] + (3,))
    image[(state == 1).any(axis=2)] = [0.55, 0.55, 0.55]
    image[m.roi[:, :, band].any(axis=2)] = [0.6, 0.9, 0.6]
    image[(state == 2).any(axis=2)] = [0.8, 0.1, 0.1]
    lo, hi = m.origin, m.origin + np.array(m.shape) * m.resolution
    b.imshow(image.transpose(1, 0, 2), origin="lower", extent=[lo[0], hi[0], lo[1], hi[1]])
    b.plot(records[:, 3], records[:, 4], "k.-", markersize=3, label="robot")
    b.plot(*world.human_pose[:2, 3], "b^", label="human")
    b.set_xlabel("x (m)")
    b.set_ylabel("y (m)")
    b.legend(loc="upper right")
    b.set_title(f"{world.name}, 0.5-3 m up: free grey, ROI green, occupied red", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=100)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--world", default="room_small_single_wall")
    p.add_argument("--objective", default="oavi", choices=["csqmi", "roi_csqmi", "oavi"])
    p.add_argument("--steps", type=int, default=30)
    p.add_argument("--out", default="explore.png")
    args = p.parse_args()
    world, ex, records = explore(args.world, args.objective, args.steps)
    plot(world, ex, records, args.out)
    print(f"ROI entropy {records[0, 1]:.0f} -> {records[-1, 1]:.0f} bits; wrote {args.out}")


if __name__ == "__main__":
    main()
