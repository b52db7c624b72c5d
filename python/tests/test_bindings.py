"""The Python module against the command line on the default world (maps/office.yaml, mapped and
baked by the office_bundle test): the same next views, the same explored masks, the bundle's
arrays sharing memory with the mapped files (checked in /proc/self/maps, not assumed), and bad
calls answered with clear exceptions."""
import json
import os
import subprocess

import numpy as np
import pytest
import scipy.sparse

import vantage

BINARY = os.environ["VANTAGE_BINARY"]
OFFICE = os.environ["VANTAGE_TEST_OFFICE"]
SOURCE = os.environ["VANTAGE_SOURCE_DIR"]
BUNDLE = os.path.join(OFFICE, "office_bundle")
WORLD = os.path.join(SOURCE, "maps", "office.yaml")
STARTS = {"A": (1.0, 1.0, 0.0), "B": (1.0, 7.2, -1.5708), "C": (11.0, 7.2, 3.1416)}


def cli(*args):
    r = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def pose_arg(p):
    return ",".join(repr(float(v)) for v in p)


@pytest.fixture(scope="module")
def bundle():
    return vantage.Bundle(BUNDLE)


def mapping_of(address):
    """The file mapped at `address` in this process, from /proc/self/maps."""
    with open("/proc/self/maps") as f:
        for line in f:
            fields = line.split()
            lo, hi = (int(v, 16) for v in fields[0].split("-"))
            if lo <= address < hi:
                return fields[5] if len(fields) > 5 else ""
    return None


@pytest.mark.parametrize("name,file,dtype", [
    ("viewpoints", "viewpoints.npy", np.float32), ("targets", "targets.npy", np.float32),
    ("strength", "strength.npy", np.float32), ("strength_fused", "strength_fused.npy", np.float32),
    ("v_offsets", "visibility_offsets.npy", np.int64),
    ("v_rows", "visibility_rows.npy", np.uint8),
    ("vt_offsets", "visibility_t_offsets.npy", np.int64),
    ("vt_rows", "visibility_t_rows.npy", np.uint8)])
def test_arrays_are_read_only_views_of_the_mapped_files(bundle, name, file, dtype):
    a = getattr(bundle, name)
    path = os.path.join(BUNDLE, file)
    expected = np.load(path)
    assert a.dtype == dtype and a.shape == expected.shape
    np.testing.assert_array_equal(a, expected)
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a.flat[0] = 0
    # No copy: the data pointer lies in this process's mapping of that very file.
    assert mapping_of(a.ctypes.data) == os.path.realpath(path)
    # Two reads give the same memory.
    assert getattr(bundle, name).ctypes.data == a.ctypes.data


def test_arrays_keep_the_bundle_alive():
    a = vantage.Bundle(BUNDLE).targets  # the Bundle object goes out of scope here
    np.testing.assert_array_equal(a, np.load(os.path.join(BUNDLE, "targets.npy")))


def unpack_with_numpy(offsets, rows, n_cols):
    """Packed rows (bundle format 2, docs/bundle.md, "Packed V and its transpose") decoded by numpy alone, the check
    on the module's own decoder: LEB128 varints, each row its count and then the gaps - 1."""
    b = rows.astype(np.int64)
    last = b < 0x80  # a varint's last byte
    vid = np.cumsum(last) - last  # the varint each byte belongs to
    first = np.flatnonzero(np.r_[True, last[:-1]])  # each varint's first byte
    vals = np.bincount(vid, weights=(b & 0x7F) << (7 * (np.arange(b.size) - first[vid])),
                       minlength=first.size).astype(np.int64)
    heads = vid[offsets[:-1]]  # each row's first varint: its entry count
    counts = vals[heads]
    keep = np.ones(vals.size, bool)
    keep[heads] = False
    run = np.cumsum(vals[keep] + 1)
    indptr = np.r_[0, np.cumsum(counts)]
    cols = run - np.repeat(np.r_[0, run][indptr[:-1]], counts) - 1
    return scipy.sparse.csr_matrix((np.ones(cols.size, bool), cols, indptr),
                                   shape=(offsets.size - 1, n_cols))


