#!/usr/bin/python3
"""Unseen test environments for issue 16 (not shipped with coexplore): rooms of
other sizes and obstacle layouts than the paper's, in the paper's map box."""
import os, sys

def box_faces(lo, hi, inward):
    corners = [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tris = []
    for a, b, c, d in quads:
        t = [(a, b, c), (a, c, d)]
        tris += [tuple(reversed(f)) for f in t] if inward else t
    return corners, tris

F = 0.15
# name: room (x0, x1, y0, y1, height), human (x, y), blocks (cx, cy, sx, sy, h)
WORLDS = {
    "hall_l_wall": ((-7, 7, -10, 10, 4.5), (0.0, -7.5), [(-1.0, -3.5, 5.0, 0.4, 3.5), (1.3, -1.6, 0.4, 3.4, 3.5)]),
    "hall_crates": ((-9, 9, -9, 9, 5.0), (0.0, -6.5), [(-2.5, -3.0, 1.2, 1.2, 2.0), (1.5, -2.5, 2.0, 1.0, 3.0),
                                                       (-0.5, 0.5, 1.5, 1.5, 4.0), (3.5, 1.0, 1.0, 2.5, 2.5),
                                                       (-3.5, 2.5, 2.0, 1.0, 3.5)]),
    "hall_partition": ((-10, 10, -8, 12, 6.0), (1.0, -5.5), [(-3.5, -1.5, 9.0, 0.3, 5.0), (5.0, -1.5, 4.0, 0.3, 5.0),
                                                            (2.0, 4.0, 0.3, 5.0, 3.0)]),
}

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
for name, ((x0, x1, y0, y1, h), (hx, hy), blocks) in WORLDS.items():
    verts, faces = [], []
    boxes = [((x0, y0, F), (x1, y1, F + h), True)]
    boxes += [((cx - sx / 2, cy - sy / 2, F), (cx + sx / 2, cy + sy / 2, F + bh), False) for cx, cy, sx, sy, bh in blocks]
    for lo, hi, inward in boxes:
        c, t = box_faces(lo, hi, inward)
        b = len(verts)
        verts += c
        faces += [tuple(b + i + 1 for i in f) for f in t]
    with open(os.path.join(out, name + ".obj"), "w") as f:
        f.writelines(f"v {x:g} {y:g} {z:g}\n" for x, y, z in verts)
        f.writelines(f"f {a} {b} {c}\n" for a, b, c in faces)
    with open(os.path.join(out, name + ".yaml"), "w") as f:
        f.write(f"name: {name}\nmesh: {name}.obj\nbox: {{min: [-15, -15, 0], max: [15, 15, 10]}}\nresolution: 0.3\n"
                f"human:\n  position: [{hx}, {hy}, {F + 1.7:g}]\n  yaw: 1.5707963267948966\n"
                "human_range: 10\nhuman_fov_fraction: 0.4\n")
