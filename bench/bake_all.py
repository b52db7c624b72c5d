#!/usr/bin/env python3
"""Maps and bakes every built-in world, the two shared Gazebo worlds, and bakes the real OctoMaps;
prints a Markdown table of what each bake found (containers by class, area, viewpoints, V) and
how long mapping and baking took. Bundles go to out/bundles/NAME.

    python3 bench/bake_all.py [--vantage build/tools/vantage] [--shared-data ../shared/data]
"""
import argparse
import collections
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        return None, p.stderr.strip().splitlines()[-1] if p.stderr.strip() else "failed"
    return time.perf_counter() - t0, None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vantage", default=os.path.join(ROOT, "build/tools/vantage"))
    ap.add_argument("--shared-data", default=os.path.join(ROOT, "..", "shared", "data"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "bundles"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    sem = os.path.join(ROOT, "maps/semantics.yaml")
    inputs = [(n[:-5], os.path.join(ROOT, "maps", n)) for n in sorted(os.listdir(os.path.join(ROOT, "maps")))
              if n.endswith(".yaml") and n != "semantics.yaml"]
    sd = a.shared_data
    for name, rel in [("small_house", "env_small_house/worlds/small_house.world"),
                      ("cafe", "env_cafe/worlds/cafe.world"), ("fr_079", "octomap/fr_079.bt"),
                      ("freiburg1_360", "octomap/freiburg1_360.bt"), ("geb079", "octomap/geb079.bt")]:
        if os.path.exists(os.path.join(sd, rel)):
            inputs.append((name, os.path.join(sd, rel)))
        else:
            print(f"bake_all: {rel} not found under {sd}; skipped", file=sys.stderr)
    rows = ["| input | map s | bake s | containers (class: count, m²) | total m² | positions × K | V nnz | note |",
            "|---|---|---|---|---|---|---|---|"]
    for name, path in inputs:
        print(f"bake_all: {name}", file=sys.stderr)
        bt = path
        map_s = "-"
        if not path.endswith(".bt"):
            bt = os.path.join(a.out, name + ".bt")
            s, err = run([a.vantage, "map", path, "-o", bt, "--force", "-q"])
            if err:
                rows.append(f"| {name} | failed | | | | | | {err} |")
                continue
            map_s = f"{s:.1f}"
        bundle = os.path.join(a.out, name)
        extra = ["--viewpoint-stride", "0.16"] if name == "geb079" else []  # 0.08 m map
        s, err = run([a.vantage, "bake", bt, "--semantics", sem, "-o", bundle, "--force", "-q"] + extra)
        if err:
            rows.append(f"| {name} | {map_s} | failed | | | | | {err} |")
            continue
        m = json.load(open(os.path.join(bundle, "manifest.json")))
        c = json.load(open(os.path.join(bundle, "containers.json")))
        per = collections.OrderedDict()
        for x in c["containers"]:
            n, area = per.get(x["class"], (0, 0.0))
            per[x["class"]] = (n + 1, area + x["area_m2"])
        classes = ", ".join(f"{k}: {n}, {ar:.1f}" for k, (n, ar) in per.items())
        sz = m["sizes"]
        note = "stride 0.16 m (0.08 m map)" if extra else ""
        rows.append(f"| {name} | {map_s} | {s:.1f} | {classes} | {sz['total_area_m2']:.1f} | "
                    f"{sz['positions']} × {sz['orientations']} | {sz['visibility_nnz']} | {note} |")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
