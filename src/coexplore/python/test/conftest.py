"""Shared helpers of the binding's tests: paths, the bundled example read with
numpy alone, and decoders of the files `coexplore map` writes (an OctoMap .bt
and the cells PLY), so a test can compare a numpy map with them cell by cell.

ctest sets PYTHONPATH to the built module and COEXPLORE_CLI,
COEXPLORE_SOURCE_DIR and COEXPLORE_BUILD_DIR (src/coexplore/python/CMakeLists.txt).
"""

import os
import pathlib
import re
import subprocess

import numpy as np
import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("COEXPLORE_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[4]))
EXAMPLE = SOURCE_DIR / "examples" / "simple_scene"


@pytest.fixture(scope="session")
def cli():
    """The built `coexplore` command."""
    path = os.environ.get("COEXPLORE_CLI")
    if not path or not os.access(path, os.X_OK):
        pytest.fail("COEXPLORE_CLI must name the built coexplore command (run the tests through ctest)")
    return path


def run_cli(cli, *args):
    """Runs `coexplore ARGS`, failing the test with its stderr if it fails."""
    r = subprocess.run([cli, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, f"coexplore {' '.join(map(str, args))} failed: {r.stderr}"
    return r


# ---- the example, read with numpy only ----

def read_ply_xyz(path):
    """The float x, y, z vertices of a binary little-endian PLY."""
    data = pathlib.Path(path).read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode()
    assert "format binary_little_endian 1.0" in header
    n = int(re.search(r"element vertex (\d+)", header).group(1))
    return np.frombuffer(data[end:end + 12 * n], dtype="<f4").reshape(n, 3)


def quaternion_matrix(w, x, y, z):
    """Eigen's Quaterniond(w, x, y, z).normalized().toRotationMatrix(), operation for operation."""
    norm = np.sqrt((x * x + z * z) + (y * y + w * w))  # Eigen's packet order: (x, y) + (z, w)
    w, x, y, z = w / norm, x / norm, y / norm, z / norm
    tx, ty, tz = 2 * x, 2 * y, 2 * z
    twx, twy, twz = tx * w, ty * w, tz * w
    txx, txy, txz = tx * x, ty * x, tz * x
    tyy, tyz, tzz = ty * y, tz * y, tz * z
    return np.array([[1 - (tyy + tzz), txy - twz, txz + twy],
                     [txy + twz, 1 - (txx + tzz), tyz - twx],
                     [txz - twy, tyz + twx, 1 - (txx + tyy)]])


BODY_R_CAMERA = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


def read_observation_pose(path):
    """The 4x4 world-from-camera pose of an example observation YAML (frame: body)."""
    text = pathlib.Path(path).read_text()
    position = [float(v) for v in re.search(r"position:\s*\[([^\]]*)\]", text).group(1).split(",")]
    q = re.search(r"orientation:\s*\[([^\]]*)\]", text)
    if q:
        w, x, y, z = (float(v) for v in q.group(1).split(","))
    else:
        q = dict(re.findall(r"([wxyz]):\s*([-0-9.eE]+)", re.search(r"orientation:\s*\{([^}]*)\}", text).group(1)))
        w, x, y, z = (float(q[k]) for k in "wxyz")
    assert re.search(r"frame:\s*body", text)
    pose = np.eye(4)
    pose[:3, :3] = quaternion_matrix(w, x, y, z) @ BODY_R_CAMERA
    pose[:3, 3] = position
    return pose


def read_depth_png(path):
    """A 16-bit greyscale PNG as uint16 (Pillow, a dependency of Debian's matplotlib)."""
    from PIL import Image
    with Image.open(path) as im:
        return np.array(im, dtype=np.uint16)


# ---- decoders of `coexplore map`'s outputs ----

def decode_bt(path, shape, origin, resolution):
    """An OctoMap binary tree (.bt) as a dense (nx, ny, nz) array of 0 unknown,
    1 free, 2 occupied, for a grid whose corner `origin` is a multiple of the
    resolution (each cell one depth-16 voxel)."""
    data = pathlib.Path(path).read_bytes()
    pos = 0
    while True:  # the text header ends with the line "data"
        end = data.index(b"\n", pos)
        line = data[pos:end].decode()
        pos = end + 1
        if line.startswith("res "):
            assert float(line.split()[1]) == resolution
        if line == "data":
            break
    out = np.zeros(shape, dtype=np.uint8)
    first_key = np.rint(np.asarray(origin) / resolution).astype(int) + 32768
    dims = np.array(shape)

    def fill(key, size, code):
        lo = np.maximum(np.asarray(key) - first_key, 0)
        hi = np.minimum(np.asarray(key) - first_key + size, dims)
        if np.all(hi > lo):
            out[lo[0]:hi[0], lo[1]:hi[1], lo[2]:hi[2]] = code

    def node(key, depth):  # a node whose children are at level depth + 1
        nonlocal pos
        bits = data[pos] | (data[pos + 1] << 8)
        pos += 2
        size = 1 << (15 - depth)  # keys per axis of a child
        inner = []
        for i in range(8):
            a, b = (bits >> (2 * i)) & 1, (bits >> (2 * i + 1)) & 1
            child = (key[0] + (size if i & 1 else 0), key[1] + (size if i & 2 else 0), key[2] + (size if i & 4 else 0))
            if a and b:
                inner.append(child)
            elif a:
                fill(child, size, 1)
            elif b:
                fill(child, size, 2)
        for child in inner:
            node(child, depth + 1)

    node((0, 0, 0), 0)
    assert pos == len(data), "trailing bytes after the tree"
    return out


def read_cells_ply(path):
    """The cells PLY of `coexplore map`: (N, 3) float32 centres and (N, 3) uint8 colours."""
    data = pathlib.Path(path).read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode()
    n = int(re.search(r"element vertex (\d+)", header).group(1))
    rec = np.frombuffer(data[end:end + 15 * n], dtype=np.dtype([("p", "<f4", 3), ("c", "u1", 3)]))
    return rec["p"], rec["c"]