def test_visibility_is_the_packed_rows_as_a_csr_matrix(bundle):
    V = bundle.visibility
    assert isinstance(V, scipy.sparse.csr_matrix)
    assert V.shape == (bundle.n_viewpoints, bundle.n_cells)
    assert V.nnz == bundle.manifest["sizes"]["visibility_nnz"] > 0
    numpy_V = unpack_with_numpy(bundle.v_offsets, bundle.v_rows, bundle.n_cells)
    assert (V != numpy_V).nnz == 0 and np.array_equal(V.indptr, numpy_V.indptr)
    assert bundle.visibility is V  # decoded once
    # About 1 byte an entry where plain CSR takes 4 (V's rows are patches of nearby cells).
    assert bundle.v_rows.size < 0.5 * 4 * V.nnz
    # Vᵀ is the transpose of V, and a viewpoint's row counts the cells it sees (the strengths).
    Vt = bundle.visibility_t
    assert (Vt != V.T.tocsr()).nnz == 0
    assert (Vt != unpack_with_numpy(bundle.vt_offsets, bundle.vt_rows, bundle.n_viewpoints)).nnz == 0
    seen = np.asarray(V.sum(axis=1)).ravel()
    r2 = bundle.resolution_m ** 2 / bundle.total_area_m2
    u = ((bundle.viewpoints[:, 0] - bundle.origin_m[0]) / bundle.stride_m).astype(int)
    w = ((bundle.viewpoints[:, 1] - bundle.origin_m[1]) / bundle.stride_m).astype(int)
    o = np.arange(bundle.n_viewpoints) % bundle.orientations
    np.testing.assert_allclose(bundle.strength[o, w, u], seen * r2, atol=1e-6)


@pytest.mark.parametrize("start", sorted(STARTS))
@pytest.mark.parametrize("policy", ["viewpoint_time", "viewpoint_only", "frontier",
                                    "frontier_clusters", "expected_time"])
def test_next_view_is_what_vantage_plan_prints(bundle, start, policy):
    pose = STARTS[start]
    search = vantage.Search(bundle, policy=policy)
    expected = json.loads(cli("plan", BUNDLE, "--pose", pose_arg(pose), "--policy", policy))
    assert search.next_view(pose) == expected


def test_a_search_with_the_ideal_sensor_matches_the_command_line(bundle, tmp_path):
    """Five views, each planned by Python and by `vantage plan --explored --write-explored`."""
    search = vantage.Search(bundle)
    pose = STARTS["A"]
    mask = tmp_path / "explored.npy"
    np.save(mask, np.zeros(bundle.n_cells, np.uint8))
    for step in range(5):
        mine = search.next_view(pose)
        theirs = json.loads(cli("plan", BUNDLE, "--pose", pose_arg(pose), "--explored", mask,
                                "--write-explored", mask))
        del theirs["wrote_explored"]
        assert mine == theirs, "step %d" % step
        search.observe_viewpoint(mine["viewpoint"]["index"])
        np.testing.assert_array_equal(search.explored, np.load(mask))
        v = mine["viewpoint"]
        pose = (v["x_m"], v["y_m"], v["yaw_rad"])
    assert 0 < search.coverage < 1
    assert search.explored_m2 == pytest.approx(search.explored.sum() * bundle.cell_area_m2)


def test_a_rendered_frame_observes_what_vantage_observe_finds(bundle, tmp_path):
    pose = (1.0, 7.2, -1.5708)
    frame = vantage.Renderer(WORLD, bundle).render(pose)
    assert frame["points"].shape == (480, 640, 3) and frame["points"].dtype == np.float32
    np.testing.assert_allclose(frame["T_map_camera"],
                               vantage.Renderer(WORLD, bundle).render(pose)["T_map_camera"])
    search = vantage.Search(bundle)
    seen = search.observe(frame["points"], frame["T_map_camera"])
    assert seen["new_area_m2"] > 0 and len(seen["new_cells"]) == search.explored.sum()

    pcd, mask = tmp_path / "f.pcd", tmp_path / "m.npy"
    cli("render", WORLD, "--pose", pose_arg(pose), "--bundle", BUNDLE, "-o", pcd)
    cli("observe", BUNDLE, "--cloud", pcd, "--pose", pose_arg(pose), "--write-explored", mask)
    np.testing.assert_array_equal(search.explored, np.load(mask))
    # The same frame read back from the PCD the command line wrote.
    cloud = vantage.read_pcd(pcd)
    np.testing.assert_array_equal(np.isnan(cloud["points"]), np.isnan(frame["points"]))
    np.testing.assert_allclose(cloud["points"], frame["points"], atol=1e-6)


