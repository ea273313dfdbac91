#!/usr/bin/python3
"""Generates the simple_scene example: a floor, a wall and a box in front of it,
seen by the human's head-mounted D455 (a PLY point cloud, camera frame) and by
the robot's D455 (a 16-bit depth PNG in millimetres, 0 = no return).

Scene, world frame (x forward from the human, z up, metres):
  floor  z = 0
  wall   x = 6.15, |y| <= 4.5, 0 <= z <= 3.0   (a cell-centre plane of the 0.3 m grid)
  box    3.45 <= x <= 4.35, |y| <= 0.6, 0 <= z <= 1.2
The human stands at (0, 0, 1.6) facing +x; the robot hovers at (0.6, 2.4, 1.2)
facing yaw -0.35 rad. Only the standard library is used; run it from anywhere:
  /usr/bin/python3 examples/simple_scene/make_scene.py
"""
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
W, H = 848, 480                       # D455 depth stream
HFOV, VFOV = math.radians(87.0), math.radians(58.0)
FX, FY = 0.5 * W / math.tan(0.5 * HFOV), 0.5 * H / math.tan(0.5 * VFOV)
CX, CY = 0.5 * (W - 1), 0.5 * (H - 1)

WALL_X, WALL_HALF_Y, WALL_TOP = 6.15, 4.5, 3.0
BOX_MIN, BOX_MAX = (3.45, -0.6, 0.0), (4.35, 0.6, 1.2)


def camera_to_world(yaw):
    """Rotation of a forward camera (z forward, x right, y down) on a level body."""
    c, s = math.cos(yaw), math.sin(yaw)
    # world = Rz(yaw) * body_R_camera, body_R_camera = [[0,0,1],[-1,0,0],[0,-1,0]]
    return [[s, 0.0, c], [-c, 0.0, s], [0.0, -1.0, 0.0]]


def mul(r, v):
    return tuple(sum(r[i][j] * v[j] for j in range(3)) for i in range(3))


def hit_distance(o, d):
    """Smallest ray parameter t > 0 at which o + t d hits the scene, or None."""
    best = None

    def take(t):
        nonlocal best
        if t > 1e-9 and (best is None or t < best):
            best = t

    if d[2] < 0:  # floor
        take(-o[2] / d[2])
    if d[0] > 0:  # wall (front face)
        t = (WALL_X - o[0]) / d[0]
        y, z = o[1] + t * d[1], o[2] + t * d[2]
        if abs(y) <= WALL_HALF_Y and 0.0 <= z <= WALL_TOP:
            take(t)
    t0, t1 = -math.inf, math.inf  # box, slab method
    for a in range(3):
        if d[a] == 0:
            if not BOX_MIN[a] <= o[a] <= BOX_MAX[a]:
                t0, t1 = 1.0, 0.0
            continue
        ta, tb = (BOX_MIN[a] - o[a]) / d[a], (BOX_MAX[a] - o[a]) / d[a]
        t0, t1 = max(t0, min(ta, tb)), min(t1, max(ta, tb))
    if t0 <= t1 and t0 > 0:
        take(t0)
    return best


def render(origin, yaw, step):
    """Per used pixel (u, v): the camera-frame z-depth of the first hit, or 0."""
    r = camera_to_world(yaw)
    depth = {}
    for v in range(0, H, step):
        for u in range(0, W, step):
            dc = ((u - CX) / FX, (v - CY) / FY, 1.0)  # z-depth 1 along this pixel
            t = hit_distance(origin, mul(r, dc))
            depth[(u, v)] = 0.0 if t is None else t
    return depth


def write_ply(path, points):
    header = ("ply\nformat binary_little_endian 1.0\n"
              "comment simple_scene human view, camera frame (z forward, x right, y down)\n"
              f"element vertex {len(points)}\nproperty float x\nproperty float y\nproperty float z\n"
              "end_header\n")
    with open(path, "wb") as f:
        f.write(header.encode())
        for p in points:
            f.write(struct.pack("<3f", *p))


def write_png16(path, width, height, values):
    raw = bytearray()
    for v in range(height):
        raw.append(0)
        for u in range(width):
            raw += struct.pack(">H", values[v * width + u])

    def chunk(kind, body):
        return (struct.pack(">I", len(body)) + kind + body
                + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))

    ihdr = struct.pack(">IIBBBBB", width, height, 16, 0, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr)
                + chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + chunk(b"IEND", b""))


def main():
    human_range = 10.0
    human = render((0.0, 0.0, 1.6), 0.0, 4)  # the human sensor's 4x downsampling
    points = []
    for (u, v), z in sorted(human.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        if z <= 0.0:
            continue  # no return: absent from the cloud
        p = ((u - CX) / FX * z, (v - CY) / FY * z, z)
        if math.sqrt(p[0] ** 2 + p[1] ** 2 + p[2] ** 2) <= human_range:
            points.append(p)
    write_ply(os.path.join(HERE, "human_cloud.ply"), points)

    robot = render((0.6, 2.4, 1.2), -0.35, 1)
    mm = [min(65535, int(round(robot[(u, v)] * 1000.0))) for v in range(H) for u in range(W)]
    write_png16(os.path.join(HERE, "robot_depth.png"), W, H, mm)
    print(f"simple_scene: {len(points)} human points, robot depth {W}x{H}")


if __name__ == "__main__":
    main()
