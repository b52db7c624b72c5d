#!/usr/bin/python3
"""Draws one run of vantage_node from its bag: the views it chose over the bundle's fused
strength, the goals move_base rejected or aborted, where the object was recognised, and the
decision latency (cloud receipt to published next view) next to the recognition time.

usage: plot_run.py BAG BUNDLE OUT.png [TITLE]"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import rosbag  # noqa: E402
import vantage  # noqa: E402


def main(bag_path, bundle_path, out, title=None):
    b = vantage.Bundle(bundle_path)
    decisions, failed, detections, status = [], [], [], None
    with rosbag.Bag(bag_path) as bag:
        for topic, msg, _ in bag.read_messages(
                topics=["/vantage/decision", "/vantage/detections", "/vantage/status"]):
            if topic == "/vantage/decision":
                decisions.append(json.loads(msg.data))
            elif topic == "/vantage/detections":
                detections += [d for d in msg.detections if d.is_target]
            else:
                status = msg
    if not decisions:
        sys.exit("plot_run: the bag holds no decision")
    fig, (ax, lat) = plt.subplots(1, 2, figsize=(13, 5.5), gridspec_kw={"width_ratios": [2, 1]})
    h, w = b.grid_shape
    x0, y0 = b.origin_m
    ax.imshow(np.ma.masked_where(b.strength_fused <= 0, b.strength_fused), origin="lower",
              cmap="Greys", alpha=0.5, extent=(x0, x0 + w * b.stride_m, y0, y0 + h * b.stride_m))
    ax.scatter(b.targets[:, 0], b.targets[:, 1], s=0.3, c="tab:orange")
    robot = np.array([d["robot_pose"][:2] for d in decisions])
    views = np.array([(d["plan"]["viewpoint"]["x_m"], d["plan"]["viewpoint"]["y_m"])
                      for d in decisions])
    for d in decisions:
        path = np.array(d["plan"]["path_m"])
        ax.plot(path[:, 0], path[:, 1], "-", c="tab:blue", lw=0.8, alpha=0.7)
    ax.plot(*robot[0], "ks", ms=8, label="start")
    ax.scatter(views[:, 0], views[:, 1], s=14, c=np.arange(len(views)), cmap="viridis",
               zorder=3, label="views chosen (colour: order)")
    bad = [i for i, d in enumerate(decisions[:-1]) if decisions[i + 1]["trigger"].startswith("goal_")]
    if bad:
        ax.scatter(views[bad, 0], views[bad, 1], marker="x", s=60, c="red", zorder=4,
                   label="goals rejected or aborted (blacklisted)")
    if detections:
        p = detections[0].pose.pose.position
        ax.plot(p.x, p.y, "r*", ms=16, label="object recognised")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="best", fontsize=7)
    ax.set_title(title or "vantage_node", fontsize=10)
    l = [d["latency_ms"] for d in decisions if d["latency_ms"] >= 0]
    lat.hist(l, bins=20, color="tab:blue", label="decision: cloud in, next view out")
    lat.set_xlabel("ms")
    lat.set_ylabel("decisions")
    lat.set_title("p50 %.0f ms, p99 %.0f ms over %d decisions; recognition after it p50 %.0f ms"
                  % (np.percentile(l, 50), np.percentile(l, 99), len(l),
                     status.recognition_p50_ms if status else float("nan")), fontsize=8)
    lat.legend(fontsize=7)
    if status:
        fig.suptitle("%s: %d views, %.0f%% of the container area seen in %.0f s of wall time "
                     "(the test-side move_base takes 0.3 s a goal)"
                     % (status.reason, status.views, 100 * status.coverage, status.elapsed_s),
                     fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    main(*sys.argv[1:])
