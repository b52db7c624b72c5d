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
reference backend (OctoMap castRay) is run on the office only: elsewhere it takes hours. With
--ranks 1,2 (the default where mpirun is installed) the K = 8 bakes of embree and cpu-dda also run
as `mpirun -np N vantage bake --mpi` (peak RSS: the largest rank's). The table ends with an
estimate, from the measured rays per m² and seconds per ray, of a 200 x 200 m building baked on
8 nodes.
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


def estimate(rows, side_m=200.0, nodes=8):
    """A 200 x 200 m building on `nodes` nodes, scaled from the largest measured world (office_tiled,
    else the largest) at r = 0.05, K = 8: rays, V entries and positions grow with the floor area
    (each position sees the cells within the camera's reach, whatever the building's size), the
    ray time with the rays at the measured seconds per ray, and the merge with V's bytes."""
    base = [x for x in rows if x["r"] == 0.05 and x["K"] == 8 and x.get("ranks", 1) == 1
            and x["backend"] in ("embree", "cpu-dda")]
    if not base:
        return []
    big = max(x["area_m2"] for x in base)
    out = ["", f"Estimate: a {side_m:.0f} x {side_m:.0f} m building at r = 0.05 m, K = 8, on {nodes} nodes "
           f"(scaled from the {big:.0f} m² world measured above; rays and V grow with the floor area):", ""]
    out.append("| backend | scale | rays | V nnz | V + Vᵀ GB: int32 CSR (the bake) / packed (the bundle) | "
               f"visibility, 1 node s | visibility, {nodes} nodes s | merge on rank 0 s (V over 10 Gb/s) |")
    out.append("|---|---|---|---|---|---|---|---|")
    for x in sorted((x for x in base if x["area_m2"] == big), key=lambda x: x["backend"]):
        scale = side_m * side_m / x["area_m2"]
        rays, nnz = x["rays"] * scale, x["nnz"] * scale
        t1 = x["visibility_s"] * scale
        gb = nnz * 2 * 4 / 1e9
        # The bundle's packed V and Vᵀ at the measured world's bytes per entry (older runs: none).
        packed = f"{nnz * x['v_bytes'] / x['nnz'] / 1e9:.1f}" if x.get("v_bytes") else "-"
        merge = nnz * 4 * 8 / 10e9  # the rows of V sent to rank 0; Vᵀ is built there
        out.append(f"| {x['backend']} (this 2-core machine per node) | {scale:.1f}x | {rays:.3g} | {nnz:.3g} | "
                   f"{gb:.1f} / {packed} | {t1:.0f} | {t1 / nodes:.0f} | {merge:.1f} |")
    out.append("")
    out.append("A GPU node's rate was not measured in this run (no GPU was lent): with R rays/s per GPU, the "
               f"visibility stage takes rays / ({nodes} R); V + Vᵀ must fit rank 0's memory as written.")
    return out


def parse_args():
    """The command line."""
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vantage", default=os.path.join(ROOT, "build/tools/vantage"))
    ap.add_argument("--plot", default=os.path.join(ROOT, "build/bench/plot_scaling"))
    ap.add_argument("--shared-data", default=os.path.join(ROOT, "..", "shared", "data"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "scaling"))
    ap.add_argument("--quick", action="store_true", help="office and fr_079 only, K = 8 only")
    ap.add_argument("--backends", help="comma-separated subset to run (default: every one available)")
    ap.add_argument("--keep-from", help="scaling.json of an earlier run: its rows of the other backends are kept")
    ap.add_argument("--reuse-maps", action="store_true", help="do not rebuild maps already in --out")
    ap.add_argument("--worlds", help="comma-separated subset of office,small_house,fr_079,office_tiled")
    ap.add_argument("--resolutions", default="0.05,0.10", help="comma-separated map resolutions (m)")
    ap.add_argument("--ranks", default=None,
                    help="comma-separated MPI rank counts for the K = 8 embree and cpu-dda bakes "
                         "(default: 1,2 where mpirun exists, else 1)")
    return ap.parse_args()


def available_backends(a, sem):
    """embree and cpu-dda, and cuda where this build's vantage accepts it (probed on a missing map)."""
    backends = ["embree", "cpu-dda"]
    probe = subprocess.run([a.vantage, "bake", "/nonexistent.bt", "--semantics", sem, "-o", os.path.join(a.out, "probe"),
                            "--backend", "cuda", "-q"], capture_output=True, text=True)
    if "CUDA" not in probe.stderr and "cuda" not in probe.stderr:
        backends.append("cuda")  # the map error came first: cuda is usable here
    else:
        print(f"bench_scaling: cuda not run: {probe.stderr.strip()}", file=sys.stderr)
    return backends


def choose_worlds(a):
    """The (name, world or map file) pairs to bake, as --quick and --worlds select them."""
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
        if not a.worlds or "office_tiled" in a.worlds.split(","):
            worlds.append(("office_tiled", tiled_office(os.path.join(a.out, "office_tiled.yaml"), 5, 8)))
    if a.worlds:
        worlds = [w for w in worlds if w[0] in a.worlds.split(",")]
    return worlds


def map_at(a, name, src, r):
    """The map to bake for world `name` at resolution r and the seconds mapping took (None when not
    mapped here); None for a real map at any r but its own 0.05 m."""
    if src.endswith(".bt"):
        if r != 0.05:
            return None  # a real map is baked at its own resolution
        return src, None
    bt = os.path.join(a.out, f"{name}_{int(r * 100):02d}.bt")
    map_s = None
    if not (a.reuse_maps and os.path.exists(bt)):
        t0 = time.perf_counter()
        print(f"bench_scaling: mapping {name} at r = {r}", file=sys.stderr)
        sh([a.vantage, "map", src, "-o", bt, "--resolution", str(r), "--force", "-q"])
        map_s = time.perf_counter() - t0
    return bt, map_s


def bake_row(a, sem, mpi_env, name, r, K, b, n, bt, map_s):
    """One timed `vantage bake` of map bt with backend b on n ranks (under mpirun when n > 1) and K
    orientations; returns its row (the bundle is removed)."""
    bundle = os.path.join(a.out, "bundle")
    print(f"bench_scaling: {name} r={r} K={K} {b} ranks={n}", file=sys.stderr)
    bake = [a.vantage, "bake", bt, "--semantics", sem, "-o", bundle, "--yaws", str(K),
            "--backend", b, "--force", "-q"]
    if n > 1:
        bake = ["mpirun", "-np", str(n), "--oversubscribe", "/usr/bin/time", "-f", "%M"] + \
            bake + ["--mpi"]
    else:
        bake = ["/usr/bin/time", "-f", "%M"] + bake
    t0 = time.perf_counter()
    p = sh(bake, env=mpi_env)
    wall = time.perf_counter() - t0
    rss_mib = max(int(l) for l in p.stderr.strip().splitlines() if l.strip().isdigit()) / 1024
    m = json.load(open(os.path.join(bundle, "manifest.json")))
    sz, vs = m["sizes"], m["visibility_stats"]
    g = m["map"]["grid"]["size"]
    row = {"world": name, "r": r, "K": K, "backend": b, "ranks": n, "map_s": map_s,
           "area_m2": g[0] * g[1] * m["map"]["resolution_m"] ** 2,
           "positions": sz["positions"], "viewpoints": sz["viewpoints"], "targets": sz["targets"],
           "pairs": sz["viewpoints"] * sz["targets"], "rays": vs["rays"],
           "visibility_s": m["timings_s"]["visibility"], "bake_s": wall, "rss_mib": rss_mib,
           "nnz": sz["visibility_nnz"], "bundle_mib": du(bundle) / 2 ** 20,
           "v_bytes": sum(os.path.getsize(os.path.join(bundle, f)) for f in (
               "visibility_offsets.npy", "visibility_rows.npy",
               "visibility_t_offsets.npy", "visibility_t_rows.npy")),
           "tiles": vs.get("tiles", 0)}
    shutil.rmtree(bundle)
    return row


def bake_runs(name, K, backends, only, ranks):
    """The (backend, ranks) bakes of world `name` at K orientations: every backend on one process,
    the reference on the office at K = 8, and embree and cpu-dda at K = 8 on each rank count > 1."""
    ref = ["reference"] if name == "office" and K == 8 and (only is None or "reference" in only) else []
    runs = [(b, 1) for b in backends + ref]
    runs += [(b, n) for b in backends if K == 8 and b in ("embree", "cpu-dda")
             for n in ranks if n > 1]
    return runs


def write_csv(a, rows):
    """scaling.csv: the single-process bakes' visibility time against pairs, for plot_scaling."""
    with open(os.path.join(a.out, "scaling.csv"), "w") as f:
        f.write("backend,label,pairs,seconds\n")
        for x in rows:
            if x.get("ranks", 1) == 1:  # the fit is of single-process bakes
                f.write(f"{x['backend']},{x['world']}_r{x['r']}_K{x['K']},{x['pairs']},{x['visibility_s']}\n")


def table_lines(rows, fit):
    """scaling.md's lines: the table of every bake, the note on MPI rows, the fitted growth (from
    plot_scaling's output `fit`) and the estimate."""
    lines = ["| world | map area m² | r m | K | backend | ranks | positions | cells | viewpoint×cell pairs | rays | "
             "visibility s | M rays/s | whole bake s | peak RSS MiB | V nnz | bundle MiB | tiles |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for x in rows:
        lines.append(f"| {x['world']} | {x['area_m2']:.0f} | {x['r']:.2f} | {x['K']} | {x['backend']} | "
                     f"{x.get('ranks', 1)} | {x['positions']} | "
                     f"{x['targets']} | {x['pairs']:.3g} | {x['rays']:.3g} | {x['visibility_s']:.2f} | "
                     f"{x['rays'] / x['visibility_s'] / 1e6:.1f} | {x['bake_s']:.1f} | {x['rss_mib']:.0f} | "
                     f"{x['nnz']:.3g} | {x['bundle_mib']:.1f} | {x['tiles'] or '-'} |")
    lines.append("")
    lines.append("Rows with ranks > 1: `mpirun -np N --oversubscribe vantage bake --mpi` on this one machine; rays, "
                 "visibility s and M rays/s are rank 0's share (from its manifest), whole bake s is the mpirun, peak "
                 "RSS the largest rank's.")
    lines.append("")
    lines.append("Fitted growth of the visibility stage, t = c · pairs^α (least squares on logs):")
    for l in fit.strip().splitlines():
        b, alpha, c, n = l.split()
        lines.append(f"- {b}: α = {float(alpha):.2f}, c = {float(c):.3g} s ({n} bakes)")
    lines += estimate(rows)
    return lines


def main():
    a = parse_args()
    ranks = [int(x) for x in a.ranks.split(",")] if a.ranks else ([1, 2] if shutil.which("mpirun") else [1])
    mpi_env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    os.makedirs(a.out, exist_ok=True)
    sem = os.path.join(ROOT, "maps", "semantics.yaml")
    backends = available_backends(a, sem)
    only = set(a.backends.split(",")) if a.backends else None
    if only:
        backends = [b for b in backends if b in only]
    worlds = choose_worlds(a)
    resolutions = [float(x) for x in a.resolutions.split(",")]
    yaws = [8] if a.quick else [8, 16]
    rows = []
    if a.keep_from:
        rows = [x for x in json.load(open(a.keep_from)) if only is None or x["backend"] not in only]
    for name, src in worlds:
        for r in resolutions:
            mapped = map_at(a, name, src, r)
            if mapped is None:
                continue
            bt, map_s = mapped
            for K in yaws:
                for b, n in bake_runs(name, K, backends, only, ranks):
                    rows.append(bake_row(a, sem, mpi_env, name, r, K, b, n, bt, map_s))
                    json.dump(rows, open(os.path.join(a.out, "scaling.json"), "w"), indent=1)
    order = {n: i for i, (n, _) in enumerate(worlds)}
    rank = {"embree": 0, "cpu-dda": 1, "cuda": 2, "reference": 3}
    rows.sort(key=lambda x: (order.get(x["world"], 99), x["r"], x["K"], rank.get(x["backend"], 9),
                             x.get("ranks", 1)))
    write_csv(a, rows)
    fit = sh([a.plot, os.path.join(a.out, "scaling.csv"), os.path.join(a.out, "scaling.png")]).stdout
    text = "\n".join(table_lines(rows, fit))
    open(os.path.join(a.out, "scaling.md"), "w").write(text + "\n")
    print(text)
    print(f"\nplot: {os.path.join(a.out, 'scaling.png')}")


if __name__ == "__main__":
    main()
