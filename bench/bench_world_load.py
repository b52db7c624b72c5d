#!/usr/bin/python3
"""World loading time against object count (issue 14, class 5): 1 k to 100 k static box models in
one Gazebo world, each loaded by `vantage info WORLD` (read, resolve, pose, mesh, bound; process
start included), median of --repeats runs. Loading is linear when the time per object stays flat
as the count grows 100-fold.

  bench/bench_world_load.py [--vantage build/tools/vantage] [--counts 1000,3000,...]
Writes bench/results/world_load.{md,csv,png}."""
import argparse
import csv
import hashlib
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def write_world(n, path):
    """n boxes of 0.2 x 0.2 x 0.4 m on a 0.5 m grid, each its own static model (as a Gazebo world
    of many small models is written)."""
    side = int(math.ceil(math.sqrt(n)))
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<sdf version="1.6"><world name="boxes_%d">\n' % n)
        for i in range(n):
            x, y = (i % side) * 0.5 + 0.25, (i // side) * 0.5 + 0.25
            f.write('<model name="box_%d"><static>true</static><pose>%.2f %.2f 0.2 0 0 0</pose>'
                    '<link name="l"><visual name="v"><geometry><box><size>0.2 0.2 0.4</size>'
                    '</box></geometry></visual></link></model>\n' % (i, x, y))
        f.write("</world></sdf>\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vantage", default=os.path.join(ROOT, "build", "tools", "vantage"))
    ap.add_argument("--counts", default="1000,3000,10000,30000,100000")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results"))
    a = ap.parse_args()
    counts = [int(c) for c in a.counts.split(",")]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in counts:
            path = os.path.join(tmp, "boxes_%d.world" % n)
            write_world(n, path)
            times = []
            for r in range(a.repeats):
                t0 = time.perf_counter()
                p = subprocess.run([a.vantage, "info", path], capture_output=True, text=True)
                times.append(time.perf_counter() - t0)
                if p.returncode != 0:
                    sys.exit("vantage info failed on %d objects: %s" % (n, p.stderr.strip()))
                if ("objects    %d," % n) not in p.stdout:
                    sys.exit("vantage info did not load %d objects:\n%s" % (n, p.stdout))
            med = statistics.median(times)
            rows.append({"objects": n, "median_s": med, "min_s": min(times),
                         "us_per_object": 1e6 * med / n,
                         "world_bytes": os.path.getsize(path)})
            print("%7d objects: %.2f s median of %d (%.1f us per object)"
                  % (n, med, a.repeats, 1e6 * med / n), flush=True)
    # Linear means t = a + b n: fit by least squares, report b and how far each point is off.
    xs = [r["objects"] for r in rows]
    ys = [r["median_s"] for r in rows]
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    a0 = my - b * mx
    ss_res = sum((y - (a0 + b * x)) ** 2 for x, y in zip(xs, ys))
    ss_tot = sum((y - my) ** 2 for y in ys)
    r2 = 1 - ss_res / ss_tot if ss_tot > 0 else 1.0
    # The growth exponent between the two largest counts: 1 for linear, 2 for quadratic.
    exponent = (math.log(ys[-1] / ys[-2]) / math.log(xs[-1] / xs[-2])
                if len(xs) >= 2 and ys[-2] > 0 else float("nan"))
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "world_load.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    binary = hashlib.sha256(open(a.vantage, "rb").read()).hexdigest()[:12]
    with open(os.path.join(a.out, "world_load.md"), "w") as f:
        f.write("# World loading time against object count\n\n")
        f.write("`%s` (vantage sha256 %s…, %d cores), %s. One Gazebo world of N static box "
                "models; `vantage info WORLD`, process start included; median of %d runs.\n\n"
                % (" ".join(sys.argv), binary, os.cpu_count(),
                   time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), a.repeats))
        f.write("| objects | median s | µs per object |\n|---:|---:|---:|\n")
        for r in rows:
            f.write("| %d | %.2f | %.1f |\n" % (r["objects"], r["median_s"], r["us_per_object"]))
        f.write("\nLeast-squares line: %.3f s + %.1f µs × N (R² %.4f); growth exponent between "
                "the two largest counts %.2f (1 = linear, 2 = quadratic).\n"
                % (a0, 1e6 * b, r2, exponent))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.loglog(xs, ys, "o-", label="vantage info (median)")
        ax.loglog(xs, [a0 + b * x for x in xs], "--", label="linear fit")
        ax.loglog(xs, [ys[0] * (x / xs[0]) ** 2 for x in xs], ":", label="quadratic from 1 k")
        ax.set_xlabel("objects in the world")
        ax.set_ylabel("load time, s")
        ax.set_title("World loading is linear in the object count")
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "world_load.png"), dpi=110)
    except ImportError:
        print("matplotlib missing: no world_load.png")
    print("linear fit %.3f s + %.1f us x N, R^2 %.4f, exponent %.2f; wrote %s/world_load.{md,csv,png}"
          % (a0, 1e6 * b, r2, exponent, a.out))


if __name__ == "__main__":
    main()
