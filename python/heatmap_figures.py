#!/usr/bin/python3
"""Figures of the paper's 2D example (figs. 3-4) from `coexplore heatmap` CSVs.

Usage: /usr/bin/python3 python/heatmap_figures.py DIR

Reads DIR/map.csv, DIR/environment.csv, DIR/roi_mask.csv and the six objective CSVs (row = y,
column = x, empty field = occupied cell) and writes DIR/map.png (the true
environment and the map after the human scan: grey unknown, black occupied,
white free, ROI outlined) and one PNG per objective with the perceptual
'viridis' colour map and a colour bar. Every PNG is written to a temporary in
DIR and renamed, so a reader never sees a partial image.
"""
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

OBJECTIVES = [
    ("csqmi", "CSQMI (bits)"),
    ("roi_csqmi", "ROI-CSQMI (bits)"),
    ("uncertainty", r"OAVI $I_{UA}$: $\sum H(o) P_V$"),
    ("roi", r"OAVI $I_{ROI}$: $\sum I_{ROI}$"),
    ("proximity", r"OAVI $I_{PA}$: $\sum I_{PA}$"),
    ("oavi", "OAVI"),
]


def read_grid(path):
    rows = []
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if not line:
                continue
            rows.append([float(v) if v != "" else np.nan for v in line.split(",")])
    return np.array(rows, dtype=float)


def save_atomic(fig, path):
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=".png", dir=folder)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=120, bbox_inches="tight")
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise
    finally:
        plt.close(fig)


def axes_like_paper(ax, n_x, n_y):
    # Cells indexed 0..n-1, y down as in the paper's figures.
    ax.set_xlim(-0.5, n_x - 0.5)
    ax.set_ylim(n_y - 0.5, -0.5)
    ax.set_xlabel("x (cell)")
    ax.set_ylabel("y (cell)")


def map_figure(codes, env, roi, out):
    n_y, n_x = codes.shape
    rgb = np.full(codes.shape + (3,), 0.6)  # grey: unknown
    rgb[codes == 2] = 1.0  # white: free
    rgb[codes == 3] = 0.0  # black: occupied
    env_rgb = np.where(env[..., None] > 0.5, 0.0, 1.0) * np.ones(3)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.8))
    extent = (-0.5, n_x - 0.5, n_y - 0.5, -0.5)
    axes[0].imshow(env_rgb, extent=extent, interpolation="nearest")
    axes[0].set_title("Environment")
    axes[1].imshow(rgb, extent=extent, interpolation="nearest")
    axes[1].contour(np.arange(n_x), np.arange(n_y), roi, levels=[0.5], colors="tab:green", linewidths=1.5)
    axes[1].set_title("Map after the human scan (ROI outlined green)")
    for ax in axes:
        axes_like_paper(ax, n_x, n_y)
    save_atomic(fig, out)


def objective_figure(values, title, out):
    n_y, n_x = values.shape
    fig, ax = plt.subplots(figsize=(5.6, 4.8))
    masked = np.ma.masked_invalid(values)
    cmap = matplotlib.colormaps["viridis"].copy()
    cmap.set_bad("black")
    im = ax.imshow(masked, cmap=cmap, extent=(-0.5, n_x - 0.5, n_y - 0.5, -0.5), interpolation="nearest")
    fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04)
    ax.set_title(title)
    axes_like_paper(ax, n_x, n_y)
    save_atomic(fig, out)


def main(argv):
    if len(argv) != 2:
        sys.stderr.write("usage: heatmap_figures.py DIR\n")
        return 2
    d = argv[1]
    codes = read_grid(os.path.join(d, "map.csv"))
    env_path = os.path.join(d, "environment.csv")
    env = read_grid(env_path) if os.path.exists(env_path) else (codes == 3).astype(float)
    roi_path = os.path.join(d, "roi_mask.csv")
    roi = read_grid(roi_path) if os.path.exists(roi_path) else (codes == 1).astype(float)
    map_figure(codes, env, roi, os.path.join(d, "map.png"))
    for name, title in OBJECTIVES:
        objective_figure(read_grid(os.path.join(d, name + ".csv")), title, os.path.join(d, name + ".png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
