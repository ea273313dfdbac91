"""examples/python/explore.py runs as the README shows and writes its figure."""

import os
import re
import subprocess
import sys

from conftest import SOURCE_DIR


def test_explore_example(tmp_path):
    out = tmp_path / "explore.png"
    r = subprocess.run([sys.executable, str(SOURCE_DIR / "examples" / "python" / "explore.py"), "--steps", "30",
                        "--out", str(out)], capture_output=True, text=True, env=dict(os.environ), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 10000
    steps = re.findall(r"^t = .*ROI entropy +([0-9.]+) bits$", r.stdout, re.M)
    assert len(steps) == 30
    first, last = re.search(r"ROI entropy (\d+) -> (\d+) bits; wrote", r.stdout).groups()
    assert int(last) < int(first), "exploring lowers the ROI's entropy"
