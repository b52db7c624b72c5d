#!/usr/bin/env python3
"""The hostile-input campaign of issue 34, rerunnable against any vantage binary.

Each case makes its own bad input (a forged bundle with its hashes and manifest seal recomputed,
a lying model store, a PCD, a robot profile, a catalogue, a command line) in a fresh folder and
runs one command on it. A case passes when the command refuses with one line
("vantage: error: ..." and nothing else), a non-zero exit below 3 (no signal, no internal error),
the words the message must hold (what is wrong, named as the user wrote it), within its time and
memory limits, and leaves no file behind; a "warn" case must exit 0 and print the warning; a
"roundtrip" case must exit 0 and its output must read back. Everything else is a defect of its
class (the issue's numbering, 1-8).

    bench/hostile_campaign.py --vantage build/tools/vantage --out bench/results/hostile_campaign_after.csv
    bench/hostile_campaign.py --vantage OLD/build/tools/vantage --out ..._before.csv

needs: python3 with numpy; --shared ../shared/data for the PCD tests' real clouds (optional).
"""
import argparse
import csv
import hashlib
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
ROOM = ROOT / "tests/data/room.yaml"
SEM = ROOT / "maps/semantics.yaml"
CATALOG = ROOT / "maps/objects.yaml"
OFFICE = ROOT / "maps/office.yaml"
POSE = "--pose 2.5,1.5,0"


