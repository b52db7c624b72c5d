#!/usr/bin/env python3
"""Loads a bake bundle and plots its fused viewpoint strength (max over orientations of the
share of the container area each view sees, paper Fig. 4) with the container cells and the next
best view from a start pose.

usage: plot_strength.py BUNDLE OUT.png [X,Y,YAW]"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import vantage  # noqa: E402


def main(bundle_path, out, pose="1.0,1.0,0.0"):
    b = vantage.Bundle(bundle_path)
    pose = tuple(float(v) for v in pose.split(","))
    h, w = b.grid_shape
    x0, y0 = b.origin_m
    extent = (x0, x0 + w * b.stride_m, y0, y0 + h * b.stride_m)
    strength = np.ma.masked_where(b.strength_fused <= 0, b.strength_fused)  # a view of the file
    fig, ax = plt.subplots(figsize=(9, 6.5))
    im = ax.imshow(100 * strength, origin="lower", extent=extent, cmap="viridis")
    fig.colorbar(im, ax=ax, label="container area seen from the best orientation (%)")
    t = b.targets
    ax.scatter(t[:, 0], t[:, 1], s=1, c="tab:orange", label="container cells")
    view = vantage.Search(b).next_view(pose)
    if view["viewpoint"] is not None:
        v = view["viewpoint"]
        path = np.array(view["path_m"])
        ax.plot(path[:, 0], path[:, 1], "k-", lw=1.5, label="path to the next view")
        ax.arrow(v["x_m"], v["y_m"], 0.5 * np.cos(v["yaw_rad"]), 0.5 * np.sin(v["yaw_rad"]),
                 width=0.05, color="red", label="next best view (%.2f m² new)" % view["new_area_m2"])
    ax.plot(*pose[:2], "ks", ms=7, label="robot (%.1f, %.1f)" % pose[:2])
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("%s: fused viewpoint strength (white: no viewpoint sees a container), "
                 "%d viewpoints, V %d pairs"
                 % (os.path.basename(os.path.normpath(bundle_path)), b.n_viewpoints,
                    b.visibility.nnz), fontsize=9)
    ax.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("wrote %s (next view %s)" % (out, view["viewpoint"]))


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    main(*sys.argv[1:])
