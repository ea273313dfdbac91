"""Shared by the ROS layer's Python tests: a master of their own on a free
loopback port (parallel ctest runs never share one), the environment the ROS
tools run in, and processes stopped whatever happens."""
import os
import signal
import socket
import subprocess
import sys
import time
import xmlrpc.client


def ros_env(work, package_path):
    """The environment: logs and ROS_HOME in `work`, the package folder on ROS_PACKAGE_PATH, loopback only."""
    env = dict(os.environ)
    env.update({"ROS_PACKAGE_PATH": os.path.abspath(package_path), "ROS_HOME": os.path.join(work, "ros_home"),
                "ROS_LOG_DIR": os.path.join(work, "log"), "ROS_IP": "127.0.0.1",
                "PATH": "/usr/bin:" + env.get("PATH", ""), "PYTHONUNBUFFERED": "1"})
    env.pop("ROS_HOSTNAME", None)
    return env


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def kill(proc, name):
    """SIGINT to the process group, then SIGKILL if it does not go in 15 s."""
    if proc is None or proc.poll() is not None:
        return
    for sig, wait in ((signal.SIGINT, 15), (signal.SIGKILL, 5)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=wait)
            return
        except subprocess.TimeoutExpired:
            print(f"{name} did not stop on signal {sig}", file=sys.stderr)


def start_master(env, log, roscore=False):
    """`rosmaster --core` (or `roscore`, which adds rosout) on a free port, in a
    process group of its own; sets env["ROS_MASTER_URI"]. A few tries, in case
    another run took the port first."""
    for _ in range(5):
        port = free_port()
        uri = f"http://127.0.0.1:{port}"
        cmd = ["roscore", "-p", str(port)] if roscore else ["rosmaster", "--core", "-p", str(port)]
        proc = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and proc.poll() is None:
            try:
                master = xmlrpc.client.ServerProxy(uri)
                # roscore is up once its rosout node is.
                if not roscore or master.lookupNode("/test", "/rosout")[0] == 1:
                    master.getSystemState("/test")
                    env["ROS_MASTER_URI"] = uri
                    return proc
            except OSError:
                pass
            time.sleep(0.2)
        kill(proc, cmd[0])
    raise RuntimeError("could not start a ROS master")


def stop_on_signals():
    """ctest's timeout or a Ctrl-C unwinds (SystemExit), so that the callers'
    finally clauses stop the master and the nodes."""
    def terminated(signum, _frame):
        raise SystemExit(f"stopped by signal {signum}")
    signal.signal(signal.SIGTERM, terminated)
    signal.signal(signal.SIGINT, terminated)
