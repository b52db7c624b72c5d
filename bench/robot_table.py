#!/usr/bin/env python3
"""The robot profiles on every built-in world, the shared Gazebo worlds and the real OctoMaps:
per world and profile, the bake's coverage ceiling (the share of the container area a reachable
view sees, and the biggest reason for the rest) and the time the paper's method (viewpoint_time,
ideal sensor) takes to explore what can be seen, from start A (built-in worlds) or the strongest
viewpoint of the first profile's bake (the others). Writes robots.md, robots.csv and robots.png.

    python3 bench/robot_table.py [--vantage build/tools/vantage] [--shared-data ../shared/data]
                                 [--out out/robots] [--results bench/results]
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROBOTS = ["turtlebot2_kinect", "turtlebot2_stock", "fetch_head", "pan_tilt_kinect"]


def run(cmd):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        last = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else "failed"
        raise RuntimeError(last)
    return time.perf_counter() - t0, p.stdout, p.stderr


def strongest_position(bundle):
    """(x, y) of the viewpoint position with the highest fused strength."""
    fused = np.load(os.path.join(bundle, "strength_fused.npy"))
    m = json.load(open(os.path.join(bundle, "manifest.json")))
    g = m["sizes"]["viewpoint_grid"]
    v, u = np.unravel_index(np.nanargmax(fused), fused.shape)
    return g["origin_m"][0] + (u + 0.5) * g["stride_m"], g["origin_m"][1] + (v + 0.5) * g["stride_m"]


def snap(bundle, x, y):
    """The navigable position of `bundle` nearest (x, y)."""
    vp = np.load(os.path.join(bundle, "viewpoints.npy"), mmap_mode="r")
    d = (vp[:, 0] - x) ** 2 + (vp[:, 1] - y) ** 2
    i = int(np.argmin(d))
    return float(vp[i, 0]), float(vp[i, 1])


def parse_args():
    """The command line."""
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vantage", default=os.path.join(ROOT, "build/tools/vantage"))
    ap.add_argument("--shared-data", default=os.path.join(ROOT, "..", "shared", "data"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "robots"))
    ap.add_argument("--results", default=os.path.join(ROOT, "bench", "results"))
    ap.add_argument("--robots", default=",".join(ROBOTS))
    ap.add_argument("--worlds", default="", help="only these (comma-separated names)")
    ap.add_argument("--plot-only", action="store_true", help="redraw robots.png from robots.csv")
    return ap.parse_args()


def world_inputs(a):
    """(name, world or map file, extra bake arguments): every built-in world, then the shared
    worlds and maps that exist, as --worlds selects them."""
    inputs = [(n[:-5], os.path.join(ROOT, "maps", n), []) for n in sorted(os.listdir(os.path.join(ROOT, "maps")))
              if n.endswith(".yaml") and n not in ("semantics.yaml", "objects.yaml")]
    sd = a.shared_data
    for name, rel, extra in [("small_house", "env_small_house/worlds/small_house.world", []),
                             ("cafe", "env_cafe/worlds/cafe.world", []),
                             ("fr_079", "octomap/fr_079.bt", []),
                             ("freiburg1_360", "octomap/freiburg1_360.bt", []),
                             ("geb079", "octomap/geb079.bt", ["--viewpoint-stride", "0.16"])]:
        if os.path.exists(os.path.join(sd, rel)):
            inputs.append((name, os.path.join(sd, rel), extra))
        else:
            print(f"robot_table: {rel} not found under {sd}; skipped", file=sys.stderr)
    if a.worlds:
        keep = set(a.worlds.split(","))
        inputs = [i for i in inputs if i[0] in keep]
    return inputs


def map_input(a, name, path):
    """The map to bake for input `name` (a world is mapped into --out) and its start A as
    (x, y, "A"), None where it has none (a map, or a world without one)."""
    bt = path
    start = None
    if not path.endswith(".bt"):
        bt = os.path.join(a.out, name + ".bt")
        print(f"robot_table: map {name}", file=sys.stderr)
        run([a.vantage, "map", path, "-o", bt, "--force", "-q"])
        _, info, _ = run([a.vantage, "info", path, "--json"])
        starts = json.loads(info).get("start_poses", {})
        if "A" in starts:
            start = (starts["A"][0], starts["A"][1], "A")
    return bt, start


def robot_row(a, sem, name, robot, bt, extra, start):
    """Bakes map bt for `robot` and explores it from `start` (None: the bake's strongest view,
    which then becomes the start); returns the row and the start, for the next profile."""
    bundle = os.path.join(a.out, f"{name}_{robot}")
    print(f"robot_table: bake {name} --robot {robot}", file=sys.stderr)
    row = {"world": name, "robot": robot}
    try:
        bake_s, _, _ = run([a.vantage, "bake", bt, "--semantics", sem, "-o", bundle, "--force",
                            "-q", "--robot", robot] + extra)
    except RuntimeError as e:
        row["note"] = str(e)
        return row, start
    m = json.load(open(os.path.join(bundle, "manifest.json")))
    cov = m["coverage"]
    unseen = sorted(((v["area_m2"], k) for k, v in cov["unseen"].items() if v["cells"]), reverse=True)
    row.update(bake_s=bake_s, area_m2=cov["area_m2"], ceiling=cov["ceiling"],
               cause=f"{unseen[0][1]} {unseen[0][0]:.1f} m²" if unseen else "",
               orientations=m["sizes"]["orientations"], positions=m["sizes"]["positions"])
    if start is None:
        x, y = strongest_position(bundle)
        start = (x, y, "strongest view")
    sx, sy = snap(bundle, start[0], start[1])
    row["start"] = start[2]
    if cov["visible_cells"] == 0:
        row.update(views=0, explore_s=0.0, coverage=0.0)
        return row, start
    _, out, _ = run([a.vantage, "sim", bundle, "--start", f"{sx},{sy},0", "--robot", robot])
    mm = re.search(r": (\d+) views, ([\d.]+) s, ([\d.]+) m driven, ([\d.]+)% of container area", out)
    row.update(views=int(mm.group(1)), explore_s=float(mm.group(2)), path_m=float(mm.group(3)),
               coverage=float(mm.group(4)) / 100)
    return row, start


def write_csv(rows, path):
    """robots.csv: one row per world and profile."""
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["world", "robot", "area_m2", "ceiling", "cause", "start", "views",
                                          "explore_s", "path_m", "coverage", "positions", "orientations",
                                          "bake_s", "note"], extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)


def table_md(rows, robots):
    """robots.md's lines: a row per world, a cell per profile (ceiling / explore time (views))."""
    worlds = list(dict.fromkeys(r["world"] for r in rows))
    by = {(r["world"], r["robot"]): r for r in rows}
    md = ["Coverage ceiling (the share of the container area any reachable view sees) and time to "
          "explore it (viewpoint_time, ideal sensor, the profile's speeds) per robot profile. "
          "Cell: ceiling / explore time (views); the biggest reason for what is never seen below.",
          "", "| world | container m² | " + " | ".join(robots) + " |",
          "|---|---|" + "---|" * len(robots)]
    for wname in worlds:
        cells = []
        area = next((by[(wname, r)].get("area_m2") for r in robots if by.get((wname, r), {}).get("area_m2")), 0)
        for r in robots:
            x = by.get((wname, r), {})
            if "ceiling" not in x:
                cells.append(x.get("note", "failed"))
                continue
            c = f"{100 * x['ceiling']:.0f}% / {x['explore_s']:.0f} s ({x['views']})"
            if x["cause"]:
                c += f"<br>{x['cause']}"
            cells.append(c)
        md.append(f"| {wname} | {area:.1f} | " + " | ".join(cells) + " |")
    return md


