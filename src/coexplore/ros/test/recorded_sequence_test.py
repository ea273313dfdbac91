#!/usr/bin/python3
"""A recorded sequence through coexplore_node, driven as a stranger's script
would drive it (ctest ros_recorded_sequence).

Each scenario starts `roscore` on a free port (so parallel ctest runs never
share a master), starts coexplore_node with the recording's config and no
odometry (the binary itself, or coexplore.launch through roslaunch), and runs
this file's `publish` mode: a rospy node that plays a TUM sequence pair
(human/ and robot/: depth.txt, depth/*.png, groundtruth.txt, camera.yaml) as
sensor_msgs/Image + CameraInfo and /tf (map -> each camera's optical frame),
counts the `plan` messages, and calls `save_map`. The plans must come one per
planning period of the stamps, every frame must be fused, and the saved map.bt
must agree with OctoMap fed the same frames (coexplore_octomap_reference).
The scenarios vary what strangers vary: wall or recording stamps (the first
at 0), /clock with or without use_sim_time, 16UC1 or 32FC1, TF before or
after the image, frame ids with a leading '/', camera_info without a
distortion model or none at all, real time or faster, and the node started
before or after the publisher. Every wait is bounded; every process is killed
whatever happens.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time

from ros_processes import kill, ros_env, start_master, stop_on_signals

# The saved map is the engine's grid written as OctoMap cells; OctoMap's own
# insert may put a ray past a cell edge the other way (its float rounding), as
# map/test/octomap_agreement_test.cc measures: 0.1 % of the cells at most.
CELL_AGREEMENT = 0.999


# ---------------------------------------------------------------------------
# The publisher: a rospy node (run as `recorded_sequence_test.py publish ...`).

def read_table(path):
    rows = []
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].split()
            if line:
                rows.append(line)
    return rows


def read_camera(path):
    import yaml
    with open(path) as f:
        return yaml.safe_load(f)


def read_sequence(folder, name):
    """(events, camera): events are (t, kind, name, payload) for the images and poses of one sequence."""
    import numpy as np
    from PIL import Image
    cam = read_camera(os.path.join(folder, "camera.yaml"))
    events = []
    for t, file in read_table(os.path.join(folder, "depth.txt")):
        units = np.array(Image.open(os.path.join(folder, file)), dtype=np.uint16)
        events.append((float(t), "image", name, units))
    for row in read_table(os.path.join(folder, "groundtruth.txt")):
        events.append((float(row[0]), "pose", name, [float(x) for x in row[1:]]))
    return events, cam


def publish(a):
    import numpy as np
    import rospy
    from geometry_msgs.msg import TransformStamped
    from nav_msgs.msg import Path
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import CameraInfo, Image
    from std_srvs.srv import Trigger
    from tf2_msgs.msg import TFMessage

    rospy.init_node("recorded_sequence_publisher", disable_signals=True)
    ns = a.ns.rstrip("/") + "/" if a.ns else ""
    prefix = "/" if a.slash_frames else ""
    world = prefix + "map"
    frames = {"human": prefix + "human_camera_optical", "robot": prefix + "robot_camera_optical"}
    events, cams = [], {}
    for name in ("human", "robot"):
        e, cams[name] = read_sequence(os.path.join(a.recording, name), name)
        events += e
    # Stamp order; at equal stamps the human's first, and each image before or
    # after its pose. A late first human view goes after the robot's events up
    # to human_delay (sent then, with its own stamp).
    rank = {"pose": 0, "image": 1} if a.tf == "before" else {"image": 0, "pose": 1}
    first_view = min(e[0] for e in events if e[2] == "human")

    def order(e):
        late = a.human_delay > 0 and e[2] == "human" and e[0] == first_view
        return (a.human_delay, 2, rank[e[1]]) if late else (e[0], e[2] != "human", rank[e[1]])
    events.sort(key=order)

    latch = {"human": True, "robot": False}
    depth_pub = {n: rospy.Publisher(ns + n + "/depth", Image, queue_size=200, latch=latch[n]) for n in latch}
    info_pub = {n: rospy.Publisher(ns + n + "/camera_info", CameraInfo, queue_size=200, latch=latch[n])
                for n in latch} if a.camera_info != "none" else {}
    tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=200)
    clock_pub = rospy.Publisher("/clock", Clock, queue_size=10) if a.clock else None
    plans = []
    rospy.Subscriber(ns + "plan", Path, lambda m: plans.append(
        {"t": m.header.stamp.to_sec(), "wall": time.monotonic(), "poses": len(m.poses), "frame": m.header.frame_id}))

    # Wait for the node, as a careful script does (/tf is not latched).
    deadline = time.monotonic() + a.connect_timeout
    pubs = list(depth_pub.values()) + list(info_pub.values()) + [tf_pub]
    while time.monotonic() < deadline and not all(p.get_num_connections() > 0 for p in pubs):
        time.sleep(0.05)
    if not all(p.get_num_connections() > 0 for p in pubs):
        print("publisher: coexplore_node did not subscribe", file=sys.stderr)
        return 2
    time.sleep(0.3)  # the node's connections back (plan, stats) come up too

    base = rospy.Time.now() if a.stamps == "wall" else rospy.Time(0)
    start = time.monotonic()
    last_clock = None
    for e in events:
        t, kind, name, payload = e
        delay = start + order(e)[0] / a.speed - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        stamp = base + rospy.Duration.from_sec(t) if a.stamps != "zero" else rospy.Time(0)
        if clock_pub and stamp != last_clock:
            clock_pub.publish(Clock(clock=stamp))
            last_clock = stamp
        if kind == "pose":
            tx, ty, tz, qx, qy, qz, qw = payload
            s = TransformStamped()
            s.header.stamp, s.header.frame_id, s.child_frame_id = stamp, world, frames[name]
            s.transform.translation.x, s.transform.translation.y, s.transform.translation.z = tx, ty, tz
            s.transform.rotation.x, s.transform.rotation.y, s.transform.rotation.z, s.transform.rotation.w = qx, qy, qz, qw
            tf_pub.publish(TFMessage(transforms=[s]))
            continue
        cam = cams[name]
        img = Image()
        img.header.stamp, img.header.frame_id = stamp, frames[name]
        img.height, img.width = payload.shape
        if a.encoding == "16UC1":
            data = payload.astype("<u2")
        else:
            data = (payload.astype(np.float64) * cam["depth_scale"]).astype("<f4")
            data[payload == 0] = np.nan  # REP 118: no return
        img.encoding, img.is_bigendian, img.step = a.encoding, 0, data.dtype.itemsize * img.width
        img.data = data.tobytes()
        depth_pub[name].publish(img)
        if name in info_pub:
            info = CameraInfo()
            info.header.frame_id = img.header.frame_id
            # "late": stamped apart from the image, as by a second call of rospy.Time.now().
            info.header.stamp = stamp + rospy.Duration(0, 1000000) if a.camera_info == "late" else stamp
            info.width, info.height = img.width, img.height
            info.K = [cam["fx"], 0, cam["cx"], 0, cam["fy"], cam["cy"], 0, 0, 1]
            if a.camera_info == "full":
                info.distortion_model, info.D = "plumb_bob", [0.0] * 5
                info.R = [1, 0, 0, 0, 1, 0, 0, 0, 1]
                info.P = [cam["fx"], 0, cam["cx"], 0, 0, cam["fy"], cam["cy"], 0, 0, 0, 1, 0]
            info_pub[name].publish(info)
    published = time.monotonic() - start

    # The last plan is due at the last robot frame on a planning time; then save.
    expected = a.expect_plans
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline and len(plans) < expected:
        time.sleep(0.05)
    time.sleep(0.5)  # a plan too many would come now
    rospy.wait_for_service(ns + "save_map", timeout=10)
    saved = rospy.ServiceProxy(ns + "save_map", Trigger)()
    with open(a.out, "w") as f:
        json.dump({"plans": plans, "published_s": published,
                   "base": base.to_sec(), "save": {"success": saved.success, "message": saved.message}}, f)
    return 0


# ---------------------------------------------------------------------------
# The driver.

def wait_for_text(path, text, timeout):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        with open(path, errors="replace") as f:
            if text in f.read():
                return True
        time.sleep(0.1)
    return False


def robot_plan_times(recording, period, first=None):
    """The robot frames' stamps that reach a planning time (the plans the node must make), from `first` on."""
    times = [float(r[0]) for r in read_table(os.path.join(recording, "robot", "depth.txt"))]
    plans, next_t = [], first
    for t in times:
        if next_t is None or t >= next_t - 1e-6:
            plans.append(t)
            next_t = t + period
    return plans