def sha(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def dump_like_nlohmann(v):
    """json.dumps as nlohmann's dump(-1) writes it: keys sorted, no spaces, UTF-8 kept."""
    return json.dumps(v, sort_keys=True, separators=(",", ":"), ensure_ascii=False)


def reseal(bundle):
    """Recomputes every file hash and the manifest's own hash: a forgery a hash check passes."""
    mpath = bundle / "manifest.json"
    m = json.loads(mpath.read_text())
    for name in m["files_sha256"]:
        p = bundle / name
        if p.is_file():
            m["files_sha256"][name] = sha(p)
    m.pop("manifest_sha256", None)
    m["manifest_sha256"] = hashlib.sha256(dump_like_nlohmann(m).encode()).hexdigest()
    mpath.write_text(json.dumps(m, indent=2, ensure_ascii=False))


def edit_manifest(bundle, f):
    m = json.loads((bundle / "manifest.json").read_text())
    f(m)
    (bundle / "manifest.json").write_text(json.dumps(m, indent=2))
    reseal(bundle)


def edit_npy(path, f):
    a = np.load(path)
    a = f(a)
    np.save(path, a)


def rehash_store(store):
    m = json.loads((store / "manifest.json").read_text())
    for name in list(m["files_sha256"]):
        if (store / name).is_file():
            m["files_sha256"][name] = sha(store / name)
    (store / "manifest.json").write_text(json.dumps(m, indent=2))


def edit_store(store, f):
    m = json.loads((store / "manifest.json").read_text())
    f(m)
    (store / "manifest.json").write_text(json.dumps(m, indent=2))


def pcd_ascii(points, width=None, height=1, extra_rows="", header_extra=""):
    n = len(points)
    w = n if width is None else width
    head = ("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n" + header_extra +
            f"WIDTH {w}\nHEIGHT {height}\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA ascii\n")
    return head + "".join(f"{x} {y} {z}\n" for x, y, z in points) + extra_rows


def patch(scale=1.0, n=30):
    return [((i * 0.03 - 0.45) * scale, (j * 0.03 - 0.45) * scale, 1.0 * scale)
            for i in range(n) for j in range(n)]


CAMERA = ("camera: {width_px: 640, height_px: 480, fx_px: 525, fy_px: 525, cx_px: 319.5, "
          "cy_px: 239.5, min_range_m: 0.5, max_range_m: 4}\n")


class Case:
    def __init__(self, cls, name, cmd, prep=None, expect=(), kind="refuse", needs=(),
                 limit_s=60, max_rss_mb=2048, check=None, keep=()):
        self.cls, self.name, self.cmd, self.prep = cls, name, cmd, prep
        self.expect = (expect,) if isinstance(expect, str) else tuple(expect)
        self.kind, self.needs, self.limit_s, self.max_rss_mb = kind, needs, limit_s, max_rss_mb
        self.check, self.keep = check, keep


def cases():
    c = []
    B = ("b",)

    # 1. A bundle file that escapes the bundle: potential.yaml's image.
    def image(target):
        def prep(d):
            y = d / "b/potential.yaml"
            y.write_text(y.read_text().replace("image: potential.pgm", f"image: {target}"))
            reseal(d / "b")
        return prep
    for name, target in [("dev_zero", "/dev/zero"), ("etc_passwd", "/etc/passwd"),
                         ("fifo", "fifo.pgm"), ("pgm_elsewhere", "../other.pgm"),
                         ("absolute_pgm", "/tmp/vantage-campaign-other.pgm")]:
        def prep(d, target=target, name=name):
            if name == "fifo":
                os.mkfifo(d / "b/fifo.pgm")
            if name == "pgm_elsewhere":
                shutil.copy(d / "b/potential.pgm", d / "other.pgm")
            if name == "absolute_pgm":
                shutil.copy(d / "b/potential.pgm", target)
            image(target)(d)
        c.append(Case(1, "potential_image_" + name, f"plan b {POSE}", prep, "potential",
                      needs=B, max_rss_mb=1024))

    # 2. --write-explored and other .npy data.
    plan = f"plan b {POSE} "
    c.append(Case(2, "mask_over_viewpoints_copy", plan + "--write-explored vp.npy --force",
                  lambda d: shutil.copy(d / "b/viewpoints.npy", d / "vp.npy"),
                  "not an explored mask", needs=B, keep=("vp.npy",)))
    c.append(Case(2, "mask_over_strength_copy", plan + "--write-explored s.npy --force",
                  lambda d: shutil.copy(d / "b/strength.npy", d / "s.npy"),
                  "not an explored mask", needs=B, keep=("s.npy",)))

    def mask_there(d):
        subprocess.run(f"{VANTAGE} {plan} --write-explored m.npy", shell=True, cwd=d,
                       capture_output=True)
    c.append(Case(2, "mask_overwritten_without_force", plan + "--write-explored m.npy",
                  mask_there, "--force", needs=B, keep=("m.npy", "m.npy.json")))

    def other_mask(d):
        subprocess.run(f"{VANTAGE} bake room.bt --semantics {SEM} -o b4 --yaws 4 -q", shell=True,
                       cwd=d, capture_output=True)
        subprocess.run(f"{VANTAGE} plan b4 {POSE} --write-explored m4.npy", shell=True, cwd=d,
                       capture_output=True)
        # Same cell count (same map, same cells): only the record tells them apart.
    c.append(Case(2, "mask_of_another_bundle", plan + "--explored m4.npy", other_mask,
                  "another bundle", needs=B + ("room.bt",), keep=("b4", "m4.npy", "m4.npy.json")))
    c.append(Case(2, "mask_value_2", plan + "--explored two.npy",
                  lambda d: np.save(d / "two.npy", np.full(337, 2, np.uint8)), "0 and 1",
                  needs=B, keep=("two.npy",)))

    # 3. A writer leaves what its reader refuses (train: fewer signatures than K's range).
    c.append(Case(3, "train_few_signatures",
                  f"train {CATALOG} --only wood_cube_7_5cm,beer --azimuths 11 --distances 1.0 "
                  "--heights 1.0 --test-scenes 4 --accumulate 1 -q -o few",
                  kind="roundtrip", check="info few", limit_s=180))
    c.append(Case(3, "bake_reads_back", f"bake room.bt --semantics {SEM} -o nb -q",
                  kind="roundtrip", check=f"plan nb {POSE}", needs=("room.bt",)))
    c.append(Case(3, "map_reads_back", f"map {ROOM} -o m.bt -q", kind="roundtrip",
                  check="info m.bt"))

    # 4. Forged but consistent bundles.
    def npy_forge(file, f):
        def prep(d):
            edit_npy(d / "b" / file, f)
            reseal(d / "b")
        return prep
    c.append(Case(4, "viewpoints_reversed", f"plan b {POSE}", npy_forge("viewpoints.npy",
                  lambda a: a[::-1].copy()), needs=B))
    c.append(Case(4, "yaws_all_zero", f"plan b {POSE}", npy_forge("viewpoints.npy",
                  lambda a: np.concatenate([a[:, :2], np.zeros_like(a[:, 2:3]), a[:, 3:]], 1)
                  if a.ndim == 2 and a.shape[1] > 2 else a), needs=B))
    c.append(Case(4, "targets_raised_1m", f"plan b {POSE}", npy_forge("targets.npy",
                  lambda a: a + np.eye(a.shape[1], dtype=a.dtype)[2]), needs=B))
    c.append(Case(4, "strength_inf", f"plan b {POSE}", npy_forge("strength.npy",
                  lambda a: np.full_like(a, np.inf)), needs=B))
    for name, f in [("resolution_1e300", lambda m: m["map"].__setitem__("resolution_m", 1e300)),
                    ("floor_1e9", lambda m: m.__setitem__("floor_height_m", 1e9)),
                    ("total_area_0", lambda m: m["sizes"].__setitem__("total_area_m2", 0.0)),
                    ("yaws_option_1", lambda m: m["options"].__setitem__("yaws", 1))]:
        c.append(Case(4, "manifest_" + name, f"plan b {POSE}",
                      lambda d, f=f: edit_manifest(d / "b", f), needs=B))

    def containers(f):
        def prep(d):
            p = d / "b/containers.json"
            j = json.loads(p.read_text())
            for k in j["containers"]:
                f(k)
            p.write_text(json.dumps(j))
            reseal(d / "b")
        return prep
    c.append(Case(4, "container_areas_x100", f"plan b {POSE}",
                  containers(lambda k: k.__setitem__("area_m2", k["area_m2"] * 100)), needs=B))
    c.append(Case(4, "container_outlines_50m_away", f"plan b {POSE}",
                  containers(lambda k: k.__setitem__(
                      "outline_m", [[x + 50, y] for x, y in k["outline_m"]])), needs=B))

    # 5. Sizes before allocation.
    def big_grid(m):
        m["sizes"]["viewpoint_grid"]["width"] = 65536
        m["sizes"]["viewpoint_grid"]["height"] = 65537
    c.append(Case(5, "viewpoint_grid_65536x65537", f"plan b {POSE}",
                  lambda d: edit_manifest(d / "b", big_grid), "strength.npy", needs=B,
                  limit_s=10, max_rss_mb=512))

    def big_pgm(d):
        p = d / "b/potential.pgm"
        body = p.read_bytes()
        head_end = body.index(b"255\n") + 4
        p.write_bytes(b"P5\n99999 99999\n255\n" + body[head_end:])
        reseal(d / "b")
    c.append(Case(5, "pgm_99999x99999", f"plan b {POSE}", big_pgm, "99999", needs=B,
                  limit_s=10, max_rss_mb=512))

    # 6. Model stores and PCDs that lie.
    S = ("store",)
    rec = "recognize x.pcd --models st"

    def store(f):
        def prep(d):
            shutil.copytree(d / "store", d / "st")
            f(d / "st")
        return prep
    c.append(Case(6, "store_files_dev_zero", rec, store(lambda s: edit_store(
        s, lambda m: m["files_sha256"].__setitem__("/dev/zero", "0" * 64))), "files_sha256",
        needs=S + ("x.pcd",)))
    c.append(Case(6, "store_files_dotdot", rec, store(lambda s: edit_store(
        s, lambda m: m["files_sha256"].__setitem__("../labels.npy", "0" * 64))), "files_sha256",
        needs=S + ("x.pcd",)))
    c.append(Case(6, "store_zero_hashes", rec, store(lambda s: edit_store(
        s, lambda m: m.__setitem__("files_sha256", {k: "0" * 64 for k in m["files_sha256"]}))),
        "hash", needs=S + ("x.pcd",)))

    def short_views(s):
        edit_npy(s / "views.npy", lambda a: a[:-1].copy())
        rehash_store(s)
    c.append(Case(6, "store_views_short", rec, store(short_views), "views.npy",
                  needs=S + ("x.pcd",)))

    def relabel(s):
        edit_store(s, lambda m: (m["objects"][0].__setitem__("views", m["objects"][0]["views"] - 1),
                                 m["objects"][1].__setitem__("views", m["objects"][1]["views"] + 1)))
    c.append(Case(6, "store_counts_contradict_labels", rec, store(relabel), "views",
                  needs=S + ("x.pcd",)))
    c.append(Case(6, "store_no_objects", rec, store(lambda s: edit_store(
        s, lambda m: m.__setitem__("objects", []))), "objects", needs=S + ("x.pcd",)))

    def binary_pcd(extra):
        def prep(d):
            pts = np.array(patch(), np.float32)
            head = ("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                    f"WIDTH {len(pts)}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {len(pts)}\n"
                    "DATA binary\n").encode()
            (d / "c.pcd").write_bytes(head + pts.tobytes() + extra)
        return prep
    c.append(Case(6, "pcd_binary_body_longer", "recognize c.pcd", binary_pcd(b"\0" * 4096),
                  "longer"))
    c.append(Case(6, "pcd_ascii_extra_rows", "recognize c.pcd",
                  lambda d: (d / "c.pcd").write_text(pcd_ascii(patch(), extra_rows="1 2 3\n" * 50)),
                  "more rows"))
    c.append(Case(6, "pcd_hex_floats", "recognize c.pcd",
                  lambda d: (d / "c.pcd").write_text(
                      pcd_ascii([(0.1, 0.2, 1.0)] * 5 + [(0.1, 0.2, "0x1p0")])), "0x1p0"))

    # 7. Commands that accepted wrong input.
    x = ("x.pcd",)
    c.append(Case(7, "recognize_pose_off_map", "recognize x.pcd --pose 40,40,0 --bundle b",
                  expect="off the map", needs=B + x))
    c.append(Case(7, "recognize_unknown_distance_nan",
                  "recognize x.pcd --models store --unknown-distance nan", expect="--unknown-distance",
                  needs=S + x))
    c.append(Case(7, "recognize_unknown_distance_negative",
                  "recognize x.pcd --models store --unknown-distance -1", expect="--unknown-distance",
                  needs=S + x))
    c.append(Case(7, "recognize_k_without_models", "recognize x.pcd -k 3", expect="-k", needs=x))
    c.append(Case(7, "recognize_clouds_of_two_sizes", "recognize x.pcd p.pcd",
                  lambda d: (d / "p.pcd").write_text(pcd_ascii(patch())), "size", needs=x))
    c.append(Case(7, "recognize_millimetres", "recognize mm.pcd",
                  lambda d: (d / "mm.pcd").write_text(pcd_ascii(patch(1000))), "millimetres"))
    c.append(Case(7, "robot_profile_without_camera",
                  f"bake room.bt --semantics {SEM} -o nb -q --robot r.yaml",
                  lambda d: (d / "r.yaml").write_text(
                      "vantage_robot: 1\nmount: {height_m: 1}\nbase: {linear_speed_mps: 0.3}\n"),
                  "camera", needs=("room.bt",)))
    render = f"render {ROOM} --pose 2.3,1.6,2.6 "
    c.append(Case(7, "render_seed_2_64", render + "-o y.pcd --seed 18446744073709551616", expect="--seed"))
    c.append(Case(7, "render_output_txt", render + "-o f.txt", expect=".pcd"))
    c.append(Case(7, "catalogue_duplicate_key", "train cat.yaml -o m -q",
                  lambda d: (d / "cat.yaml").write_text(
                      "vantage_objects: 1\nobjects:\n  beer: {class: water_bottle, primitive: "
                      "cylinder:0.055x0.23}\n  beer: {class: cube, primitive: box:0.05x0.05x0.05}\n"),
                  "twice", limit_s=120))

    def relative_bundle(d):
        (d / "w").mkdir()
        shutil.copy(d / "room.bt", d / "w/room.bt")
        shutil.copy(d / "room.bt.json", d / "w/room.bt.json")
        subprocess.run(f"{VANTAGE} bake room.bt --semantics {SEM} -o rb -q", shell=True,
                       cwd=d / "w", capture_output=True)
        (d / "run").mkdir()
    c.append(Case(7, "other_world_warning_relative_map",
                  f"cd run && {VANTAGE} render {OFFICE} --pose 2,2,0 --bundle ../w/rb -o o.pcd",
                  relative_bundle, "another world", kind="warn", needs=("room.bt", "room.bt.json")))

    def foo_tree(d):
        bt = (d / "room.bt").read_bytes().replace(b"id OcTree", b"id FooTree", 1)
        (d / "foo.bt").write_bytes(bt)
    c.append(Case(7, "octomap_id_footree", f"bake foo.bt --semantics {SEM} -o nb -q", foo_tree,
                  "FooTree", needs=("room.bt",)))

    def nan_mesh(d):
        (d / "nan.obj").write_text("v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n")
        (d / "nan.yaml").write_text("vantage_world: 1\nname: t\nobjects:\n  - {name: thing, "
                                    "class: table, mesh: {path: nan.obj}}\n")
    c.append(Case(7, "mesh_nan_vertex", "map nan.yaml -o nan.bt -q", nan_mesh, "finite"))
    c.append(Case(7, "model_path_nonexistent", render + "-o y.pcd --model-path /nonexistent",
                  expect="/nonexistent"))
    c.append(Case(7, "pose_hex", "plan b --pose 0x1,1,0", expect="--pose", needs=B))
    c.append(Case(7, "plot_jpg", "sim b --start 2.5,1.5,0 --plot p.jpg", expect=".png", needs=B))

    # 8. Messages that name the wrong thing.
    c.append(Case(8, "robot_profile_key_and_line",
                  f"bake room.bt --semantics {SEM} -o nb -q --robot r.yaml",
                  lambda d: (d / "r.yaml").write_text(
                      "vantage_robot: 1\n" + CAMERA + "mount: {height_m: 1}\nbase: {}\ndwell_s: -1\n"),
                  ("r.yaml:5", "dwell_s"), needs=("room.bt",)))
    c.append(Case(8, "pcd_header_names_the_field", "recognize c.pcd",
                  lambda d: (d / "c.pcd").write_text(
                      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\n"
                      "POINTS 1\nDATA ascii\n1 2 3\n"), "SIZE"))

    def folder_file(d):
        (d / "b/potential.pgm").unlink()
        (d / "b/potential.pgm").mkdir()
    c.append(Case(8, "bundle_file_is_a_folder", f"plan b {POSE}", folder_file, "folder", needs=B))

    def fifo_file(d):
        (d / "b/strength.npy").unlink()
        os.mkfifo(d / "b/strength.npy")
    c.append(Case(8, "bundle_file_is_a_fifo", f"plan b {POSE}", fifo_file, "FIFO", needs=B,
                  limit_s=10))
    c.append(Case(8, "store_bad_manifest_message", "info st",
                  store(lambda s: (s / "manifest.json").write_text("{bad")), "vantage train",
                  needs=S))
    c.append(Case(8, "seed_minus_one_message", render + "-o y.pcd --seed -1",
                  expect="0 to 18446744073709551615"))
    c.append(Case(8, "output_empty", f"bake room.bt --semantics {SEM} -o '' -q", expect="''",
                  needs=("room.bt",), limit_s=5))
    c.append(Case(8, "full_disk_names_output", f"bake room.bt --semantics {SEM} -o b -q",
                  kind="fulldisk", expect=("is full",), needs=("room.bt",)))

    # Variants: inputs of the same kinds that no fix was written against (added after the
    # fixes, to see whether they generalise; reported apart).
    def link(name, target, seal=True):
        def prep(d):
            (d / "b" / name).unlink()
            os.symlink(target, d / "b" / name)
            if seal:
                reseal(d / "b")
        return prep
    c.append(Case(1, "variant_pgm_symlink_to_passwd", f"plan b {POSE}",
                  link("potential.pgm", "/etc/passwd"), "potential.pgm", needs=B))
    c.append(Case(8, "variant_strength_symlink_to_dev_zero", f"plan b {POSE}",
                  link("strength.npy", "/dev/zero", seal=False), "not a regular file", needs=B,
                  limit_s=10))
    c.append(Case(6, "variant_store_labels_symlink_to_dev_zero", rec,
                  store(lambda s: ((s / "labels.npy").unlink(),
                                   os.symlink("/dev/zero", s / "labels.npy"))),
                  "labels.npy", needs=S + ("x.pcd",), limit_s=10))
    c.append(Case(6, "variant_store_object_of_unknown_class", rec, store(lambda s: edit_store(
        s, lambda m: m["objects"][0].__setitem__("class", "teapot"))), "teapot",
        needs=S + ("x.pcd",)))
    c.append(Case(7, "variant_recognize_centimetres", "recognize cm.pcd",
                  lambda d: (d / "cm.pcd").write_text(pcd_ascii(patch(100))), "millimetres"))
    c.append(Case(7, "variant_catalogue_key_twice_in_an_object", "train cat.yaml -o m -q",
                  lambda d: (d / "cat.yaml").write_text(
                      "vantage_objects: 1\nobjects:\n  beer: {class: water_bottle, class: cube, "
                      "primitive: cylinder:0.055x0.23}\n"), "twice", limit_s=120))
    c.append(Case(8, "variant_robot_profile_nine_tilts",
                  f"bake room.bt --semantics {SEM} -o nb -q --robot r.yaml",
                  lambda d: (d / "r.yaml").write_text(
                      "vantage_robot: 1\n" + CAMERA + "mount: {height_m: 1, tilts_deg: "
                      "[0, 1, 2, 3, 4, 5, 6, 7, 8]}\nbase: {}\n"), ("r.yaml:", "tilts_deg"),
                  needs=("room.bt",)))
    c.append(Case(8, "variant_pcd_type_count", "recognize c.pcd",
                  lambda d: (d / "c.pcd").write_text(
                      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F\nWIDTH 1\nHEIGHT 1\n"
                      "POINTS 1\nDATA ascii\n1 2 3\n"), "TYPE"))
    c.append(Case(8, "variant_plot_empty", "sim b --start 2.5,1.5,0 --plot ''", expect="''",
                  needs=B))

    # Controls: valid input must still be taken (a campaign can also break what works).
    c.append(Case(0, "control_plan", f"plan b {POSE}", kind="accept", needs=B))
    c.append(Case(0, "control_recognize", "recognize x.pcd --models store", kind="accept",
                  needs=S + x))
    c.append(Case(0, "control_render_max_seed", render + "-o y.pcd --seed 18446744073709551615",
                  kind="accept"))
    c.append(Case(0, "control_mask_in_place", plan + "--explored m.npy --write-explored m.npy",
                  mask_there, kind="accept", needs=B))
    return c


def make_base(base):
    base.mkdir(parents=True)
    steps = [f"map {ROOM} -o room.bt -q", f"bake room.bt --semantics {SEM} -o b -q",
             f"render {ROOM} --pose 2.3,1.6,2.6 -o x.pcd --bundle b --object beer@1.2,2.0",
             f"train {CATALOG} --only wood_cube_7_5cm,beer --azimuths 8 --distances 1.0,1.4 "
             "--heights 1.0,1.3 --test-scenes 2 --accumulate 2 -q -o store"]
    for s in steps:
        r = subprocess.run(f"{VANTAGE} {s}", shell=True, cwd=base, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"base step failed: {s}\n{r.stderr}")


def run_measured(cmd, cwd, timeout_s):
    """Runs `cmd` in a shell: its exit code (None on timeout), stderr, seconds and the peak
    memory (MB) of the shell and what it waited for (wait4's rusage is per process)."""
    with open(os.devnull, "wb") as null, open(cwd / ".stderr", "w+b") as errf:
        t0 = time.time()
        p = subprocess.Popen(cmd, shell=True, cwd=cwd, stdout=null, stderr=errf,
                             start_new_session=True)
        rc, ru = None, None
        while time.time() - t0 < timeout_s:
            pid, status, ru = os.wait4(p.pid, os.WNOHANG)
            if pid:
                rc = os.waitstatus_to_exitcode(status)
                break
            time.sleep(0.01)
        if rc is None:
            os.killpg(p.pid, 9)
            _, _, ru = os.wait4(p.pid, 0)
        secs = time.time() - t0
        errf.seek(0)
        err = errf.read().decode("utf-8", "replace")
    os.unlink(cwd / ".stderr")
    return rc, err, secs, (ru.ru_maxrss / 1024.0 if ru else 0.0)


def run_case(case, base, work):
    d = work / case.name
    d.mkdir(parents=True)
    for n in case.needs:
        src = base / n
        (shutil.copytree if src.is_dir() else shutil.copy)(src, d / n)
    if case.prep:
        case.prep(d)
    before = {p.relative_to(d) for p in d.rglob("*")}
    cmd = case.cmd if case.cmd.startswith("cd ") else f"{VANTAGE} {case.cmd}"
    # A cap on address space, so that a reader that follows /dev/zero fails instead of taking
    # the machine (the first campaign saw 24 GB); the cases' own limits are far below it.
    cmd = f"ulimit -v {6 << 20}; {cmd}"
    full = None
    if case.kind == "fulldisk":
        full = d / "full"
        full.mkdir()
        if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=160k", "tmpfs", str(full)],
                          capture_output=True).returncode != 0:
            return "skipped", "cannot mount a tmpfs", 0, 0
        shutil.copy(d / "room.bt", full / "room.bt")
        before = set()
    rc, err, secs, rss_mb = run_measured(cmd, full or d, case.limit_s * 2)
    left = []
    if full:
        left = sorted(str(p.name) for p in full.iterdir() if p.name != "room.bt")
        subprocess.run(["umount", str(full)], capture_output=True)
    else:
        left = sorted(str(p) for p in {p.relative_to(d) for p in d.rglob("*")} - before
                      if not str(p).startswith("run"))
    lines = [l for l in err.splitlines() if l.strip()]
    if rc is None:
        return "defect", f"no answer within {case.limit_s * 2} s (hang)", secs, rss_mb
    if rc < 0 or rc >= 128 or rc == 3:
        return "defect", f"exit {rc} (signal or internal error): {err[-200:]!r}", secs, rss_mb
    if secs > case.limit_s:
        return "defect", f"took {secs:.1f} s (limit {case.limit_s})", secs, rss_mb
    if rss_mb > case.max_rss_mb:
        return "defect", f"peak memory {rss_mb:.0f} MB (limit {case.max_rss_mb})", secs, rss_mb
    if case.kind in ("accept", "roundtrip", "warn"):
        if rc != 0:
            return "defect", f"refused valid input: {lines[:1]}", secs, rss_mb
        if case.kind == "roundtrip":
            r2 = subprocess.run(f"{VANTAGE} {case.check}", shell=True, cwd=d, capture_output=True,
                                text=True, errors="replace")
            if r2.returncode != 0:
                return "defect", f"wrote what its reader refuses: {r2.stderr.strip()[:200]}", secs, rss_mb
        if case.kind == "warn" and not all(e in err for e in case.expect):
            return "defect", "no warning", secs, rss_mb
        return "ok", "", secs, rss_mb
    if rc == 0:
        return "defect", "accepted (exit 0)", secs, rss_mb
    if len(lines) != 1 or not lines[0].startswith("vantage: error:"):
        return "defect", f"not one error line: {err[:200]!r}", secs, rss_mb
    if "root:x:" in lines[0]:
        return "defect", f"echoes another file's content: {lines[0][:160]}", secs, rss_mb
    missing = [e for e in case.expect if e not in lines[0]]
    if missing:
        return "defect", f"message lacks {missing}: {lines[0][:200]}", secs, rss_mb
    if any(".tmp-" in l for l in lines):
        return "defect", f"names a temporary file: {lines[0][:200]}", secs, rss_mb
    if case.kind == "fulldisk" and left:
        return "defect", f"left {left}", secs, rss_mb
    if left:
        return "defect", f"left files behind: {left[:5]}", secs, rss_mb
    return "ok", lines[0][len("vantage: error: "):][:160], secs, rss_mb