def main():
    a = parse_args()
    robots = a.robots.split(",")
    if a.plot_only:
        with open(os.path.join(a.results, "robots.csv")) as f:
            plot(list(csv.DictReader(f)), robots, os.path.join(a.results, "robots.png"))
        return
    os.makedirs(a.out, exist_ok=True)
    os.makedirs(a.results, exist_ok=True)
    sem = os.path.join(ROOT, "maps/semantics.yaml")
    inputs = world_inputs(a)
    rows = []
    for name, path, extra in inputs:
        bt, start = map_input(a, name, path)
        for robot in robots:
            row, start = robot_row(a, sem, name, robot, bt, extra, start)
            rows.append(row)

    write_csv(rows, os.path.join(a.results, "robots.csv"))
    md = table_md(rows, robots)
    open(os.path.join(a.results, "robots.md"), "w").write("\n".join(md) + "\n")
    print("\n".join(md))

    plot(rows, robots, os.path.join(a.results, "robots.png"))
    print(f"wrote {a.results}/robots.md, robots.csv, robots.png", file=sys.stderr)


def plot(rows, robots, path):
    """Grouped bars: the coverage ceiling per world and profile."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    worlds = list(dict.fromkeys(r["world"] for r in rows))
    by = {(r["world"], r["robot"]): r for r in rows}
    fig, ax = plt.subplots(figsize=(max(8, 1.2 * len(worlds)), 4.8))
    width = 0.8 / len(robots)
    for k, r in enumerate(robots):
        vals = [100 * float(by.get((wn, r), {}).get("ceiling") or 0) for wn in worlds]
        ax.bar(np.arange(len(worlds)) + (k - (len(robots) - 1) / 2) * width, vals, width, label=r)
    ax.set_xticks(np.arange(len(worlds)))
    ax.set_xticklabels(worlds, rotation=20)
    ax.set_ylabel("coverage ceiling, % of container area")
    ax.set_ylim(0, 100)
    ax.set_title("What a reachable view can ever see, per robot profile", pad=28)
    ax.legend(fontsize=8, ncol=len(robots), loc="lower center", bbox_to_anchor=(0.5, 1.0), frameon=False)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    main()