def run_scenario(a, sc, work, env, check):
    os.makedirs(work)
    out_dir = os.path.join(work, "map")
    node_log = os.path.join(work, "node.log")
    params = {"config": a.config, "depth_scale": 0.0002, "output_dir": out_dir, "idle_warning": 1.0}
    if sc["launch"]:
        node_cmd = ["roslaunch", "coexplore", "coexplore.launch", f"config:={a.config}", f"output_dir:={out_dir}",
                    f"ns:={sc['ns']}", "depth_scale:=0.0002", "idle_warning:=1.0"]
    else:
        node_cmd = [a.node, "__name:=coexplore_node"] + (["__ns:=" + sc["ns"]] if sc["ns"] else []) + \
                   [f"_{k}:={v}" for k, v in params.items()]
    period = 1.0 / a.planning_rate
    plan_times = robot_plan_times(a.recording, period)
    results = os.path.join(work, "results.json")
    pub_cmd = ["/usr/bin/python3", os.path.abspath(__file__), "publish", "--recording", a.recording, "--ns", sc["ns"],
               "--stamps", sc["stamps"], "--encoding", sc["encoding"], "--tf", sc["tf"], "--speed", str(sc["speed"]),
               "--camera-info", sc["camera_info"], "--expect-plans", str(len(plan_times)), "--out", results]
    pub_cmd += ["--clock"] if sc["clock"] else []
    pub_cmd += ["--slash-frames"] if sc["slash_frames"] else []
    pub_cmd += ["--human-delay", str(sc["human_delay"])]
    core = node = pub = None
    with open(os.path.join(work, "roscore.log"), "w") as clog, open(node_log, "w") as nlog, \
            open(os.path.join(work, "publisher.log"), "w") as plog:
        try:
            core = start_master(env, clog, roscore=True)
            if sc["use_sim_time"]:
                subprocess.run(["rosparam", "set", "/use_sim_time", "true"], env=env, check=True, timeout=30)
            start_node = lambda: subprocess.Popen(node_cmd, env=env, stdout=nlog, stderr=subprocess.STDOUT,
                                                  start_new_session=True, cwd=work)
            if sc["node_first"]:
                # A config the node cannot read: exit 1 and say why (a relative
                # path names the folder it was looked for in).
                bad = subprocess.run([a.node, "__name:=bad_config", "_config:=missing.yaml"], env=env, cwd=work,
                                     capture_output=True, text=True, timeout=60)
                where = os.path.join(os.path.realpath(work), "missing.yaml")
                check(bad.returncode == 1 and where in bad.stdout + bad.stderr,
                      f"a missing config: exit 1 and the file named ({bad.returncode}: {(bad.stdout + bad.stderr).strip()[-200:]})")
                node = start_node()
                # With nothing arriving, the node says what it waits for.
                check(wait_for_text(node_log, "no human view yet", 30), "the idle node says it waits for a human view")
            pub = subprocess.Popen(pub_cmd, env=env, stdout=plog, stderr=subprocess.STDOUT, start_new_session=True)
            if not sc["node_first"]:
                time.sleep(1.0)
                node = start_node()
            pub.wait(timeout=120)
        except subprocess.TimeoutExpired:
            check(False, "the publisher finished within 120 s")
        finally:
            for proc, name in ((pub, "publisher"), (node, "coexplore_node"), (core, "roscore")):
                kill(proc, name)
    if not os.path.exists(results):
        print(open(os.path.join(work, "publisher.log")).read()[-3000:])
        print(open(node_log).read()[-3000:])
        check(False, "the publisher wrote its results")
        return
    r = json.load(open(results))
    # What the node says about what it was sent.
    log = open(node_log, errors="replace").read()
    said = {"late": "no camera_info stamped", "none": "using the configured robot camera"}.get(sc["camera_info"])
    check(said is None or said in log, f"the node says '{said}'")
    check("first robot frame: 48x28 " + sc["encoding"] in log, "the node describes the first robot frame")
    plans = r["plans"]
    t0 = r["base"]
    got = [round(p["t"] - t0, 6) for p in plans]
    # The first plan comes with the first robot frame once the human view is
    # in (a late view: with the newest robot frame that waited for it).
    first_ok = bool(got) and (got[0] == round(plan_times[0], 6) if sc["human_delay"] == 0 else
                              0 < got[0] <= sc["human_delay"] + 1e-6)
    want = [round(t, 6) for t in robot_plan_times(a.recording, period, got[0] if got else None)]
    check(first_ok and got == want, f"a plan at each planning time: {got}")
    check(all(p["poses"] > 1 and p["frame"] == "map" for p in plans), "each plan a Path in map")
    if len(plans) > 1:
        wall = (plans[-1]["wall"] - plans[0]["wall"]) / (len(plans) - 1)
        print(f"      plans every {wall:.2f} s of wall time (published at {sc['speed']}x real time)")
    check(r["save"]["success"] and out_dir in r["save"]["message"], f"save_map: {r['save']['message']}")
    stats_path = os.path.join(out_dir, "stats.json")
    live = json.load(open(stats_path)).get("live", {}) if os.path.exists(stats_path) else {}
    n_robot = len(read_table(os.path.join(a.recording, "robot", "depth.txt")))
    n_human = len(read_table(os.path.join(a.recording, "human", "depth.txt")))
    check(live.get("robot_fused") == n_robot and live.get("human_fused") == n_human,
          f"every frame fused (robot {live.get('robot_fused')} of {n_robot}, human {live.get('human_fused')} of {n_human})")
    for key in ("robot_dropped_no_pose", "human_dropped_no_pose", "rejected", "bad_messages", "plans_on_stale_map",
                "robot_dropped_before_view"):
        check(live.get(key) == 0, f"{key} = {live.get(key)}")
    # Without a delay, the robot's first frame may still overtake the human's
    # view on its way (another topic, another connection): it waits too.
    deferred = live.get("robot_deferred_to_first_view")
    check(deferred is not None and (deferred > 0 or sc["human_delay"] == 0),
          f"{deferred} robot frames waited for the first human view")
    bt = os.path.join(out_dir, "map.bt")
    if not os.path.exists(bt):
        check(False, "save_map wrote map.bt")
        return
    ref = subprocess.run([a.reference, a.config, os.path.join(a.recording, "human"), os.path.join(a.recording, "robot"),
                          bt], capture_output=True, text=True, timeout=120)
    if ref.returncode != 0:
        check(False, "the OctoMap reference: " + ref.stderr.strip())
        return
    c = json.loads(ref.stdout)
    n = c["reference_cells"]
    check(n > 1000 and c["same_state"] >= CELL_AGREEMENT * n,
          f"map.bt agrees with OctoMap fed the same frames: {c['same_state']} of {n} cells in the same state")
    check(abs(c["map_cells"] - n) <= (1 - CELL_AGREEMENT) * n, f"as many cells ({c['map_cells']} and {n})")