def main():
    global VANTAGE
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--vantage", default=str(ROOT / "build/tools/vantage"))
    ap.add_argument("--work", default="/tmp/vantage-campaign")
    ap.add_argument("--out", help="CSV of every case's outcome")
    ap.add_argument("--only", help="run the cases whose name contains this")
    a = ap.parse_args()
    VANTAGE = os.path.abspath(a.vantage)
    work = Path(a.work) / hashlib.sha256(VANTAGE.encode()).hexdigest()[:8]
    shutil.rmtree(work, ignore_errors=True)
    print(f"campaign: {VANTAGE} ({sha(VANTAGE)[:12]}), work in {work}", flush=True)
    make_base(work / "base")
    rows = []
    todo = [c for c in cases() if not a.only or a.only in c.name]
    for i, case in enumerate(todo):
        outcome, why, secs, rss = run_case(case, work / "base", work / "cases")
        rows.append({"class": case.cls, "case": case.name, "outcome": outcome,
                     "seconds": f"{secs:.2f}", "detail": why})
        print(f"[{i + 1}/{len(todo)}] class {case.cls} {case.name}: {outcome} {why[:110]}",
              flush=True)
    by = {}
    for r in rows:
        k = by.setdefault(("variant " if r["case"].startswith("variant_") else "") +
                          str(r["class"]), [0, 0, 0])
        k[0] += 1
        k[1] += r["outcome"] == "defect"
        k[2] += r["outcome"] == "skipped"
    print("        class  cases  defects  skipped")
    for k in sorted(by, key=lambda k: (k.startswith("variant"), k)):
        print(f"{k:>13}  {by[k][0]:>5}  {by[k][1]:>7}  {by[k][2]:>7}")
    print(f"{'total':>13}  {len(rows):>5}  {sum(v[1] for v in by.values()):>7}")
    if a.out:
        with open(a.out, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
            f.write(f"# vantage {VANTAGE} sha256 {sha(VANTAGE)}\n")


if __name__ == "__main__":
    main()
