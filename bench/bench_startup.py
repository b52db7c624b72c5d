#!/usr/bin/python3
"""Command-line start-up with PCL loaded on demand (the plugin libvantage_pcl.so) against the same
command line with PCL linked in (build/tools/vantage_pcl_linked, the baseline), in one run: each
command run --runs times by each binary in turn, wall time of the whole process (start-up, work,
exit), medians.

  bench/bench_startup.py [--runs 15] [--vantage V] [--baseline B] [--bake-map MAP.bt]
Needs a build with -DVANTAGE_BUILD_BENCH=ON (the baseline target). Writes
bench/results/startup.md."""
import argparse
import hashlib
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOOLS = os.path.join(ROOT, "build", "tools")


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def wall(cmd):
    t = time.perf_counter()
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    dt = time.perf_counter() - t
    if r.returncode != 0:
        sys.exit("bench_startup: %s failed: %s" % (" ".join(cmd), r.stderr.decode()[-400:]))
    return dt


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vantage", default=os.path.join(TOOLS, "vantage"))
    ap.add_argument("--baseline", default=os.path.join(TOOLS, "vantage_pcl_linked"))
    ap.add_argument("--runs", type=int, default=15)
    ap.add_argument("--bake-map", help="also time `bake` of this map (e.g. the small house's .bt)")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results", "startup.md"))
    a = ap.parse_args()
    for b in (a.vantage, a.baseline):
        if not os.access(b, os.X_OK):
            sys.exit("bench_startup: %s is not built (configure with -DVANTAGE_BUILD_BENCH=ON and "
                     "build vantage and vantage_pcl_linked)" % b)
    world = os.path.join(ROOT, "tests", "data", "room.yaml")
    sem = os.path.join(ROOT, "maps", "semantics.yaml")
    d = tempfile.mkdtemp(prefix="vantage-startup.")
    try:
        v = a.vantage
        subprocess.run([v, "map", world, "-o", d + "/room.bt", "-q"], check=True,
                       stdout=subprocess.DEVNULL)
        subprocess.run([v, "bake", d + "/room.bt", "--semantics", sem, "-o", d + "/b", "-q"],
                       check=True, stdout=subprocess.DEVNULL)
        subprocess.run([v, "render", world, "--pose", "2.5,1.5,0", "-o", d + "/f.pcd"],
                       check=True, stdout=subprocess.DEVNULL)
        commands = [
            ("--version", ["--version"]),
            ("info BUNDLE (room)", ["info", d + "/b"]),
            ("plan BUNDLE --pose (room)", ["plan", d + "/b", "--pose", "2.5,1.5,0"]),
            ("bake room.bt", ["bake", d + "/room.bt", "--semantics", sem, "-o", d + "/b2", "-q",
                              "--force"]),
            ("recognize f.pcd (loads PCL)", ["recognize", d + "/f.pcd"]),
        ]
        if a.bake_map:
            commands.append(("bake " + os.path.basename(a.bake_map),
                             ["bake", a.bake_map, "--semantics", sem, "-o", d + "/b3", "-q",
                              "--force"]))
        rows = []
        for name, args in commands:
            times = {a.vantage: [], a.baseline: []}
            for r in range(a.runs):
                # Alternating, each binary first half the time.
                order = (a.vantage, a.baseline) if r % 2 == 0 else (a.baseline, a.vantage)
                for b in order:
                    times[b].append(wall([b] + args))
            new, old = statistics.median(times[a.vantage]), statistics.median(times[a.baseline])
            rows.append((name, new, old))
            print("%-32s plugin %.3f s  PCL linked %.3f s  (%.2fx)" % (name, new, old, old / new),
                  file=sys.stderr)
    finally:
        shutil.rmtree(d)
    cpu = ""
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    lines = [
        "# vantage start-up: PCL as a plugin loaded on demand, against PCL linked in",
        "",
        "`bench/bench_startup.py --runs %d%s` on %s (%d cores), %s. Wall time of the whole "
        "process, median of %d runs per binary, the two binaries alternating. Binaries: %s "
        "(sha256 %s…) and the baseline %s (sha256 %s…)." % (
            a.runs, " --bake-map " + a.bake_map if a.bake_map else "", cpu or "this machine",
            os.cpu_count(), time.strftime("%Y-%m-%d"), a.runs, os.path.relpath(a.vantage, ROOT),
            sha256(a.vantage)[:12], os.path.relpath(a.baseline, ROOT), sha256(a.baseline)[:12]),
        "",
        "| command | plugin s | PCL linked s (before) | before / plugin |",
        "|---|---|---|---|",
    ]
    for name, new, old in rows:
        lines.append("| %s | %.3f | %.3f | %.2fx |" % (name, new, old, old / new))
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(a.out + ".tmp", a.out)
    print("wrote " + a.out, file=sys.stderr)


if __name__ == "__main__":
    main()
