#!/usr/bin/env python3
"""Benchmark of `vantage map`: wall time and peak memory on the default world and the small house,
against OctoMap's own insertPointCloud on the same rays (the baseline, in the same run).

    python3 bench/bench_map.py [--vantage build/tools/vantage] [--runs 3] [--out out/bench_map.md]

The baseline is ~40x slower, so it runs on a subsample (scan stride 3 m instead of 1 m: the same
scans for both methods); the ratio comes from that pair. Medians over --runs interleaved rounds.
"""
import argparse
import datetime
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_once(vantage, world, out, extra):
    """Runs vantage map once; returns (wall seconds, peak RSS MiB, provenance json)."""
    cmd = [vantage, "map", world, "-o", out, "--force", "-q"] + extra
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    err = proc.stderr.read().decode()
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"bench: '{' '.join(cmd)}' failed: {err.strip()}")
    with open(out + ".json") as f:
        meta = json.load(f)
    return wall, usage.ru_maxrss / 1024.0, meta


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vantage", default=os.path.join(ROOT, "build/tools/vantage"))
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--shared-data", default=os.path.join(ROOT, "..", "shared", "data"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "bench_map.md"))
    a = ap.parse_args()
    worlds = [("office (default)", os.path.join(ROOT, "maps/office.yaml"))]
    house = os.path.join(a.shared_data, "env_small_house/worlds/small_house.world")
    if os.path.exists(house):
        worlds.append(("small house", house))
    else:
        print(f"bench: {house} not found; benchmarking the built-in world only", file=sys.stderr)
    cases = []  # (world label, case label, world path, extra args)
    for label, path in worlds:
        cases.append((label, "dense, defaults", path, []))
        cases.append((label, "dense, stride 3 m", path, ["--scan-stride", "3"]))
        cases.append((label, "octomap insertPointCloud, stride 3 m", path,
                      ["--scan-stride", "3", "--insertion", "octomap"]))
    results = {c[:2]: [] for c in cases}
    meta = {}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(a.runs):
            for i, (wl, cl, path, extra) in enumerate(cases):
                if "octomap" in cl and r > 0:
                    continue  # the slow baseline once; its spread is small next to the ratio
                wall, mem, m = run_once(a.vantage, path, os.path.join(tmp, f"m{i}.bt"), extra)
                results[(wl, cl)].append((wall, mem))
                meta[(wl, cl)] = m
                print(f"bench: round {r + 1}/{a.runs} {wl:>16} | {cl:<38} {wall:7.2f} s {mem:7.1f} MiB",
                      file=sys.stderr)
    lines = [f"# vantage map benchmark ({datetime.datetime.utcnow():%Y-%m-%d %H:%M} UTC)", "",
             f"Machine: {platform.machine()}, {os.cpu_count()} cores; medians of {a.runs} rounds "
             "(baseline: 1 run).", "",
             "| world | method | scans | rays (M) | wall s | scan s | octree s | peak MiB | occupied | free |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for wl, cl, _, _ in cases:
        rs = results[(wl, cl)]
        m = meta[(wl, cl)]
        b = m["build"]
        lines.append(f"| {wl} | {cl} | {b['scans']} | {b['rays'] / 1e6:.2f} | "
                     f"{statistics.median(x[0] for x in rs):.2f} | {b['seconds']['scan']:.2f} | "
                     f"{b['seconds']['octree']:.2f} | {statistics.median(x[1] for x in rs):.0f} | "
                     f"{m['map']['occupied_voxels']} | {m['map']['free_voxels']} |")
    lines.append("")
    for wl, _ in worlds:
        dense = statistics.median(x[0] for x in results[(wl, "dense, stride 3 m")])
        base = results[(wl, "octomap insertPointCloud, stride 3 m")][0][0]
        lines.append(f"- {wl}: dense carving {base / dense:.1f}x faster than OctoMap insertPointCloud "
                     f"on the same {meta[(wl, 'dense, stride 3 m')]['build']['rays'] / 1e6:.2f} M rays "
                     f"({dense:.2f} s vs {base:.2f} s, whole command).")
    for wl, _ in worlds:
        m = meta[(wl, "dense, defaults")]
        lines.append(f"- {wl} inputs: sha256 {m['inputs_sha256'][:16]}…, options {json.dumps(m['options'])}")
    text = "\n".join(lines) + "\n"
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main()
