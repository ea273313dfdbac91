#!/usr/bin/python3
"""Writes the ablation's small rooms (issue 16): the paper's three rooms with
their obstacles as built in (src/coexplore/sim/builtin_worlds.cc), but the room
16 x 20 x 5 m instead of the whole 30 x 30 x 10 m map box, which stays the map.
The paper's figure files name its rooms room_small_*; it gives no size.

  small_rooms.py OUT_FOLDER

Each room is OUT_FOLDER/room_small_<env>.obj and a world YAML beside it.
"""
import os
import sys

FLOOR = 0.15  # the built-in rooms' floor, half a 0.3 m cell above the box
# x, y and z extent of the small room: the human (0, -9) and the robot's start
# box (+-2 m around the human) inside, 17.5 m of room ahead of the human.
ROOM = ((-8.0, 8.0), (-11.5, 8.5), (FLOOR, FLOOR + 5.0))
# Blocks standing on the floor: centre x, y, size x, y, height (as built in).
OBSTACLES = {
    "single_wall": [(0.0, -5.0, 6.0, 0.4, 4.0)],
    "two_walls": [(-1.35, -6.0, 3.3, 0.4, 4.0), (2.8, -2.0, 4.0, 0.4, 4.0)],
    "multiple_obstacles": [(x, y, 1.4, 1.4, h) for x, y, h in
                           [(-1.8, -5.4, 4.0), (1.8, -5.4, 3.0), (-3.6, -1.8, 5.0), (0.0, -1.8, 4.0),
                            (3.6, -1.8, 3.0), (-1.8, 1.8, 3.0), (1.8, 1.8, 5.0)]],
}


def box_faces(lo, hi, inward):
    """The 8 corners and 12 triangles of an axis-aligned box (1-based OBJ indices)."""
    corners = [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tris = []
    for a, b, c, d in quads:
        t = [(a, b, c), (a, c, d)]
        tris += [tuple(reversed(f)) for f in t] if inward else t
    return corners, tris


def write_room(folder, env):
    verts, faces = [], []
    boxes = [(tuple(r[0] for r in ROOM), tuple(r[1] for r in ROOM), True)]
    for x, y, sx, sy, h in OBSTACLES[env]:
        boxes.append(((x - sx / 2, y - sy / 2, FLOOR), (x + sx / 2, y + sy / 2, FLOOR + h), False))
    for lo, hi, inward in boxes:
        c, t = box_faces(lo, hi, inward)
        base = len(verts)
        verts += c
        faces += [tuple(base + i + 1 for i in f) for f in t]
    name = f"room_small_{env}"
    with open(os.path.join(folder, name + ".obj"), "w") as f:
        f.write(f"# {name}: written by python/small_rooms.py\n")
        f.writelines(f"v {x:g} {y:g} {z:g}\n" for x, y, z in verts)
        f.writelines(f"f {a} {b} {c}\n" for a, b, c in faces)
    (x0, x1), (y0, y1), (z0, z1) = ROOM
    with open(os.path.join(folder, name + ".yaml"), "w") as f:
        f.write(f"# {env} in a {x1 - x0:g} x {y1 - y0:g} x {z1 - z0:g} m room inside the paper's map box "
                "(python/small_rooms.py)\n")
        f.write(f"name: {name}\nmesh: {name}.obj\nbox: {{min: [-15, -15, 0], max: [15, 15, 10]}}\n"
                f"resolution: 0.3\nhuman:\n  position: [0, -9, {FLOOR + 1.7:g}]\n  yaw: 1.5707963267948966\n"
                "human_range: 10\nhuman_fov_fraction: 0.4\n")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    os.makedirs(sys.argv[1], exist_ok=True)
    for env in OBSTACLES:
        write_room(sys.argv[1], env)


if __name__ == "__main__":
    main()
