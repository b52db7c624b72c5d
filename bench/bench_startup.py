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


def parse_args():
    """The command line."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vantage", default=os.path.join(TOOLS, "vantage"))
    ap.add_argument("--baseline", help="another vantage binary to time on the same commands")
    ap.add_argument("--baseline-label", default="", help="what the baseline is, for the results")
    ap.add_argument("--runs", type=int, default=15)
    ap.add_argument("--bake-map", help="also time `bake` of this map (e.g. the small house's .bt)")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results", "startup.md"))
    return ap.parse_args()


def prepare_inputs(v, world, sem, d):
    """With binary v, the room's map (d/room.bt), bundle (d/b) and one rendered frame (d/f.pcd)."""
    subprocess.run([v, "map", world, "-o", d + "/room.bt", "-q"], check=True,
                   stdout=subprocess.DEVNULL)
    subprocess.run([v, "bake", d + "/room.bt", "--semantics", sem, "-o", d + "/b", "-q"],
                   check=True, stdout=subprocess.DEVNULL)
    subprocess.run([v, "render", world, "--pose", "2.5,1.5,0", "-o", d + "/f.pcd"],
                   check=True, stdout=subprocess.DEVNULL)


def command_list(d, sem, bake_map):
    """The (name, arguments) of each command timed, on the inputs in d."""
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
    if bake_map:
        commands.append(("bake " + os.path.basename(bake_map),
                         ["bake", bake_map, "--semantics", sem, "-o", d + "/b3", "-q",
                          "--force"]))
    return commands


def time_commands(commands, binaries, runs):
    """Each command run `runs` times by each binary, alternating; (name, [median s per binary])."""
    rows = []
    for name, args in commands:
        times = {b: [] for b in binaries}
        for r in range(runs):
            # Alternating, each binary first half the time.
            for b in binaries if r % 2 == 0 else binaries[::-1]:
                times[b].append(wall([b] + args))
        rows.append((name, [statistics.median(times[b]) for b in binaries]))
        print("%-32s %s" % (name, "  ".join("%.3f s" % t for t in rows[-1][1])),
              file=sys.stderr)
    return rows


def cpu_model():
    """The CPU's model name from /proc/cpuinfo, or "" where it cannot be read."""
    cpu = ""
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return cpu


def display_name(b):
    """Binary b's path relative to the repository where it lies inside it."""
    rel = os.path.relpath(b, ROOT)
    return b if rel.startswith("..") else rel


def report_lines(a, binaries, rows, floor, cpu):
    """startup.md's lines: how it was run, the binaries, and the table."""
    name = display_name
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
        for command, (new, old) in rows:
            lines.append("| %s | %.3f | %.3f | %+.3f |" % (command, new, old, new - old))
    else:
        lines += ["| command | vantage s | above the process floor s |", "|---|---|---|"]
        for command, (new,) in rows:
            lines.append("| %s | %.3f | %.3f |" % (command, new, new - floor))
    return lines


def main():
    a = parse_args()
    binaries = [a.vantage] + ([a.baseline] if a.baseline else [])
    for b in binaries:
        if not os.access(b, os.X_OK):
            sys.exit("bench_startup: %s is not built" % b)
    world = os.path.join(ROOT, "tests", "data", "room.yaml")
    sem = os.path.join(ROOT, "maps", "semantics.yaml")
    d = tempfile.mkdtemp(prefix="vantage-startup.")
    try:
        prepare_inputs(a.vantage, world, sem, d)
        commands = command_list(d, sem, a.bake_map)
        floor = statistics.median(wall(["/bin/true"]) for _ in range(a.runs))
        print("%-32s %.3f s" % ("/bin/true (process floor)", floor), file=sys.stderr)
        rows = time_commands(commands, binaries, a.runs)
    finally:
        shutil.rmtree(d)
    lines = report_lines(a, binaries, rows, floor, cpu_model())
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(a.out + ".tmp", a.out)
    print("wrote " + a.out, file=sys.stderr)


if __name__ == "__main__":
    main()