def test_explored_mask_round_trips(bundle):
    search = vantage.Search(bundle)
    mask = np.zeros(bundle.n_cells, np.bool_)
    mask[::7] = True
    search.explored = mask
    np.testing.assert_array_equal(search.explored, mask.astype(np.uint8))
    search.reset()
    assert search.explored.sum() == 0


def test_bake_from_python_is_the_command_lines_bake(tmp_path):
    room_map = tmp_path / "room.bt"
    cli("map", os.path.join(SOURCE, "tests", "data", "room.yaml"), "-o", room_map, "-q")
    semantics = os.path.join(SOURCE, "maps", "semantics.yaml")
    summary = vantage.bake(room_map, semantics, tmp_path / "py", yaws=4)
    assert summary["pairs"] > 0 and summary["containers"] >= 1
    cli("bake", room_map, "--semantics", semantics, "-o", tmp_path / "cli", "--yaws", 4, "-q")
    for f in ["visibility_offsets.npy", "visibility_rows.npy", "targets.npy", "viewpoints.npy"]:
        np.testing.assert_array_equal(np.load(tmp_path / "py" / f), np.load(tmp_path / "cli" / f))
    manifest = vantage.Bundle(tmp_path / "py").manifest
    assert manifest["command"][0] == "python: vantage.bake"
    assert manifest["map"]["sha256"] == vantage.Bundle(tmp_path / "cli").manifest["map"]["sha256"]
    with pytest.raises(vantage.Error, match="--force|exists"):
        vantage.bake(room_map, semantics, tmp_path / "py")


def test_bake_and_search_with_a_robot_profile(tmp_path):
    room_map = tmp_path / "room.bt"
    cli("map", os.path.join(SOURCE, "tests", "data", "room.yaml"), "-o", room_map, "-q")
    semantics = os.path.join(SOURCE, "maps", "semantics.yaml")
    summary = vantage.bake(room_map, semantics, tmp_path / "py", robot="fetch_head", yaws=4)
    assert summary["orientations"] == 12  # 4 yaws x 3 tilts
    b = vantage.Bundle(tmp_path / "py")
    assert b.manifest["options"]["robot"] == "fetch_head"
    assert summary["coverage_ceiling"] == b.coverage_ceiling
    robot = vantage.Robot.profile("fetch_head")
    assert robot.v_lin_mps == 0.5 and robot.tilt_radps == 1.0
    view = vantage.Search(b, robot=robot).next_view((2.5, 1.5, 0.0))
    assert view["viewpoint"] is not None
    with pytest.raises(vantage.Error, match="no such built-in robot profile"):
        vantage.Robot.profile("nobody")


# Bad input: one clear exception, nothing internal.
def test_bad_bundle_path():
    with pytest.raises(vantage.Error) as e:
        vantage.Bundle("/nonexistent/bundle")
    assert "/nonexistent/bundle" in str(e.value)


@pytest.mark.parametrize("points,match", [
    (np.zeros((10, 2), np.float32), r"shape \(10, 2\) is not N×3"),
    (np.zeros(30, np.float32), r"shape \(30,\) is not N×3"),
    (np.zeros((10, 3), np.int64), "dtype int64 is not accepted"),
    (np.zeros((10, 3), np.complex64), "dtype complex64 is not accepted"),
])
def test_observe_refuses_wrong_arrays(bundle, points, match):
    with pytest.raises(ValueError, match=match):
        vantage.Search(bundle).observe(points, np.eye(4))


def test_observe_refuses_a_bad_transform_and_an_empty_view(bundle):
    s = vantage.Search(bundle)
    with pytest.raises(ValueError, match=r"T_map_camera: shape \(3, 4\)"):
        s.observe(np.zeros((4, 3), np.float32), np.eye(4)[:3])
    T = np.eye(4)
    T[3, 3] = np.nan
    with pytest.raises(ValueError, match="rigid transform"):
        s.observe(np.zeros((4, 3), np.float32), T)
    with pytest.raises(vantage.Error, match="NaN"):
        s.observe(np.full((4, 3), np.nan, np.float32), np.eye(4))


