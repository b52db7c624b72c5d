#!/usr/bin/env python3
"""The bake's scaling study: bake time, rays, peak memory and bundle size against map area,
resolution r and orientations K, for every backend this build has, on
  - office        the built-in default world (12 x 8 m), mapped at each r;
  - small_house   the AWS small house (Gazebo, ../shared/data), mapped at each r;
  - fr_079        the real Freiburg OctoMap (44 x 18 m; 0.05 m only: it is that map's resolution);
  - office_tiled  a large building: the office tiled 5 x 8 times (60 x 64 m), mapped at each r.
Writes RESULTS_DIR/scaling.md (the table), scaling.csv and scaling.png (visibility time against
viewpoint x target pairs, log-log, with the fitted power law per backend).

    python3 bench/bench_scaling.py [--out out/scaling] [--quick]

Every bake is a separate `vantage bake` process timed with /usr/bin/time (peak RSS). The
reference backend (OctoMap castRay) is run on the office only: elsewhere it takes hours.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def sh(cmd, **kw):
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed: {p.stderr.strip().splitlines()[-1:]}")
    return p


def tiled_office(path, nx, ny):
    """The office world repeated nx x ny times (12 x 8 m each), one start pose per tile."""
    office = yaml.safe_load(open(os.path.join(ROOT, "maps", "office.yaml")))
    templates = dict(office["templates"])
    templates["office_tile"] = {"parts": office["objects"]}
    world = {"vantage_world": 1, "name": f"office_tiled_{nx}x{ny}",
             "description": f"bench_scaling: the office tiled {nx} x {ny} ({12 * nx} x {8 * ny} m)",
             "templates": templates,
             "objects": [{"name": f"tile_{i}_{j}", "template": "office_tile", "pose": [12 * i, 8 * j, 0, 0, 0, 0]}
                         for i in range(nx) for j in range(ny)],
             "start_poses": {f"T{i}_{j}": [12 * i + 1.0, 8 * j + 1.0, 0.0] for i in range(nx) for j in range(ny)}}
    with open(path, "w") as f:
        yaml.safe_dump(world, f, sort_keys=False)
    return path


def du(path):
    return sum(os.path.getsize(os.path.join(d, f)) for d, _, fs in os.walk(path) for f in fs)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vantage", default=os.path.join(ROOT, "build/tools/vantage"))
    ap.add_argument("--plot", default=os.path.join(ROOT, "build/bench/plot_scaling"))
    ap.add_argument("--shared-data", default=os.path.join(ROOT, "..", "shared", "data"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "scaling"))
    ap.add_argument("--quick", action="store_true", help="office and fr_079 only, K = 8 only")
    ap.add_argument("--backends", help="comma-separated subset to run (default: every one available)")
    ap.add_argument("--keep-from", help="scaling.json of an earlier run: its rows of the other backends are kept")
    ap.add_argument("--reuse-maps", action="store_true", help="do not rebuild maps already in --out")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    sem = os.path.join(ROOT, "maps", "semantics.yaml")
    backends = ["embree", "cpu-dda"]
    probe = subprocess.run([a.vantage, "bake", "/nonexistent.bt", "--semantics", sem, "-o", os.path.join(a.out, "probe"),
                            "--backend", "cuda", "-q"], capture_output=True, text=True)
    if "CUDA" not in probe.stderr and "cuda" not in probe.stderr:
        backends.append("cuda")  # the map error came first: cuda is usable here
    else:
        print(f"bench_scaling: cuda not run: {probe.stderr.strip()}", file=sys.stderr)
    only = set(a.backends.split(",")) if a.backends else None
    if only:
        backends = [b for b in backends if b in only]
    worlds = [("office", os.path.join(ROOT, "maps", "office.yaml"))]
    house = os.path.join(a.shared_data, "env_small_house/worlds/small_house.world")
    fr079 = os.path.join(a.shared_data, "octomap/fr_079.bt")
    if not a.quick:
        if os.path.exists(house):
            worlds.append(("small_house", house))
        else:
            print(f"bench_scaling: {house} not found; skipped", file=sys.stderr)
    if os.path.exists(fr079):
        worlds.append(("fr_079", fr079))
    if not a.quick:
        worlds.append(("office_tiled", tiled_office(os.path.join(a.out, "office_tiled.yaml"), 5, 8)))
    resolutions = [0.05, 0.10]
    yaws = [8] if a.quick else [8, 16]
    rows = []
    if a.keep_from:
        rows = [x for x in json.load(open(a.keep_from)) if only is None or x["backend"] not in only]
    for name, src in worlds:
        for r in resolutions:
            if src.endswith(".bt"):
                if r != 0.05:
                    continue  # a real map is baked at its own resolution
                bt, map_s = src, None
            else:
                bt = os.path.join(a.out, f"{name}_{int(r * 100):02d}.bt")
                map_s = None
                if not (a.reuse_maps and os.path.exists(bt)):
                    t0 = time.perf_counter()
                    print(f"bench_scaling: mapping {name} at r = {r}", file=sys.stderr)
                    sh([a.vantage, "map", src, "-o", bt, "--resolution", str(r), "--force", "-q"])
                    map_s = time.perf_counter() - t0
            for K in yaws:
                ref = ["reference"] if name == "office" and K == 8 and (only is None or "reference" in only) else []
                for b in backends + ref:
                    bundle = os.path.join(a.out, "bundle")
                    print(f"bench_scaling: {name} r={r} K={K} {b}", file=sys.stderr)
                    t0 = time.perf_counter()
                    p = sh(["/usr/bin/time", "-f", "%M", a.vantage, "bake", bt, "--semantics", sem, "-o", bundle,
                            "--yaws", str(K), "--backend", b, "--force", "-q"])
                    wall = time.perf_counter() - t0
                    rss_mib = int(p.stderr.strip().splitlines()[-1]) / 1024
                    m = json.load(open(os.path.join(bundle, "manifest.json")))
                    sz, vs = m["sizes"], m["visibility_stats"]
                    g = m["map"]["grid"]["size"]
                    rows.append({"world": name, "r": r, "K": K, "backend": b, "map_s": map_s,
                                 "area_m2": g[0] * g[1] * m["map"]["resolution_m"] ** 2,
                                 "positions": sz["positions"], "viewpoints": sz["viewpoints"], "targets": sz["targets"],
                                 "pairs": sz["viewpoints"] * sz["targets"], "rays": vs["rays"],
                                 "visibility_s": m["timings_s"]["visibility"], "bake_s": wall, "rss_mib": rss_mib,
                                 "nnz": sz["visibility_nnz"], "bundle_mib": du(bundle) / 2 ** 20,
                                 "tiles": vs.get("tiles", 0)})
                    shutil.rmtree(bundle)
                    json.dump(rows, open(os.path.join(a.out, "scaling.json"), "w"), indent=1)
    order = {n: i for i, (n, _) in enumerate(worlds)}
    rank = {"embree": 0, "cpu-dda": 1, "cuda": 2, "reference": 3}
    rows.sort(key=lambda x: (order.get(x["world"], 99), x["r"], x["K"], rank.get(x["backend"], 9)))
    with open(os.path.join(a.out, "scaling.csv"), "w") as f:
        f.write("backend,label,pairs,seconds\n")
        for x in rows:
            f.write(f"{x['backend']},{x['world']}_r{x['r']}_K{x['K']},{x['pairs']},{x['visibility_s']}\n")
    fit = sh([a.plot, os.path.join(a.out, "scaling.csv"), os.path.join(a.out, "scaling.png")]).stdout
    lines = ["| world | map area m² | r m | K | backend | positions | cells | viewpoint×cell pairs | rays | "
             "visibility s | M rays/s | whole bake s | peak RSS MiB | V nnz | bundle MiB | tiles |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for x in rows:
        lines.append(f"| {x['world']} | {x['area_m2']:.0f} | {x['r']:.2f} | {x['K']} | {x['backend']} | {x['positions']} | "
                     f"{x['targets']} | {x['pairs']:.3g} | {x['rays']:.3g} | {x['visibility_s']:.2f} | "
                     f"{x['rays'] / x['visibility_s'] / 1e6:.1f} | {x['bake_s']:.1f} | {x['rss_mib']:.0f} | "
                     f"{x['nnz']:.3g} | {x['bundle_mib']:.1f} | {x['tiles'] or '-'} |")
    lines.append("")
    lines.append("Fitted growth of the visibility stage, t = c · pairs^α (least squares on logs):")
    for l in fit.strip().splitlines():
        b, alpha, c, n = l.split()
        lines.append(f"- {b}: α = {float(alpha):.2f}, c = {float(c):.3g} s ({n} bakes)")
    text = "\n".join(lines)
    open(os.path.join(a.out, "scaling.md"), "w").write(text + "\n")
    print(text)
    print(f"\nplot: {os.path.join(a.out, 'scaling.png')}")


if __name__ == "__main__":
    main()