# What each scenario varies (the rest as the first).
SCENARIOS = {
    # Node first, run as the binary; wall stamps in real time; 16UC1; TF after
    # each image; a bare camera_info (K only, no distortion model) stamped 1 ms
    # after its image.
    "wall_time": dict(launch=False, ns="", node_first=True, stamps="wall", clock=False, use_sim_time=False,
                      encoding="16UC1", tf="after", speed=1.0, camera_info="late", slash_frames=False, human_delay=0.0),
    # Publisher first, node through roslaunch (namespace coexplore); recording
    # stamps from 0 with /clock but use_sim_time unset; 32FC1 (NaN = no
    # return); TF before each image, frame ids '/...'; 4x real time; no
    # camera_info; the first human view after the robot frames of 0.3 s.
    "recording_time": dict(launch=True, ns="coexplore", node_first=False, stamps="recording", clock=True,
                           use_sim_time=False, encoding="32FC1", tf="before", speed=4.0, camera_info="none",
                           slash_frames=True, human_delay=0.3),
}


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "publish":
        ap = argparse.ArgumentParser()
        ap.add_argument("mode")
        ap.add_argument("--recording", required=True)
        ap.add_argument("--ns", default="")
        ap.add_argument("--stamps", choices=("wall", "recording", "zero"), default="wall")
        ap.add_argument("--clock", action="store_true")
        ap.add_argument("--encoding", choices=("16UC1", "32FC1"), default="16UC1")
        ap.add_argument("--tf", choices=("before", "after"), default="before")
        ap.add_argument("--speed", type=float, default=1.0)
        ap.add_argument("--camera-info", choices=("full", "bare", "late", "none"), default="full")
        ap.add_argument("--slash-frames", action="store_true")
        ap.add_argument("--human-delay", type=float, default=0.0)
        ap.add_argument("--expect-plans", type=int, required=True)
        ap.add_argument("--connect-timeout", type=float, default=30.0)
        ap.add_argument("--out", required=True)
        return publish(ap.parse_args())

    ap = argparse.ArgumentParser()
    ap.add_argument("--node", required=True, help="the coexplore_node binary")
    ap.add_argument("--reference", required=True, help="coexplore_octomap_reference")
    ap.add_argument("--package-path", required=True, help="the folder holding the coexplore ROS package")
    ap.add_argument("--recording", required=True, help="a folder holding human/ and robot/ TUM sequences")
    ap.add_argument("--config", required=True)
    ap.add_argument("--planning-rate", type=float, default=1.0)
    ap.add_argument("--work", required=True)
    ap.add_argument("--only", help="run one scenario")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="change a scenario setting (to try one case by hand), e.g. speed=100")
    a = ap.parse_args()
    for key in ("node", "reference", "recording", "config"):
        setattr(a, key, os.path.abspath(getattr(a, key)))
    work = os.path.abspath(a.work)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    env = ros_env(work, a.package_path)
    failures = []
    for name, sc in SCENARIOS.items():
        if a.only and name != a.only:
            continue
        for kv in a.set:
            key, value = kv.split("=", 1)
            sc = dict(sc, **{key: type(sc[key])(value) if not isinstance(sc[key], bool) else value == "true"})
        print(f"scenario {name} {sc}")

        def check(ok, what):
            print(("ok    " if ok else "FAIL  ") + what)
            if not ok:
                failures.append(f"{name}: {what}")
        start = time.monotonic()
        run_scenario(a, sc, os.path.join(work, name), env, check)
        print(f"      {time.monotonic() - start:.1f} s")
    print("\n".join("FAIL  " + f for f in failures) if failures else "all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    stop_on_signals()
    sys.exit(main())
