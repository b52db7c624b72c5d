#!/usr/bin/python3
"""Command-line start-up: the one vantage binary (PCL linked in) on commands that do little work,
against the floor of starting any process (/bin/true) and, with --baseline, another vantage
binary (an older build kept aside), in one run: each command run --runs times by each binary in
turn, wall time of the whole process (start-up, work, exit), medians.

  bench/bench_startup.py [--runs 15] [--vantage V] [--baseline B] [--bake-map MAP.bt]
Writes bench/results/startup.md."""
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


def loaded_libraries(binary):
    r = subprocess.run(["ldd", binary], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    return len([l for l in r.stdout.decode().splitlines() if "=>" in l])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vantage", default=os.path.join(TOOLS, "vantage"))
    ap.add_argument("--baseline", help="another vantage binary to time on the same commands")
    ap.add_argument("--baseline-label", default="", help="what the baseline is, for the results")
    ap.add_argument("--runs", type=int, default=15)
    ap.add_argument("--bake-map", help="also time `bake` of this map (e.g. the small house's .bt)")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results", "startup.md"))
    a = ap.parse_args()
    binaries = [a.vantage] + ([a.baseline] if a.baseline else [])
    for b in binaries:
        if not os.access(b, os.X_OK):
            sys.exit("bench_startup: %s is not built" % b)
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
            ("--help", ["--help"]),
            ("info MAP (room.bt)", ["info", d + "/room.bt"]),
            ("info BUNDLE (room)", ["info", d + "/b"]),
            ("plan BUNDLE --pose (room)", ["plan", d + "/b", "--pose", "2.5,1.5,0"]),
            ("bake room.bt", ["bake", d + "/room.bt", "--semantics", sem, "-o", d + "/b2", "-q",
                              "--force"]),
            ("recognize f.pcd", ["recognize", d + "/f.pcd"]),
        ]
        if a.bake_map:
            commands.append(("bake " + os.path.basename(a.bake_map),
                             ["bake", a.bake_map, "--semantics", sem, "-o", d + "/b3", "-q",
                              "--force"]))
        floor = statistics.median(wall(["/bin/true"]) for _ in range(a.runs))
        print("%-32s %.3f s" % ("/bin/true (process floor)", floor), file=sys.stderr)
        rows = []
        for name, args in commands:
            times = {b: [] for b in binaries}
            for r in range(a.runs):
                # Alternating, each binary first half the time.
                for b in binaries if r % 2 == 0 else binaries[::-1]:
                    times[b].append(wall([b] + args))
            rows.append((name, [statistics.median(times[b]) for b in binaries]))
            print("%-32s %s" % (name, "  ".join("%.3f s" % t for t in rows[-1][1])),
                  file=sys.stderr)
    finally:
        shutil.rmtree(d)
    cpu = ""
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    def name(b):
        rel = os.path.relpath(b, ROOT)
        return b if rel.startswith("..") else rel

    described = ", ".join("%s (sha256 %s…, %d shared libraries)" % (
        name(b), sha256(b)[:12], loaded_libraries(b)) for b in binaries)
    if a.baseline_label:
        described += "; the baseline is " + a.baseline_label
    lines = [
        "# vantage start-up: the command line with PCL linked in",
        "",
        "`bench/bench_startup.py --runs %d%s%s` on %s (%d cores), %s. Wall time of the whole "
        "process, median of %d runs per binary%s. Binaries: %s. Starting any process "
        "(`/bin/true`) takes %.3f s here." % (
            a.runs, " --baseline " + name(a.baseline) if a.baseline else "",
            " --bake-map " + a.bake_map if a.bake_map else "", cpu or "this machine",
            os.cpu_count(), time.strftime("%Y-%m-%d"), a.runs,
            ", the two binaries alternating" if a.baseline else "", described, floor),
        "",
    ]
    if a.baseline:
        lines += ["| command | vantage s | baseline s | vantage − baseline s |", "|---|---|---|---|"]
        for name, (new, old) in rows:
            lines.append("| %s | %.3f | %.3f | %+.3f |" % (name, new, old, new - old))
    else:
        lines += ["| command | vantage s | above the process floor s |", "|---|---|---|"]
        for name, (new,) in rows:
            lines.append("| %s | %.3f | %.3f |" % (name, new, new - floor))
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(a.out + ".tmp", a.out)
    print("wrote " + a.out, file=sys.stderr)


if __name__ == "__main__":
    main()