def test_bad_calls_of_the_search(bundle):
    s = vantage.Search(bundle)
    with pytest.raises(vantage.Error, match="viewpoint_time"):
        vantage.Search(bundle, policy="greedy")
    with pytest.raises(vantage.Error, match="off the map"):
        s.next_view((-50.0, -50.0, 0.0))
    with pytest.raises(ValueError, match="pose"):
        s.next_view((1.0, 1.0))
    with pytest.raises(ValueError, match=r"explored: shape \(3,\)"):
        s.explored = np.zeros(3, np.uint8)
    with pytest.raises(ValueError, match="robot: unknown field 'speed'"):
        vantage.Search(bundle, robot={"speed": 1})
    with pytest.raises(vantage.Error, match="viewpoint"):
        s.observe_viewpoint(bundle.n_viewpoints)
    with pytest.raises(vantage.Error, match="off the world"):
        vantage.render(WORLD, (100.0, 0.0, 0.0))
    with pytest.raises(vantage.Error, match="noise"):
        vantage.render(WORLD, (1.0, 1.0, 0.0), noise="loud")


def test_the_coverage_ceiling_is_the_manifests(bundle):
    manifest = json.loads(open(os.path.join(bundle.path, "manifest.json")).read())
    assert 0.0 < bundle.coverage_ceiling <= 1.0
    assert bundle.coverage_ceiling == manifest["coverage"]["ceiling"]
    assert json.loads(bundle.coverage)["cells"] == bundle.targets.shape[0]


@pytest.mark.parametrize("policy", ["viewpoint_time", "viewpoint_only", "frontier",
                                    "frontier_clusters"])
def test_a_whole_search_is_what_vantage_sim_runs(bundle, policy):
    """One Search driven view by view with the ideal sensor takes the views `vantage sim` takes:
    both are one SearchSession."""
    search = vantage.Search(bundle, policy=policy)
    pose = STARTS["B"]
    views, t = [], 0.0
    while True:
        plan = search.next_view(pose)
        if plan["viewpoint"] is None:
            break
        v = plan["viewpoint"]
        views.append(v["index"])
        t += plan["time_s"]
        search.take(v["index"])
        pose = (v["x_m"], v["y_m"], v["yaw_rad"])
    sim = json.loads(cli("sim", BUNDLE, "--start", pose_arg(STARTS["B"]), "--policy", policy,
                         "--json"))
    assert [s["viewpoint"] for s in sim["steps"]] == views
    assert search.views == views and len(views) > 3
    assert sim["time_s"] == t
    assert sim["coverage"] == pytest.approx(search.coverage, abs=1e-12)
    assert sim["end_reason"] == plan["reason"]


def test_a_saved_search_resumes_where_it_stopped(bundle):
    first = vantage.Search(bundle)
    pose = STARTS["A"]
    for _ in range(3):
        v = first.next_view(pose)["viewpoint"]
        first.take(v["index"], cells=first.bundle.visibility[v["index"]].indices[::2])
        pose = (v["x_m"], v["y_m"], v["yaw_rad"])
    first.blacklist(5)
    saved = first.state()
    resumed = vantage.Search(bundle)
    resumed.restore(saved)
    assert resumed.views == first.views and resumed.failed == [5]
    np.testing.assert_array_equal(resumed.explored, first.explored)
    assert resumed.next_view(pose) == first.next_view(pose)
    with pytest.raises(vantage.Error, match="session state"):
        resumed.restore('{"format": "something else"}')


def test_refusals_are_the_librarys_as_the_command_line_gives_them(bundle):
    """The same bad blacklist, region, tilt and robot profile as the command line's test
    (tests/test_cli.cpp, RefusesABadBlacklistRegionTiltOrRobotAsTheLibraryDoes), in the
    library's words: the field names where the command line shows its flags."""
    s = vantage.Search(bundle)
    pose = STARTS["A"]
    with pytest.raises(vantage.Error, match=r"^blacklist 99999: not a viewpoint of .* \(0 to "):
        s.next_view(pose, blacklist=[99999])
    with pytest.raises(vantage.Error,
                       match=r"^region: 2 corners; at least 3 are needed"):
        s.next_view(pose, region=[(1, 1), (2, 2)])
    with pytest.raises(vantage.Error,
                       match=r"^camera_tilt_deg 95.000000: must be in \[-90, 90\] degrees"):
        s.set_camera_tilt(95)
    r = subprocess.run([BINARY, "plan", BUNDLE, "--pose", "1,1,0", "--robot", "no_such_robot"],
                       capture_output=True, text=True)
    assert r.returncode != 0
    with pytest.raises(vantage.Error, match=r"^robot_profile no_such_robot: no such built-in") as e:
        vantage.Robot.profile("no_such_robot")
    # The field name where the command line shows its flag, the words the same.
    assert str(e.value).replace("robot_profile", "--robot", 1) in r.stderr
    # Nothing refused stayed in the search.
    assert s.failed == [] and s.region == [] and s.camera_tilt_deg == 0
