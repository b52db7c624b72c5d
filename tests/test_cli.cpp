// The vantage command line end to end: bad input gives one clear line, a non-zero exit and no
// output; good input gives a map whose record matches independent hashes.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <Eigen/Geometry>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_support.h"
#include "vantage/core/error.h"
#include "vantage/core/hash.h"
#include "vantage/core/image.h"
#include "vantage/core/npy.h"
#include "vantage/densebake/problem_io.h"
#include "vantage/precompute/bake.h"
#include "vantage/precompute/bundle_writer.h"
#include "vantage/precompute/map_builder.h"
#include "vantage/precompute/octomap_io.h"
#include "vantage/precompute/world.h"
#include "vantage/runtime/bundle.h"
#include "vantage/runtime/session.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string out, err;
};

/// Runs shell command `cmd`: its standard output, and its exit status (-1 for a signal).
CliRun shell(const std::string& cmd) {
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

CliRun vantage(const std::string& args, const fs::path& dir) {
  CliRun r = shell(std::string("cd '") + dir.string() + "' && '" + VANTAGE_BINARY + "' " + args +
                   " 2> stderr.txt");
  std::ifstream e(dir / "stderr.txt");
  r.err.assign(std::istreambuf_iterator<char>(e), std::istreambuf_iterator<char>());
  fs::remove(dir / "stderr.txt");
  return r;
}

/// Exactly one line on stderr, starting "vantage: error:", containing `what`.
void expectOneLineError(const CliRun& r, const std::string& what) {
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("vantage: error:", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
}

std::vector<std::string> filesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

const std::string kRoom = (test::sourceDir() / "tests/data/room.yaml").string();

TEST(Cli, MapsAWorldAndRecordsWhatMadeIt) {
  const fs::path dir = test::scratchDir();
  const CliRun r = vantage("map '" + kRoom + "' -o room.bt -q", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(filesIn(dir), (std::vector<std::string>{"room.bt", "room.bt.json"}));
  std::ifstream meta(dir / "room.bt.json");
  const auto j = nlohmann::json::parse(meta);
  EXPECT_EQ(j["options"]["resolution_m"], 0.05);
  EXPECT_EQ(j["inputs"][0]["sha256"], sha256File(kRoom));
  const CliRun info = vantage("info room.bt --json", dir);
  ASSERT_EQ(info.code, 0) << info.err;
  const auto s = nlohmann::json::parse(info.out);
  EXPECT_EQ(s["resolution_m"], 0.05);
  EXPECT_GT(s["occupied_voxels"].get<int64_t>(), 1000);
  EXPECT_EQ(s["provenance"]["world"]["name"], "test_room");
  // Refuses to overwrite without --force, and leaves the old map alone.
  const std::string before = sha256File(dir / "room.bt");
  expectOneLineError(vantage("map '" + kRoom + "' -o room.bt -q", dir), "--force");
  EXPECT_EQ(sha256File(dir / "room.bt"), before);
  EXPECT_EQ(vantage("map '" + kRoom + "' -o room.bt -q --force", dir).code, 0);
  const CliRun world = vantage("info '" + kRoom + "'", dir);
  EXPECT_EQ(world.code, 0);
  EXPECT_NE(world.out.find("table"), std::string::npos);
}

TEST(Cli, BadInputIsOneLineNonZeroAndLeavesNothing) {
  const fs::path dir = test::scratchDir();
  test::writeText(dir / "unknown_key.yaml",
                  "vantage_world: 1\nname: t\nobjects:\n  - {class: table, box: {size: [1,1,1]}, "
                  "colour: red}\n");
  test::writeText(dir / "wrong_type.yaml",
                  "vantage_world: 1\nname: t\nobjects:\n  - {class: table, box: {size: big}}\n");
  fs::copy_file(test::sourceDir() / "tests/data/broken.obj", dir / "broken.obj");
  test::writeText(
      dir / "bad_mesh.yaml",
      "vantage_world: 1\nname: t\nobjects:\n  - {class: table, mesh: {path: broken.obj}}\n");
  test::writeText(dir / "unresolved.world",
                  "<sdf version='1.6'><world name='w'><include><uri>model://nowhere</uri>"
                  "</include></world></sdf>\n");
  test::writeText(dir / "not_a_map.bt", "just text\n");
  test::writeText(dir / "truncated.bt",
                  "# Octomap OcTree binary file\nid OcTree\nsize 99\nres 0.05\ndata\n\x01");
  test::writeText(dir / "bad_config.yaml", "map:\n  resolutoin_m: 0.1\n");
  const auto before = filesIn(dir);

  expectOneLineError(vantage("map missing.yaml -o out.bt -q", dir), "does not exist");
  expectOneLineError(vantage("map unknown_key.yaml -o out.bt -q", dir), "unknown key 'colour'");
  expectOneLineError(vantage("map wrong_type.yaml -o out.bt -q", dir), "box size");
  expectOneLineError(vantage("map bad_mesh.yaml -o out.bt -q", dir), "broken.obj");
  expectOneLineError(vantage("map unresolved.world -o out.bt -q", dir), "model://nowhere");
  expectOneLineError(vantage("info not_a_map.bt", dir), "not an OctoMap file");
  expectOneLineError(vantage("info truncated.bt", dir), "truncated");
  expectOneLineError(vantage("map '" + kRoom + "' -o out.bt -q --config bad_config.yaml", dir),
                     "unknown key 'map.resolutoin_m'");
  expectOneLineError(vantage("map '" + kRoom + "' -o out.bt -q --resolution -1", dir),
                     "resolution_m");
  expectOneLineError(vantage("map '" + kRoom + "' -o no/such/folder/out.bt -q", dir),
                     "does not exist");
  expectOneLineError(vantage("map '" + kRoom + "' -o out.png -q", dir), ".bt");
  const CliRun unknown = vantage("map '" + kRoom + "' -o out.bt --frobnicate", dir);
  EXPECT_EQ(unknown.code, 2);
  expectOneLineError(unknown, "frobnicate");
  EXPECT_EQ(filesIn(dir), before);  // nothing written, nothing half-written
}

const std::string kSemantics = (test::sourceDir() / "maps/semantics.yaml").string();

/// The fixture of many tests: tests/data/room.yaml mapped to DIR/room.bt and baked into DIR/b.
void mapAndBakeRoom(const fs::path& dir) {
  ASSERT_EQ(vantage("map '" + kRoom + "' -o room.bt -q", dir).code, 0);
  ASSERT_EQ(vantage("bake room.bt --semantics '" + kSemantics + "' -o b -q", dir).code, 0);
}

TEST(Cli, BakesABundleThatChecksItself) {
  const fs::path dir = test::scratchDir();
  ASSERT_EQ(vantage("map '" + kRoom + "' -o room.bt -q", dir).code, 0);
  const CliRun r = vantage("bake room.bt --semantics '" + kSemantics + "' -o bundle -q", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("table"), std::string::npos) << r.out;
  for (const char* f : {"manifest.json", "potential.pgm", "potential.yaml", "labels.png",
                        "containers.json", "viewpoints.npy", "targets.npy", "strength.npy",
                        "visibility_offsets.npy", "visibility_rows.npy", "heatmap_fused.png",
                        "heatmap_o00_yaw000.png", "heatmap_o07_yaw315.png"})
    EXPECT_TRUE(fs::exists(dir / "bundle" / f)) << f;
  std::ifstream mf(dir / "bundle/manifest.json");
  const auto m = nlohmann::json::parse(mf);
  EXPECT_EQ(m["map"]["sha256"], sha256File(dir / "room.bt"));
  EXPECT_EQ(m["semantics"]["sha256"], sha256File(kSemantics));
  EXPECT_EQ(m["options"]["yaws"], 8);
  EXPECT_EQ(m["options"]["camera"]["fx_px"], 525.0);
  EXPECT_EQ(vantage("info bundle", dir).code, 0);
  // Refuses to overwrite; a damaged bundle is reported by info.
  expectOneLineError(vantage("bake room.bt --semantics '" + kSemantics + "' -o bundle -q", dir),
                     "--force");
  { std::ofstream(dir / "bundle/targets.npy", std::ios::app) << "x"; }
  expectOneLineError(vantage("info bundle", dir), "targets.npy was modified");
}

// --export-grid: the dense problem and the CPU's V, read back as bench/gpu_check reads them.
TEST(Cli, ExportsTheDenseProblemForTheGpuCheck) {
  const fs::path dir = test::scratchDir();
  ASSERT_EQ(vantage("map '" + kRoom + "' -o room.bt -q", dir).code, 0);
  const CliRun r =
      vantage("bake room.bt --semantics '" + kSemantics + "' -o b -q --export-grid g", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  CsrPattern expected;
  const densebake::Problem p = densebake::readProblem(dir / "g", &expected);
  // The shipped V is what the CPU computes from the exported problem, and the bundle's V up to
  // the backends' disagreement (the bundle was baked with embree).
  EXPECT_TRUE(densebake::computeVisibility(p, densebake::RunOptions{}) == expected);
  std::ifstream mf(dir / "b/manifest.json");
  const auto sizes = nlohmann::json::parse(mf)["sizes"];
  EXPECT_EQ(expected.rows, sizes["viewpoints"].get<int64_t>());
  EXPECT_NEAR(static_cast<double>(expected.nnz()), sizes["visibility_nnz"].get<double>(),
              0.01 * expected.nnz());
  std::ifstream txt(dir / "g/problem.txt");
  const std::string text((std::istreambuf_iterator<char>(txt)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find(sha256File(dir / "room.bt")), std::string::npos);
  // Not replaced without --force; a damaged export is named.
  expectOneLineError(
      vantage("bake room.bt --semantics '" + kSemantics + "' -o b2 -q --export-grid g", dir),
      "--force");
  fs::remove(dir / "g/targets.npy");
  EXPECT_THROW(densebake::readProblem(dir / "g", &expected), Error);
}

TEST(Cli, BundleArraysLoadWithNumpyAndScipy) {
  if (std::system("/usr/bin/python3 -c 'import numpy, scipy.sparse' 2>/dev/null") != 0)
    GTEST_SKIP()
        << "numpy/scipy not installed for /usr/bin/python3 (scripts/install-deps.sh installs them)";
  const fs::path dir = test::scratchDir();
  ASSERT_NO_FATAL_FAILURE(mapAndBakeRoom(dir));
  test::writeText(dir / "check.py", R"(import json, numpy as np, scipy.sparse as sp
m = json.load(open("b/manifest.json"))
vp = np.load("b/viewpoints.npy"); tg = np.load("b/targets.npy"); st = np.load("b/strength.npy")
def unpack(name, n_cols):  # the packed rows of docs/bundle.md, with numpy alone
    offsets = np.load("b/%s_offsets.npy" % name); b = np.load("b/%s_rows.npy" % name).astype(np.int64)
    last = b < 0x80; vid = np.cumsum(last) - last; first = np.flatnonzero(np.r_[True, last[:-1]])
    vals = np.bincount(vid, weights=(b & 0x7F) << (7 * (np.arange(b.size) - first[vid])),
                       minlength=first.size).astype(np.int64)
    heads = vid[offsets[:-1]]; counts = vals[heads]
    keep = np.ones(vals.size, bool); keep[heads] = False; run = np.cumsum(vals[keep] + 1)
    indptr = np.r_[0, np.cumsum(counts)]
    cols = run - np.repeat(np.r_[0, run][indptr[:-1]], counts) - 1
    return sp.csr_matrix((np.ones(cols.size, bool), cols, indptr), shape=(offsets.size - 1, n_cols))
V = unpack("visibility", tg.shape[0])
Vt = unpack("visibility_t", vp.shape[0])
assert vp.dtype == np.float32 and vp.shape[1] == 3 and tg.shape[1] == 4
assert st.shape[0] == m["sizes"]["orientations"] and V.nnz == m["sizes"]["visibility_nnz"]
assert (V.T != Vt).nnz == 0
# strength = seen cells * r^2 / total area, at each viewpoint's grid cell
r = m["map"]["resolution_m"]; g = m["sizes"]["viewpoint_grid"]
seen = np.asarray(V.sum(axis=1)).ravel() * r * r / m["sizes"]["total_area_m2"]
O = st.shape[0]
for row in range(0, vp.shape[0], 97):
    x, y = vp[row, 0], vp[row, 1]
    u = int((x - g["origin_m"][0]) / g["stride_m"]); w = int((y - g["origin_m"][1]) / g["stride_m"])
    assert abs(st[row % O, w, u] - seen[row]) < 1e-6, (row, st[row % O, w, u], seen[row])
print("ok", V.shape, V.nnz)
)");
  const CliRun check{
      std::system(
          ("cd '" + dir.string() + "' && /usr/bin/python3 check.py > out.txt 2>&1").c_str()),
      "", ""};
  std::ifstream out(dir / "out.txt");
  const std::string text((std::istreambuf_iterator<char>(out)), std::istreambuf_iterator<char>());
  EXPECT_EQ(check.code, 0) << text;
  EXPECT_EQ(text.rfind("ok", 0), 0u) << text;
}

TEST(Cli, PlansTheNextViewAndRefusesBadPoses) {
  const fs::path dir = test::scratchDir();
  ASSERT_NO_FATAL_FAILURE(mapAndBakeRoom(dir));
  const CliRun p = vantage("plan b --pose 2.5,1.5,0 --write-explored seen.npy --map room.bt", dir);
  ASSERT_EQ(p.code, 0) << p.err;
  const auto j = nlohmann::json::parse(p.out);
  ASSERT_FALSE(j["viewpoint"].is_null()) << p.out;
  EXPECT_GT(j["new_area_m2"].get<double>(), 0.0);
  EXPECT_GT(j["time_s"].get<double>(), 0.0);
  EXPECT_GE(j["path_m"].size(), 1u);
  // With what that view saw marked explored, the next plan adds no more than what is left.
  const CliRun q =
      vantage("plan b --pose 2.5,1.5,0 --explored seen.npy --policy viewpoint_only", dir);
  ASSERT_EQ(q.code, 0) << q.err;
  const auto k = nlohmann::json::parse(q.out);
  EXPECT_GT(k["explored_m2"].get<double>(), 0.0);
  const CliRun s = vantage("sim b --start 2.5,1.5,0 --policy frontier --plot path.png", dir);
  EXPECT_EQ(s.code, 0) << s.err;
  EXPECT_TRUE(fs::exists(dir / "path.png"));
  const CliRun fc = vantage("sim b --start 2.5,1.5,0 --policy frontier_clusters", dir);
  EXPECT_EQ(fc.code, 0) << fc.err;
  EXPECT_NE(fc.out.find("frontier_clusters"), std::string::npos) << fc.out;
  // Bounded to a region with no viewpoint in it: nothing reachable, a clear error.
  expectOneLineError(vantage("plan b --pose 2.5,1.5,0 --region '20,20;21,20;21,21'", dir),
                     "no viewpoint is reachable");
  expectOneLineError(vantage("plan b --pose 2.5,1.5,0 --region '1,1;2,2'", dir),
                     "at least 3 are needed");
  expectOneLineError(vantage("plan b --pose 9,9,0", dir), "off the map");
  expectOneLineError(vantage("plan b --pose 3.0,0.5,0", dir), "not navigable");
  expectOneLineError(vantage("plan b --pose 2.5,1.5,0 --policy greedy", dir),
                     "unknown policy 'greedy'");
  expectOneLineError(vantage("plan b --pose 2.5,1.5", dir), "X,Y,YAW");
  test::writeText(dir / "other.bt", "x");
  expectOneLineError(vantage("plan b --pose 2.5,1.5,0 --map other.bt", dir),
                     "baked for another map");
  writeNpy(dir / "short.npy", {5}, std::vector<uint8_t>(5, 0));
  expectOneLineError(vantage("plan b --pose 2.5,1.5,0 --explored short.npy", dir), "explored mask");
}

// Issue 34, class 2: --write-explored replaces only a mask vantage wrote (its record names it),
// and only with --force or in place; a mask of another bundle is never read as this one's.
TEST(Cli, AnExploredMaskReplacesOnlyAMaskAndIsReadOnlyByItsBundle) {
  const fs::path dir = test::scratchDir();
  ASSERT_NO_FATAL_FAILURE(mapAndBakeRoom(dir));
  const std::string plan = "plan b --pose 2.5,1.5,0 ";
  // A copy of the bundle's own array (uint8 or not) is another file's data: never replaced.
  fs::copy_file(dir / "b/viewpoints.npy", dir / "vp.npy");
  writeNpy(dir / "user.npy", {5}, std::vector<uint8_t>(5, 7));
  const std::string vp_hash = sha256File(dir / "vp.npy");
  for (const char* f : {"vp.npy", "user.npy"})
    expectOneLineError(vantage(plan + "--write-explored " + f + " --force", dir),
                       "is not an explored mask vantage wrote");
  EXPECT_EQ(sha256File(dir / "vp.npy"), vp_hash);
  // A new mask comes with its record: the bundle's identity, the command.
  ASSERT_EQ(vantage(plan + "--write-explored m.npy", dir).code, 0);
  const auto record = nlohmann::json::parse(std::ifstream(dir / "m.npy.json"));
  EXPECT_EQ(record["bundle_manifest_sha256"], sha256File(dir / "b/manifest.json"));
  EXPECT_GT(record["explored"].get<int64_t>(), 0);
  EXPECT_EQ(record["cells"].get<int64_t>(), readNpy(dir / "m.npy").count());
  // An existing mask: replaced with --force, or updated in place when it is the input too.
  expectOneLineError(vantage(plan + "--write-explored m.npy", dir), "--force");
  EXPECT_EQ(vantage(plan + "--write-explored m.npy --force", dir).code, 0);
  EXPECT_EQ(vantage(plan + "--explored m.npy --write-explored m.npy", dir).code, 0);
  // A numpy-made mask (no record) is read on its size, and may be updated in place.
  writeNpy(dir / "np.npy", {readNpy(dir / "m.npy").count()},
           std::vector<uint8_t>(static_cast<size_t>(readNpy(dir / "m.npy").count()), 0));
  EXPECT_EQ(vantage(plan + "--explored np.npy --write-explored np.npy", dir).code, 0);
  // A record vantage did not write is not replaced either.
  test::writeText(dir / "n.npy.json", "{\"mine\": 1}");
  expectOneLineError(vantage(plan + "--write-explored n.npy --force", dir),
                     "n.npy.json: exists and is not a mask record vantage wrote");
  EXPECT_FALSE(fs::exists(dir / "n.npy"));
  // The same room baked again with other options is another bundle: its mask is refused here.
  ASSERT_EQ(vantage("bake room.bt --semantics '" + kSemantics + "' -o b4 --yaws 4 -q", dir).code,
            0);
  ASSERT_EQ(vantage("plan b4 --pose 2.5,1.5,0 --write-explored m4.npy", dir).code, 0);
  ASSERT_EQ(readNpy(dir / "m4.npy").count(), readNpy(dir / "m.npy").count());
  expectOneLineError(vantage(plan + "--explored m4.npy", dir),
                     "is the explored mask of another bundle");
  // A mask holds 0 and 1.
  writeNpy(dir / "bad.npy", {readNpy(dir / "m.npy").count()},
           std::vector<uint8_t>(static_cast<size_t>(readNpy(dir / "m.npy").count()), 2));
  expectOneLineError(vantage(plan + "--explored bad.npy", dir), "a mask holds 0 and 1 only");
}

TEST(Cli, ExpectedTimePlansUnderAPriorAndSimMeasuresIt) {
  const fs::path dir = test::scratchDir();
  ASSERT_NO_FATAL_FAILURE(mapAndBakeRoom(dir));
  const CliRun p = vantage("plan b --pose 2.5,1.5,0 --policy expected_time", dir);
  ASSERT_EQ(p.code, 0) << p.err;
  const auto j = nlohmann::json::parse(p.out);
  EXPECT_EQ(j["policy"], "expected_time");
  ASSERT_FALSE(j["viewpoint"].is_null()) << p.out;
  EXPECT_EQ(j["plan"][0], j["viewpoint"]["index"]);
  EXPECT_GT(j["expected_time_s"].get<double>(), 0.0);
  EXPECT_EQ(j["prior"]["kind"], "uniform");
  const CliRun o = vantage("plan b --pose 2.5,1.5,0 --policy expected_time --object mug", dir);
  ASSERT_EQ(o.code, 0) << o.err;
  const auto k = nlohmann::json::parse(o.out);
  EXPECT_EQ(k["prior"]["kind"], "object");
  EXPECT_EQ(k["prior"]["object"], "mug");
  // A bundle baked for the object carries its weights: its own prior is the object's.
  ASSERT_EQ(
      vantage("bake room.bt --semantics '" + kSemantics + "' --object mug -o bm -q", dir).code, 0);
  const auto m = nlohmann::json::parse(vantage("plan bm --pose 2.5,1.5,0", dir).out);
  EXPECT_EQ(m["prior"]["kind"], "object");
  // sim measures the expected time to find exactly, never under the clairvoyant bound.
  for (const char* policy : {"expected_time", "viewpoint_time", "frontier_clusters"}) {
    const CliRun s = vantage(std::string("sim b --start 2.5,1.5,0 --json --policy ") + policy, dir);
    ASSERT_EQ(s.code, 0) << s.err;
    const auto e = nlohmann::json::parse(s.out);
    EXPECT_GT(e["oracle_expected_time_to_find_s"].get<double>(), 0.0);
    EXPECT_GE(e["expected_time_to_find_s"].get<double>(),
              e["oracle_expected_time_to_find_s"].get<double>() - 1e-9)
        << policy;
    EXPECT_GE(e["p90_time_to_find_s"].get<double>(), e["median_time_to_find_s"].get<double>());
  }
  // Bad priors: one line each.
  writeNpy(dir / "short.npy", {5}, std::vector<float>(5, 1.0f));
  expectOneLineError(
      vantage("plan b --pose 2.5,1.5,0 --policy expected_time --prior short.npy", dir),
      "--prior short.npy");
  expectOneLineError(vantage("plan b --pose 2.5,1.5,0 --object teapot", dir), "not an object");
  expectOneLineError(vantage("plan b --pose 2.5,1.5,0 --object mug --prior short.npy", dir),
                     "give one");
  test::writeText(dir / "weights.yaml",
                  "vantage_semantics: 1\ncontainers:\n  table: {height_m: [0.6, 0.9], "
                  "area_m2: [0.1, 5]}\nobjects:\n  mug: {table: 0.7, shelf: 0.3}\n");
  expectOneLineError(vantage("plan b --pose 2.5,1.5,0 --object mug --semantics weights.yaml", dir),
                     "unknown container class 'shelf'");
}

TEST(Cli, ExperimentWritesTablesAndPlots) {
  const fs::path dir = test::scratchDir();
  const CliRun r = vantage("experiment -o exp --worlds meeting_rooms --placements 50 -q", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream csv(dir / "exp/results.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("world,start,", 0), 0u);
  int rows = 0;
  while (std::getline(csv, line)) rows += !line.empty();
  EXPECT_EQ(rows, 15);  // 3 starts × 5 policies
  std::ifstream find_csv(dir / "exp/find_time.csv");
  std::getline(find_csv, header);
  EXPECT_NE(header.find("expected_time_to_find_s"), std::string::npos);
  rows = 0;
  while (std::getline(find_csv, line)) rows += !line.empty();
  EXPECT_EQ(rows, (3 + 20) * 3);  // (A, B, C + 20 stratified starts) × 3 policies
  for (const char* f :
       {"exp/results.md", "exp/find_time.md", "exp/plots/meeting_rooms_find_curve.png",
        "exp/plots/meeting_rooms_explore.png", "exp/plots/meeting_rooms_find.png",
        "exp/plots/meeting_rooms_paths_A.png", "exp/bundles/meeting_rooms/manifest.json"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  expectOneLineError(vantage("plan exp/bundles/meeting_rooms --pose 1,1,0 --policy nope", dir),
                     "unknown policy");
}

TEST(Cli, BakeBadInputIsOneLineNonZeroAndLeavesNothing) {
  const fs::path dir = test::scratchDir();
  ASSERT_EQ(vantage("map '" + kRoom + "' -o room.bt -q", dir).code, 0);
  test::writeText(dir / "bad_class.yaml",
                  "vantage_semantics: 1\ncontainers:\n  table: {height_m: [0.6, 0.9], "
                  "area_m2: [0.1, 5]}\nobjects:\n  mug: [tabel]\n");
  test::writeText(dir / "zero_fov.yaml", "bake:\n  camera: {width_px: 0}\n");
  test::writeText(dir / "ranges.yaml", "bake:\n  camera: {min_range_m: 4.0, max_range_m: 4.0}\n");
  test::writeText(dir / "res.yaml", "bake:\n  resolution_m: 0.10\n");
  test::writeText(dir / "bad.bt",
                  "# Octomap OcTree binary file\nid OcTree\nsize 50\nres 0.05\ndata\n");
  const std::string sem = " --semantics '" + kSemantics + "' -q";
  const auto before = filesIn(dir);
  expectOneLineError(vantage("bake room.bt --semantics bad_class.yaml -o b -q", dir),
                     "unknown container class 'tabel'");
  expectOneLineError(vantage("bake room.bt" + sem + " -o b --config zero_fov.yaml", dir),
                     "field of view");
  expectOneLineError(vantage("bake room.bt" + sem + " -o b --config ranges.yaml", dir),
                     "min_range_m");
  expectOneLineError(vantage("bake room.bt" + sem + " -o b --yaws 0", dir), "yaws");
  expectOneLineError(vantage("bake room.bt" + sem + " -o b --config res.yaml", dir), "resolution");
  expectOneLineError(vantage("bake missing.bt" + sem + " -o b", dir), "does not exist");
  expectOneLineError(vantage("bake bad.bt" + sem + " -o b", dir), "truncated");
  expectOneLineError(vantage("bake room.bt" + sem + " -o no/such/b", dir), "does not exist");
  expectOneLineError(vantage("bake room.bt" + sem + " -o /proc/b", dir), "/proc");
  expectOneLineError(vantage("bake room.bt" + sem + " -o b --object teapot", dir),
                     "unknown object 'teapot'");
  std::string no_cuda;
  if (!densebake::cudaAvailable(&no_cuda)) {
#ifdef VANTAGE_HAVE_CUDA
    expectOneLineError(vantage("bake room.bt" + sem + " -o b --backend cuda", dir),
                       "no CUDA device here");
#else
    expectOneLineError(vantage("bake room.bt" + sem + " -o b --backend cuda", dir),
                       "-DVANTAGE_WITH_CUDA=ON");
#endif
    expectOneLineError(vantage("bake room.bt" + sem + " -o b --backend cuda", dir),
                       "use --backend embree");
  }
  expectOneLineError(
      vantage("bake room.bt" + sem + " -o b --backend cpu-dda --device-memory-mb 0.001", dir),
      "raise --device-memory-mb");
  expectOneLineError(vantage("bake room.bt" + sem + " -o b --backend optix", dir),
                     "unknown backend 'optix'");
  EXPECT_EQ(filesIn(dir), before);
}

/// An ASCII PCD of x y z points (NAN for none), organized as width × height.
std::string asciiPcd(const std::vector<std::array<float, 3>>& pts, int width, int height) {
  std::ostringstream s;
  s << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
    << width << "\nHEIGHT " << height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << pts.size()
    << "\nDATA ascii\n";
  for (const auto& p : pts) s << p[0] << " " << p[1] << " " << p[2] << "\n";
  return s.str();
}

TEST(Cli, RendersAFrameAndObservesIt) {
  if (!VANTAGE_HAVE_PCL) GTEST_SKIP() << "built without PCL (-DVANTAGE_WITH_PCL=OFF): no PCD files";
  const fs::path dir = test::scratchDir();
  ASSERT_NO_FATAL_FAILURE(mapAndBakeRoom(dir));
  // From the room's middle looking west at the table (1.0, 2.0), with a box standing on it.
  const std::string pose = "--pose 2.3,1.6,2.6";
  const CliRun r = vantage("render '" + kRoom + "' " + pose +
                               " --bundle b -o f.pcd --preview f.png --depth-png d.png "
                               "--object box:0.1x0.1x0.2@1.2,2.0,0.3 --noise nguyen2012 --seed 3",
                           dir);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"f.pcd", "f.pcd.json", "f.png", "d.png"}) EXPECT_TRUE(fs::exists(dir / f));
  const auto rec = nlohmann::json::parse(std::ifstream(dir / "f.pcd.json"));
  EXPECT_EQ(rec["world"]["sha256"], sha256File(kRoom));
  EXPECT_EQ(rec["noise"]["model"], "nguyen2012");
  EXPECT_EQ(rec["noise"]["seed"], 3);
  EXPECT_TRUE(rec["noise"]["disparity_quantization"].get<bool>());
  ASSERT_EQ(rec["objects"].size(), 1u);
  EXPECT_NEAR(rec["objects"][0]["z_m"].get<double>(), 0.75, 1e-3);  // on the table top
  EXPECT_EQ(rec["objects"][0]["on"], "table");
  EXPECT_DOUBLE_EQ(rec["camera_pose_in_map"]["translation_m"][2].get<double>(), 1.0);
  // observe: the table's cells, then nothing new with the mask it wrote.
  const CliRun o = vantage("observe b --cloud f.pcd " + pose + " --write-explored m.npy", dir);
  ASSERT_EQ(o.code, 0) << o.err;
  const auto j = nlohmann::json::parse(o.out);
  EXPECT_GT(j["new_area_m2"].get<double>(), 0.05);
  EXPECT_GT(j["points"]["used"].get<int64_t>(), 1000);
  EXPECT_EQ(j["points"]["total"].get<int64_t>(), 640 * 480);
  const CliRun again = vantage("observe b --cloud f.pcd " + pose + " --explored m.npy", dir);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["new_cells"], 0);
  // The same frame registered into the map (VIEWPOINT = the camera) needs no pose and sees the
  // same cells.
  ASSERT_EQ(vantage("render '" + kRoom + "' " + pose +
                        " --bundle b -o g.pcd --frame map --object "
                        "box:0.1x0.1x0.2@1.2,2.0,0.3 --noise nguyen2012 --seed 3",
                    dir)
                .code,
            0);
  const CliRun om = vantage("observe b --cloud g.pcd", dir);
  ASSERT_EQ(om.code, 0) << om.err;
  EXPECT_EQ(nlohmann::json::parse(om.out)["seen_cells"], j["seen_cells"]);
  EXPECT_EQ(nlohmann::json::parse(om.out)["cloud_frame"], "map");
  // recognize (segmentation only so far): the box on the table is the one cluster, in the map
  // where it was placed; --labels writes the cloud with each point's cluster id.
  const CliRun seg = vantage("recognize f.pcd " + pose + " --bundle b --labels l.pcd", dir);
  ASSERT_EQ(seg.code, 0) << seg.err;
  const auto rj = nlohmann::json::parse(seg.out);
  EXPECT_NEAR(rj["plane"]["height_above_floor_m"].get<double>(), 0.75, 0.02);
  ASSERT_EQ(rj["clusters"].size(), 1u) << seg.out;
  EXPECT_NEAR(rj["clusters"][0]["centroid_map_m"][0].get<double>(), 1.2, 0.06);
  EXPECT_NEAR(rj["clusters"][0]["centroid_map_m"][1].get<double>(), 2.0, 0.06);
  EXPECT_TRUE(rj["clusters"][0]["class"].is_null());
  std::ifstream labels(dir / "l.pcd");
  std::string header((std::istreambuf_iterator<char>(labels)), std::istreambuf_iterator<char>());
  EXPECT_NE(header.find("FIELDS x y z label"), std::string::npos);
  EXPECT_NE(header.find("WIDTH 640"), std::string::npos);
  // The simulator with the rendered sensor runs a whole search.
  const CliRun sim =
      vantage("sim b --start 2.5,1.5,0 --sensor rendered --world '" + kRoom + "'", dir);
  ASSERT_EQ(sim.code, 0) << sim.err;
  EXPECT_NE(sim.out.find("rendered sensor"), std::string::npos) << sim.out;
}

TEST(Cli, RenderAndObserveBadInputIsOneLineNonZeroAndLeavesNothing) {
  if (!VANTAGE_HAVE_PCL) GTEST_SKIP() << "built without PCL (-DVANTAGE_WITH_PCL=OFF): no PCD files";
  const fs::path dir = test::scratchDir();
  ASSERT_NO_FATAL_FAILURE(mapAndBakeRoom(dir));
  const auto before = filesIn(dir);
  const std::string render = "render '" + kRoom + "' --pose 2.3,1.6,2.6 -o x.pcd ";
  expectOneLineError(vantage(render + "--object teapot@1.0,2.0", dir), "unknown object 'teapot'");
  expectOneLineError(
      vantage(render + "--object box:0.1x0.1x0.1@2.5,1.5", dir),
      "'floor' (floor, 0.00 m above the floor), and nothing under it is a container");
  expectOneLineError(vantage(render + "--object box:0.1x0.1x0.1@2.0,0.0", dir),
                     "nothing under it is a container");
  expectOneLineError(vantage(render + "--object mug", dir), "NAME@X,Y");
  expectOneLineError(vantage(render + "--object box:0.1x0.1x0.1@#5", dir), "needs --bundle");
  expectOneLineError(vantage(render + "--bundle b --object box:0.1x0.1x0.1@#99999999", dir),
                     "container cells");
  expectOneLineError(vantage(render + "--noise gaussian", dir), "unknown noise model");
  expectOneLineError(vantage(render + "--frame world", dir), "--frame");
  expectOneLineError(vantage("render nowhere.yaml --pose 1,1,0 -o x.pcd", dir), "does not exist");
  expectOneLineError(vantage("render '" + kRoom + "' --pose 30,1,0 -o x.pcd", dir),
                     "off the world");
  EXPECT_EQ(filesIn(dir), before);  // nothing left behind
  // An existing output is kept unless --force.
  test::writeText(dir / "mine.pcd", "precious");
  expectOneLineError(vantage("render '" + kRoom + "' --pose 2.3,1.6,2.6 -o mine.pcd", dir),
                     "--force");
  std::ifstream mine(dir / "mine.pcd");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(mine), std::istreambuf_iterator<char>()),
            "precious");
  fs::remove(dir / "mine.pcd");

  // A bundle of another world: the frame renders, with a warning.
  const std::string office = (test::sourceDir() / "maps/office.yaml").string();
  const CliRun other =
      vantage("render '" + office + "' --pose 2.3,1.6,2.6 --bundle b -o other.pcd", dir);
  EXPECT_EQ(other.code, 0) << other.err;
  EXPECT_NE(other.err.find("mapped from another world"), std::string::npos) << other.err;

  // Clouds: the frame's shape does not matter (an unorganized cloud works), its content does.
  const std::string obs = "observe b --pose 2.3,1.6,2.6 --cloud ";
  ASSERT_EQ(vantage(render + "--bundle b", dir).code, 0);
  const CliRun seen = vantage(obs + "x.pcd", dir);
  ASSERT_EQ(seen.code, 0) << seen.err;
  test::writeText(dir / "nan.pcd",
                  asciiPcd(std::vector<std::array<float, 3>>(12, {NAN, NAN, NAN}), 4, 3));
  expectOneLineError(vantage(obs + "nan.pcd", dir), "NaN");
  test::writeText(dir / "empty.pcd", asciiPcd({}, 0, 1));
  expectOneLineError(vantage(obs + "empty.pcd", dir), "empty");
  test::writeText(dir / "mm.pcd", asciiPcd({{100, 50, 2000}, {120, 40, 2100}, {0, 0, 1900}}, 3, 1));
  expectOneLineError(vantage(obs + "mm.pcd", dir), "millimetres");
  test::writeText(dir / "flat.pcd", asciiPcd({{0.0f, 0.2f, 1.5f}, {0.1f, 0.2f, 1.6f}}, 2, 1));
  EXPECT_EQ(vantage(obs + "flat.pcd", dir).code, 0);  // unorganized, in range: fine
  test::writeText(dir / "noxyz.pcd",
                  "# .PCD v0.7\nVERSION 0.7\nFIELDS intensity\nSIZE 4\nTYPE F\nCOUNT 1\n"
                  "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n3\n");
  expectOneLineError(vantage(obs + "noxyz.pcd", dir), "no float x, y, z fields");
  test::writeText(dir / "junk.pcd", "not a point cloud");
  expectOneLineError(vantage(obs + "junk.pcd", dir), "not a readable PCD");
  expectOneLineError(vantage(obs + "missing.pcd", dir), "does not exist");
  expectOneLineError(vantage("observe b --pose 40,40,0 --cloud x.pcd", dir), "off the map");
  expectOneLineError(vantage("observe b --cloud x.pcd", dir), "--pose");
  expectOneLineError(vantage(obs + "x.pcd --tolerance 2", dir), "--tolerance");
  expectOneLineError(vantage("recognize nan.pcd", dir), "NaN");
  expectOneLineError(vantage("recognize empty.pcd", dir), "empty");
  expectOneLineError(vantage("recognize flat.pcd", dir), "fewer than 3 finite points");
  expectOneLineError(vantage("recognize x.pcd --models m", dir), "no such model store folder");
  expectOneLineError(vantage("recognize x.pcd --pose 2.3,1.6,2.6", dir), "--bundle");
  test::writeText(dir / "precious.npy", "not a mask");
  expectOneLineError(vantage(obs + "x.pcd --write-explored precious.npy", dir),
                     "precious.npy: exists and is not an explored mask vantage wrote");
}

// Issue 34, class 7: commands that accepted wrong input now refuse it, one line each.
TEST(Cli, WrongInputOfTheSecondCampaignIsRefused) {
  if (!VANTAGE_HAVE_PCL) GTEST_SKIP() << "built without PCL (-DVANTAGE_WITH_PCL=OFF): no PCD files";
  const fs::path dir = test::scratchDir();
  ASSERT_NO_FATAL_FAILURE(mapAndBakeRoom(dir));
  ASSERT_EQ(vantage("render '" + kRoom + "' --pose 2.3,1.6,2.6 -o x.pcd", dir).code, 0);
  const auto before = filesIn(dir);
  expectOneLineError(vantage("recognize x.pcd --pose 40,40,0 --bundle b", dir), "off the map");
  expectOneLineError(vantage("recognize x.pcd --unknown-distance nan", dir),
                     "--unknown-distance: must be a finite distance >= 0");
  expectOneLineError(vantage("recognize x.pcd --unknown-distance -1", dir),
                     "--unknown-distance: must be a finite distance >= 0");
  expectOneLineError(vantage("recognize x.pcd -k 3", dir), "-k needs --models");
  expectOneLineError(vantage("recognize x.pcd --unknown-distance 5", dir),
                     "--unknown-distance needs --models");
  const std::string render = "render '" + kRoom + "' --pose 2.3,1.6,2.6 ";
  expectOneLineError(vantage(render + "-o y.pcd --seed 18446744073709551616", dir),
                     "--seed: must be a whole number 0 to 18446744073709551615");
  expectOneLineError(vantage(render + "-o y.pcd --seed -1", dir),
                     "--seed: must be a whole number 0 to 18446744073709551615");
  expectOneLineError(vantage(render + "-o y.txt", dir), "name it with .pcd");
  expectOneLineError(vantage(render + "-o y.pcd --preview y.jpg", dir), "name it with .png");
  expectOneLineError(vantage("plan b --pose 0x1,1,0", dir), "expected X,Y,YAW");
  expectOneLineError(vantage("plan b --pose inf,1,0", dir), "expected X,Y,YAW");
  expectOneLineError(vantage("sim b --start 2.5,1.5,0 --plot p.jpg", dir), "name it with .png");
  EXPECT_EQ(filesIn(dir), before);  // nothing written
  // The largest seed is a seed.
  EXPECT_EQ(vantage(render + "-o y.pcd --seed 18446744073709551615", dir).code, 0);
}

/// An ASCII PCD of a 1 m × 1 m patch of points `scale` units from the camera (1: metres).
std::string patchPcd(double scale, int n = 40) {
  std::ostringstream pts;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      pts << (i * 0.025 - 0.5) * scale << " " << (j * 0.025 - 0.5) * scale << " " << 1.0 * scale
          << "\n";
  const std::string count = std::to_string(n * n);
  return "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + count +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + count + "\nDATA ascii\n" + pts.str();
}

// The rest of the second campaign's classes 7 and 8: each input once accepted in silence, or
// refused with a message naming the wrong thing.
TEST(Cli, TheSecondCampaignsOtherInputsAreRefusedByName) {
  const fs::path dir = test::scratchDir();
  ASSERT_NO_FATAL_FAILURE(mapAndBakeRoom(dir));
  const std::string sem =
      "--semantics '" + (test::sourceDir() / "maps/semantics.yaml").string() + "'";
  // An OctoMap whose tree type OctoMap does not have.
  {
    std::ifstream in(dir / "room.bt", std::ios::binary);
    std::string bt((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    bt.replace(bt.find("id OcTree"), 9, "id FooTree");
    test::writeText(dir / "foo.bt", bt);
  }
  expectOneLineError(vantage("bake foo.bt " + sem + " -o f -q", dir),
                     "OctoMap tree type 'FooTree' is not one vantage reads");
  // A mesh with a NaN corner, and one with an infinite corner (1e999 reads as inf).
  for (const char* bad : {"nan", "1e999"}) {
    test::writeText(dir / "bad.obj", std::string("v 0 0 0\nv 1 0 0\nv ") + bad + " 1 0\nf 1 2 3\n");
    test::writeText(dir / "bad.yaml",
                    "vantage_world: 1\nname: t\nobjects:\n  - {name: thing, class: table, mesh: "
                    "{path: bad.obj}}\n");
    expectOneLineError(vantage("map bad.yaml -o bad.bt -q", dir),
                       "a face uses vertex 2, which is not a finite point");
  }
  expectOneLineError(
      vantage("render '" + kRoom + "' --pose 2.3,1.6,2.6 -o y.pcd --model-path /nonexistent", dir),
      "--model-path: '/nonexistent' does not exist");
  expectOneLineError(vantage("map '" + kRoom + "' -o r2.bt --model-path room.bt", dir),
                     "--model-path: 'room.bt' is not a folder");
  // Empty values are refused before any work (once: a bake computed, then ": could not be
  // written").
  expectOneLineError(vantage("bake room.bt " + sem + " -o '' -q", dir),
                     "--output: needs a value, got ''");
  expectOneLineError(vantage("sim b --start 2.5,1.5,0 --plot ''", dir),
                     "--plot: needs a value, got ''");
  expectOneLineError(vantage("plan '' --pose 2.5,1.5,0", dir), "bundle: needs a value, got ''");
  // A folder or a FIFO where a bundle file should be is not "missing".
  fs::copy(dir / "b", dir / "bf", fs::copy_options::recursive);
  fs::remove(dir / "bf/potential.pgm");
  fs::create_directory(dir / "bf/potential.pgm");
  expectOneLineError(vantage("plan bf --pose 2.5,1.5,0", dir),
                     "potential.pgm is a folder, not a file");
  fs::copy(dir / "b", dir / "bq", fs::copy_options::recursive);
  fs::remove(dir / "bq/strength.npy");
  ASSERT_EQ(::mkfifo((dir / "bq/strength.npy").c_str(), 0600), 0);
  expectOneLineError(vantage("plan bq --pose 2.5,1.5,0", dir),
                     "strength.npy is not a regular file (a FIFO, device or dangling link)");
  // A model store with a damaged manifest is a store to retrain, not a bundle to re-bake.
  fs::create_directories(dir / "store");
  test::writeText(dir / "store/manifest.json", "{bad");
  test::writeText(dir / "store/index.flann", "x");
  expectOneLineError(vantage("info store", dir), "make the store again with vantage train");
  expectOneLineError(vantage("plan store --pose 2.5,1.5,0", dir),
                     "is a model store (vantage train's output), not a bake bundle");
  // The bundle records its map's absolute path: the other-world warning holds from any folder.
  fs::create_directories(dir / "elsewhere");
  const std::string office = (test::sourceDir() / "maps/office.yaml").string();
  const CliRun other =
      vantage("render '" + office + "' --pose 2,2,0 --bundle ../b -o o.pcd", dir / "elsewhere");
  if (VANTAGE_HAVE_PCL) {
    EXPECT_EQ(other.code, 0) << other.err;
    EXPECT_NE(other.err.find("mapped from another world than"), std::string::npos) << other.err;
  }
  EXPECT_TRUE(fs::path(nlohmann::json::parse(std::ifstream(dir / "b/manifest.json"))["map"]["path"]
                           .get<std::string>())
                  .is_absolute());
  if (VANTAGE_HAVE_PCL) {
    // A catalogue naming one object twice (yaml-cpp keeps both: both were trained).
    test::writeText(dir / "twice.yaml",
                    "vantage_objects: 1\nobjects:\n  beer: {class: water_bottle, primitive: "
                    "cylinder:0.055x0.23}\n  beer: {class: cube, primitive: box:0.05x0.05x0.05}\n");
    expectOneLineError(vantage("train twice.yaml -o m -q", dir),
                       "twice.yaml:4: object 'beer' is listed twice (first at line 3)");
    ASSERT_EQ(vantage("render '" + kRoom + "' --pose 2.3,1.6,2.6 -o x.pcd", dir).code, 0);
    // A cloud in millimetres: observe asked "millimetres?", recognize said nothing.
    test::writeText(dir / "mm.pcd", patchPcd(1000));
    expectOneLineError(vantage("recognize mm.pcd", dir),
                       "is the cloud in millimetres? PCD is in metres");
    // Clouds of different sizes are not merged "per pixel".
    test::writeText(dir / "patch.pcd", patchPcd(1));
    expectOneLineError(
        vantage("recognize x.pcd patch.pcd", dir),
        "a per-pixel mean needs organized frames of one size; give --accumulate voxel");
  }
  EXPECT_FALSE(fs::exists(dir / "f"));
  EXPECT_FALSE(fs::exists(dir / "bad.bt"));
  EXPECT_FALSE(fs::exists(dir / "m"));
}

// Issue 34, class 3: a bundle is read back by its readers before it lands; one a reader refuses
// never appears, and the error names the bundle asked for, not its temporary folder.
TEST(BundleWriter, ABundleThatDoesNotReadBackNeverLands) {
  const fs::path dir = test::scratchDir();
  const World world = loadWorld(test::sourceDir() / "tests/data/room.yaml");
  const MapResult m = buildMap(world, MapOptions{});
  writeOctoMap(*m.tree, dir / "room.bt", true);
  EXPECT_EQ(readOctoMap(dir / "room.bt")->size(), m.tree->size());  // the map read back too
  Semantics sem;
  sem.classes.push_back({"table", 0.6, 0.9, 0.05, 10.0});
  test::writeText(dir / "sem.yaml", "semantics for the test\n");
  BakeOptions bo;
  const BakeResult br = bake(VoxelMap::fromOcTree(*m.tree), sem, bo);
  const auto provenance = bundle::provenanceFor(dir / "room.bt", dir / "sem.yaml", {"test"}, "t");
  fs::path staged;
  try {
    writeBundle(dir / "b", br, bo, provenance, false, [&](const fs::path& p) {
      staged = p;
      (void)Bundle::load(p);  // the staged folder is a whole bundle already
      throw Error(p.string() + "/strength.npy: refused by a stricter reader");
    });
    ADD_FAILURE() << "a bundle its reader refused was written";
  } catch (const Error& e) {
    const std::string why = e.what();
    EXPECT_NE(why.find("b: the bundle written does not read back, so it is not kept"),
              std::string::npos)
        << why;
    EXPECT_NE(why.find((dir / "b/strength.npy").string()), std::string::npos) << why;
    EXPECT_EQ(why.find(".tmp-"), std::string::npos) << why;
  }
  EXPECT_FALSE(staged.empty());
  EXPECT_FALSE(fs::exists(dir / "b"));
  EXPECT_FALSE(fs::exists(staged));
  writeBundle(dir / "b", br, bo, provenance, false,
              [](const fs::path& p) { (void)Bundle::load(p); });
  EXPECT_NO_THROW(Bundle::load(dir / "b"));
}

// Issue 33: observe takes a depth image (16-bit PNG, intrinsics, scale, the optical frame's pose
// in the map) as well as a cloud: a frame rendered both ways explores the same cells.
TEST(Cli, ObserveTakesADepthImageAsWellAsACloud) {
  if (!VANTAGE_HAVE_PCL) GTEST_SKIP() << "built without PCL (-DVANTAGE_WITH_PCL=OFF): no observe";
  const fs::path dir = test::scratchDir();
  ASSERT_NO_FATAL_FAILURE(mapAndBakeRoom(dir));
  ASSERT_EQ(
      vantage("render '" + kRoom + "' --pose 2.3,1.6,2.6 --bundle b -o d.pcd --depth-png d.png",
              dir)
          .code,
      0);
  const auto record = nlohmann::json::parse(std::ifstream(dir / "d.pcd.json"));
  const auto& t = record["camera_pose_in_map"]["translation_m"];
  const auto& q = record["camera_pose_in_map"]["quaternion_wxyz"];
  std::ostringstream pose;
  pose.precision(17);
  pose << t[0].get<double>() << "," << t[1].get<double>() << "," << t[2].get<double>() << ","
       << q[1].get<double>() << "," << q[2].get<double>() << "," << q[3].get<double>() << ","
       << q[0].get<double>();
  const std::string depth =
      "observe b --depth d.png --intrinsics 525,525,319.5,239.5 --depth-scale 1000 --camera-pose " +
      pose.str();
  const CliRun cloud = vantage("observe b --cloud d.pcd --pose 2.3,1.6,2.6", dir);
  const CliRun image = vantage(depth, dir);
  ASSERT_EQ(cloud.code, 0) << cloud.err;
  ASSERT_EQ(image.code, 0) << image.err;
  const auto jc = nlohmann::json::parse(cloud.out), jd = nlohmann::json::parse(image.out);
  const int64_t nc = jc["new_cells"].get<int64_t>(), nd = jd["new_cells"].get<int64_t>();
  EXPECT_GT(nc, 200);
  EXPECT_LE(std::abs(nc - nd), 3) << "the PNG's millimetres move a few edge cells, no more";
  EXPECT_EQ(jd["cloud_frame"], "camera");
  EXPECT_EQ(jd["depth"]["depth_scale"], 1000.0);
  // Wrong or missing pieces: one line each, before any work.
  writeGrayPng(dir / "eight.png", 4, 3, std::vector<uint16_t>(12, 9), false);
  test::writeText(dir / "text.png", "not an image");
  const std::string k = " --intrinsics 525,525,319.5,239.5 --depth-scale 1000 --camera-pose ";
  expectOneLineError(vantage("observe b --cloud d.pcd --depth d.png", dir), "one of them");
  expectOneLineError(vantage("observe b", dir), "--cloud FRAME.pcd or --depth FRAME.png");
  expectOneLineError(vantage("observe b --depth d.png --camera-pose 1,1,1,0,0,0,1", dir),
                     "--depth needs --intrinsics FX,FY,CX,CY");
  expectOneLineError(vantage("observe b --depth d.png --intrinsics 525,525,319.5,239.5 "
                             "--camera-pose 1,1,1,0,0,0,1",
                             dir),
                     "--depth needs --depth-scale");
  expectOneLineError(vantage("observe b --depth d.png" + k + "1,1,1,0,0,0,2", dir),
                     "has norm 2.000000, not 1");
  expectOneLineError(vantage("observe b --depth d.png" + k + "1,1,1,0,0,0,0", dir),
                     "has norm 0.000000, not 1");
  expectOneLineError(vantage("observe b --depth d.png" + k + "1,1,1", dir),
                     "--depth needs --camera-pose TX,TY,TZ,QX,QY,QZ,QW");
  expectOneLineError(vantage("observe b --depth d.png --pose 2,2,0" + k + "1,1,1,0,0,0,1", dir),
                     "--pose is for a camera-frame --cloud");
  expectOneLineError(vantage("observe b --depth eight.png" + k + "1,1,1,0,0,0,1", dir),
                     "eight.png: an 8-bit image");
  expectOneLineError(vantage("observe b --depth text.png" + k + "1,1,1,0,0,0,1", dir),
                     "text.png: not a PNG image");
  expectOneLineError(vantage("observe b --depth d.png --intrinsics 525,525,900,239.5 "
                             "--depth-scale 1000 --camera-pose 1,1,1,0,0,0,1",
                             dir),
                     "the principal point (900, 239.5) lies outside the 640 × 480 image");
  expectOneLineError(vantage("observe b --cloud d.pcd --pose 2.3,1.6,2.6 --depth-scale 5000", dir),
                     "go with --depth");
}

/// The container cells of bundle `b` (in `dir`) that a TUM depth frame lands on, computed here
/// on its own: each return through the pinhole (TUM fr1's intrinsics, 5000 units a metre), into
/// the map by the pose (tx ty tz qx qy qz qw); a cell is seen when a return within the camera's
/// 0.5-4 m lies in its square column within one voxel of its top.
std::vector<uint8_t> backProjectedCells(const fs::path& bundle, const fs::path& frame,
                                        const std::array<double, 7>& p) {
  const GrayImage img = readGrayPng(frame);
  const Eigen::Quaterniond rot(p[6], p[3], p[4], p[5]);
  const Eigen::Matrix3d R = rot.normalized().toRotationMatrix();
  const Eigen::Vector3d c(p[0], p[1], p[2]);
  const NpyArray targets = readNpy(bundle / "targets.npy");
  const double res =
      nlohmann::json::parse(std::ifstream(bundle / "manifest.json"))["map"]["resolution_m"]
          .get<double>();
  std::map<std::pair<int64_t, int64_t>, std::vector<int64_t>> column;
  const float* tg = targets.as<float>();
  for (int64_t i = 0; i < targets.shape[0]; ++i)
    column[{static_cast<int64_t>(std::floor(tg[4 * i] / res)),
            static_cast<int64_t>(std::floor(tg[4 * i + 1] / res))}]
        .push_back(i);
  std::vector<uint8_t> seen(static_cast<size_t>(targets.shape[0]), 0);
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u) {
      const double d = img.values[static_cast<size_t>(v) * img.width + u] / 5000.0;
      if (!(d >= 0.5 && d <= 4.0)) continue;
      const Eigen::Vector3d w =
          R * Eigen::Vector3d((u - 318.6) * d / 517.3, (v - 255.3) * d / 516.5, d) + c;
      const auto it = column.find({static_cast<int64_t>(std::floor(w.x() / res)),
                                   static_cast<int64_t>(std::floor(w.y() / res))});
      if (it == column.end()) continue;
      for (const int64_t t : it->second)
        if (std::abs(w.z() - tg[4 * t + 2]) <= res) seen[static_cast<size_t>(t)] = 1;
    }
  return seen;
}

/// How two masks agree: {cells in both, cells in either, cells in `b`}.
std::array<int64_t, 3> agreement(const uint8_t* a, const std::vector<uint8_t>& b) {
  std::array<int64_t, 3> n{0, 0, 0};
  for (size_t i = 0; i < b.size(); ++i) {
    n[0] += a[i] && b[i];
    n[1] += a[i] || b[i];
    n[2] += b[i] != 0;
  }
  return n;
}

/// freiburg1_360.bt baked into dir/b (TUM's fr1 sequences share its frame).
void bakeFreiburg(const fs::path& dir) {
  ASSERT_EQ(vantage("bake '" + (test::sharedData() / "octomap/freiburg1_360.bt").string() +
                        "' --semantics '" + kSemantics + "' -o b -q",
                    dir)
                .code,
            0);
}

// A real Kinect frame of TUM fr1/rpy with its motion-capture pose, on a bundle of
// freiburg1_360.bt (the same motion-capture frame): the cells observe marks are those the test's
// own back-projection of the image lands on.
TEST(Cli, ObserveARealDepthFrameOnTheOctoMapOfItsRoom) {
  if (!VANTAGE_HAVE_PCL) GTEST_SKIP() << "built without PCL (-DVANTAGE_WITH_PCL=OFF): no observe";
  VANTAGE_REQUIRE_SHARED_DATA();
  const fs::path dir = test::scratchDir();
  ASSERT_NO_FATAL_FAILURE(bakeFreiburg(dir));
  // Frame 1305031233.534161 and the ground truth nearest it (1.1 ms away).
  const fs::path frame = test::sharedData() / "tum_fr1_rpy/depth/1305031233.534161.png";
  const std::array<double, 7> p = {1.2789, 0.6188, 1.5224, 0.6940, 0.6299, -0.1974, -0.2874};
  std::ostringstream pose;
  for (size_t i = 0; i < p.size(); ++i) pose << (i ? "," : "") << p[i];
  const CliRun r = vantage("observe b --depth '" + frame.string() +
                               "' --intrinsics 517.3,516.5,318.6,255.3 --depth-scale 5000 "
                               "--camera-pose " +
                               pose.str() + " --write-explored m.npy",
                           dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto [both, either, mine] =
      agreement(readNpy(dir / "m.npy").as<uint8_t>(), backProjectedCells(dir / "b", frame, p));
  std::cout << "the test's back-projection " << mine << " cells, both " << both << " of " << either
            << "\n";
  EXPECT_GT(mine, 500) << "the frame shows the room's tables";
  EXPECT_GE(static_cast<double>(both), 0.98 * static_cast<double>(either))
      << both << " cells both ways, " << either << " either way";
}

// Issue 33: vantage replay walks the recorded sequence (every 24th frame here), each frame with
// its nearest ground-truth pose; its explored cells are the union of the test's own
// back-projections of the same frames, with the poses the test matched itself.
TEST(Cli, ReplayOfARecordedSequenceExploresWhatItsFramesShow) {
  if (!VANTAGE_HAVE_PCL) GTEST_SKIP() << "built without PCL (-DVANTAGE_WITH_PCL=OFF): no replay";
  VANTAGE_REQUIRE_SHARED_DATA();
  const fs::path dir = test::scratchDir();
  const fs::path tum = test::sharedData() / "tum_fr1_rpy";
  ASSERT_NO_FATAL_FAILURE(bakeFreiburg(dir));
  // Every 24th frame here; VANTAGE_REPLAY_EVERY=1 compares the whole sequence (a minute).
  const char* every_env = std::getenv("VANTAGE_REPLAY_EVERY");
  const size_t every = every_env ? std::max(1, std::atoi(every_env)) : 24;
  const CliRun r =
      vantage("replay b --tum '" + tum.string() + "' --every " + std::to_string(every) +
                  " --json --plot r.png --write-explored r.npy",
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(fs::exists(dir / "r.png"));
  // The lists, read here: frames and poses, the nearest pose of each frame.
  std::vector<std::pair<double, std::string>> frames;
  std::vector<std::pair<double, std::array<double, 7>>> poses;
  {
    std::ifstream d(tum / "depth.txt"), g(tum / "groundtruth.txt");
    for (std::string line; std::getline(d, line);)
      if (!line.empty() && line[0] != '#') {
        std::istringstream w(line);
        double t;
        std::string f;
        w >> t >> f;
        frames.emplace_back(t, f);
      }
    for (std::string line; std::getline(g, line);)
      if (!line.empty() && line[0] != '#') {
        std::istringstream w(line);
        double t;
        std::array<double, 7> p;
        w >> t;
        for (double& x : p) w >> x;
        poses.emplace_back(t, p);
      }
  }
  std::vector<uint8_t> expected;
  int used = 0;
  for (size_t f = 0; f < frames.size(); f += every) {
    size_t best = 0;
    for (size_t i = 1; i < poses.size(); ++i)
      if (std::abs(poses[i].first - frames[f].first) <
          std::abs(poses[best].first - frames[f].first))
        best = i;
    if (std::abs(poses[best].first - frames[f].first) > 0.02) continue;
    const std::vector<uint8_t> seen =
        backProjectedCells(dir / "b", tum / frames[f].second, poses[best].second);
    if (expected.empty()) expected.assign(seen.size(), 0);
    for (size_t i = 0; i < seen.size(); ++i) expected[i] |= seen[i];
    ++used;
  }
  EXPECT_EQ(j["frames_used"].get<int>(), used);
  EXPECT_LE(j["largest_pose_dt_s"].get<double>(), 0.02);
  std::vector<uint8_t> replayed(expected.size(), 0);
  for (const auto& c : j["explored_cells"]) replayed[c.get<size_t>()] = 1;
  const auto [both, either, mine] = agreement(replayed.data(), expected);
  std::cout << "replay: " << j["explored_cells"].size() << " cells over " << used
            << " frames; the test's back-projection " << mine << ", both " << both << " of "
            << either << "\n";
  EXPECT_GT(mine, 1000);
  EXPECT_GE(static_cast<double>(both), 0.98 * static_cast<double>(either));
  const NpyArray mask = readNpy(dir / "r.npy");
  EXPECT_EQ(std::count(mask.as<uint8_t>(), mask.as<uint8_t>() + mask.count(), 1),
            static_cast<int64_t>(j["explored_cells"].size()));
  // A broken sequence: one line naming the file and line.
  fs::create_directories(dir / "bad/depth");
  test::writeText(dir / "bad/depth.txt", "# frames\n1.0 ../escape.png\n");
  test::writeText(dir / "bad/groundtruth.txt", "1.0 0 0 1 0 0 0 1\n");
  expectOneLineError(vantage("replay b --tum bad", dir),
                     "depth.txt:2: the image '../escape.png' must lie inside the sequence folder");
  test::writeText(dir / "bad/depth.txt", "1.0 depth/a.png\n");
  fs::copy_file(tum / frames[0].second, dir / "bad/depth/a.png");
  test::writeText(dir / "bad/groundtruth.txt", "1.0 0 0 1 0 0 0 1\n0.5 0 0 1 0 0 0 1\n");
  expectOneLineError(vantage("replay b --tum bad", dir),
                     "groundtruth.txt:2: timestamps must increase");
  test::writeText(dir / "bad/groundtruth.txt", "1.0 0 0 1 0 0 0 2\n");
  expectOneLineError(vantage("replay b --tum bad", dir), "groundtruth.txt:1: the quaternion");
  test::writeText(dir / "bad/groundtruth.txt", "9.0 0 0 1 0 0 0 1\n");
  expectOneLineError(vantage("replay b --tum bad", dir),
                     "no frame has a ground-truth pose within --max-dt");
  expectOneLineError(vantage("replay b --tum nowhere", dir), "--tum: 'nowhere' does not exist");
  // A quaternion of norm 0, a folder without depth.txt: one line each, and nothing written.
  test::writeText(dir / "bad/groundtruth.txt", "1.0 0 0 1 0 0 0 0\n");
  expectOneLineError(vantage("replay b --tum bad --plot p.png --write-explored m.npy", dir),
                     "groundtruth.txt:1: the quaternion QX,QY,QZ,QW has norm 0.000000, not 1");
  fs::remove(dir / "bad/depth.txt");
  expectOneLineError(vantage("replay b --tum bad --plot p.png --write-explored m.npy", dir),
                     "depth.txt");
  EXPECT_FALSE(fs::exists(dir / "p.png"));
  EXPECT_FALSE(fs::exists(dir / "m.npy"));
}

// replay --models: every frame recognised, each cluster's class and map position recorded;
// --find stops at the first frame that shows the class, the frame the test finds itself in the
// records of a replay without --find.
TEST(Cli, ReplayWithModelsRecognisesAndFindStopsAtTheFirstSighting) {
  if (!VANTAGE_HAVE_PCL) GTEST_SKIP() << "built without PCL (-DVANTAGE_WITH_PCL=OFF): no replay";
  VANTAGE_REQUIRE_SHARED_DATA();
  const fs::path dir = test::scratchDir();
  const std::string tum = (test::sharedData() / "tum_fr1_rpy").string();
  ASSERT_NO_FATAL_FAILURE(bakeFreiburg(dir));
  expectOneLineError(vantage("replay b --tum '" + tum + "' --find mug", dir),
                     "--find mug needs --models");
  expectOneLineError(vantage("replay b --tum '" + tum + "' -k 3", dir), "-k needs --models");
  const CliRun t = vantage("train '" + (test::sourceDir() / "maps/objects.yaml").string() +
                               "' --only wood_cube_7_5cm,beer --azimuths 8 --distances 1.0,1.4 "
                               "--heights 1.0 --test-scenes 2 -q -o models",
                           dir);
  ASSERT_EQ(t.code, 0) << t.err;
  expectOneLineError(vantage("replay b --tum '" + tum + "' --models models --find mug", dir),
                     "unknown class 'mug': the model store models knows cube, water_bottle");
  const CliRun all = vantage("replay b --tum '" + tum + "' --every 40 --models models --json", dir);
  ASSERT_EQ(all.code, 0) << all.err;
  const auto j = nlohmann::json::parse(all.out);
  const Bundle b = Bundle::load(dir / "b");
  const auto& p = b.potential;
  const double x0 = p.origin_x_m, y0 = p.origin_y_m, x1 = x0 + p.width * p.resolution_m,
               y1 = y0 + p.height * p.resolution_m, floor = b.manifest.floor_height_m;
  int64_t first_bottle = -1, detections = 0;
  for (size_t f = 0; f < j["frames"].size(); ++f) {
    const auto& frame = j["frames"][f];
    if (frame.contains("skipped")) continue;
    ASSERT_TRUE(frame.contains("detections")) << f;
    for (const auto& d : frame["detections"]) {
      ++detections;
      // A cluster on a support in the room: within the map's walls, above its floor and below
      // the hand-held camera (about 1.6 m).
      const double x = d["position"][0], y = d["position"][1], z = d["position"][2];
      EXPECT_TRUE(x >= x0 && x <= x1 && y >= y0 && y <= y1 && z > floor && z < 2.0)
          << "frame " << f << ": a cluster at (" << x << ", " << y << ", " << z << ")";
      if (first_bottle < 0 && d["class"] == "water_bottle" && !d["unknown"].get<bool>())
        first_bottle = static_cast<int64_t>(f);
    }
  }
  EXPECT_GT(detections, 10);
  EXPECT_TRUE(j["found"].is_null());
  const CliRun find = vantage(
      "replay b --tum '" + tum + "' --every 40 --models models --find water_bottle --json", dir);
  ASSERT_EQ(find.code, 0) << find.err;
  const auto k = nlohmann::json::parse(find.out);
  if (first_bottle < 0) {
    EXPECT_TRUE(k["found"].is_null());
    EXPECT_EQ(k["frames"].size(), j["frames"].size());
  } else {
    ASSERT_FALSE(k["found"].is_null());
    EXPECT_EQ(k["found"]["frame"].get<int64_t>(), first_bottle);
    EXPECT_EQ(k["frames"].size(), static_cast<size_t>(first_bottle + 1));  // stopped there
    // Its explored cells are a part of the whole replay's.
    std::set<int64_t> whole(j["explored_cells"].begin(), j["explored_cells"].end());
    for (const auto& c : k["explored_cells"]) EXPECT_TRUE(whole.count(c.get<int64_t>()));
  }
}

// A full disk names the output asked for and the reason, not the temporary file beside it.
TEST(Cli, AFullDiskNamesTheOutputAndTheReason) {
  const fs::path dir = test::scratchDir();
  ASSERT_EQ(vantage("map '" + kRoom + "' -o room.bt -q", dir).code, 0);
  const fs::path full = dir / "full";
  fs::create_directories(full);
  if (std::system(
          ("mount -t tmpfs -o size=160k tmpfs '" + full.string() + "' 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << "cannot mount a small tmpfs here (not root, or in a container without it)";
  fs::copy_file(dir / "room.bt", full / "room.bt");
  const CliRun r = vantage("bake room.bt --semantics '" +
                               (test::sourceDir() / "maps/semantics.yaml").string() + "' -o b -q",
                           full);
  const std::vector<std::string> left = filesIn(full);
  std::system(("umount '" + full.string() + "'").c_str());
  expectOneLineError(r, "b/");
  EXPECT_EQ(r.err.find(".tmp-"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is full"), std::string::npos) << r.err;
  EXPECT_EQ(left, (std::vector<std::string>{"room.bt"}));  // nothing half-written stays
}

TEST(Cli, TrainsAStoreRecognisesWithItAndSearchesUntilFound) {
  if (!VANTAGE_HAVE_PCL)
    GTEST_SKIP() << "built without PCL (-DVANTAGE_WITH_PCL=OFF): no recognition";
  const fs::path dir = test::scratchDir();
  const std::string catalog = (test::sourceDir() / "maps/objects.yaml").string();
  // Two primitives of the catalogue (no mesh files needed): a 7.5 cm cube and a bottle-sized
  // cylinder, a few views each, and two test scenes each for K.
  const std::string train = "train '" + catalog +
                            "' --only wood_cube_7_5cm,beer --azimuths 8 --distances 1.0,1.4 "
                            "--heights 1.0,1.3 --test-scenes 2 --accumulate 2 -q -o models";
  const CliRun t = vantage(train, dir);
  ASSERT_EQ(t.code, 0) << t.err;
  for (const char* f : {"manifest.json", "signatures.npy", "labels.npy", "views.npy", "index.flann",
                        "pr_curves.png", "confusion.png", "confusion.md"})
    EXPECT_TRUE(fs::exists(dir / "models" / f)) << f;
  const auto m = nlohmann::json::parse(std::ifstream(dir / "models/manifest.json"));
  EXPECT_EQ(m["classes"], nlohmann::json({"cube", "water_bottle"}));
  EXPECT_EQ(m["signatures"].get<int64_t>(), readNpy(dir / "models/labels.npy").count());
  EXPECT_GE(m["k"].get<int>(), 1);
  EXPECT_EQ(m["files_sha256"]["signatures.npy"], sha256File(dir / "models/signatures.npy"));
  EXPECT_EQ(m["evaluation"]["scenes"], 4);
  EXPECT_GT(m["unknown_distance"].get<double>(), 0);
  const CliRun info = vantage("info models", dir);
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_NE(info.out.find("classes    cube ("), std::string::npos) << info.out;
  // Again: refused without --force; a folder that is not a store is never replaced.
  expectOneLineError(vantage(train, dir), "--force");
  fs::create_directories(dir / "mine");
  test::writeText(dir / "mine/notes.txt", "precious");
  expectOneLineError(vantage("train '" + catalog + "' --only beer -o mine --force", dir), "mine");
  EXPECT_TRUE(fs::exists(dir / "mine/notes.txt"));

  // A frame of the room with the bottle on the table: one cluster, recognised as a water bottle.
  ASSERT_NO_FATAL_FAILURE(mapAndBakeRoom(dir));
  const std::string pose = "--pose 2.3,1.6,2.6";
  ASSERT_EQ(vantage("render '" + kRoom + "' " + pose +
                        " --bundle b -o f.pcd --object beer@1.2,2.0 --noise nguyen2012",
                    dir)
                .code,
            0);
  const std::string rec = "recognize f.pcd " + pose + " --bundle b --models models";
  const CliRun r = vantage(rec, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rj = nlohmann::json::parse(r.out);
  ASSERT_EQ(rj["clusters"].size(), 1u) << r.out;
  EXPECT_EQ(rj["clusters"][0]["class"], "water_bottle") << r.out;
  EXPECT_GE(rj["clusters"][0]["votes"]["water_bottle"].get<int>(), 1);
  EXPECT_NEAR(rj["clusters"][0]["centroid_map_m"][0].get<double>(), 1.2, 0.06);
  EXPECT_EQ(vantage(rec + " --find water_bottle", dir).code, 0);
  EXPECT_EQ(vantage(rec + " --find cube", dir).code, 4);  // searched for, not there
  // Two frames from the pose, merged per pixel.
  ASSERT_EQ(vantage("render '" + kRoom + "' " + pose +
                        " --bundle b -o g.pcd --object beer@1.2,2.0 --noise nguyen2012 --seed 2",
                    dir)
                .code,
            0);
  const CliRun two = vantage("recognize f.pcd g.pcd " + pose + " --bundle b --models models", dir);
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_EQ(nlohmann::json::parse(two.out)["frames"], 2);

  // A search that stops when the bottle is recognised.
  const CliRun s = vantage("sim b --start 2.5,1.5,0 --sensor rendered --world '" + kRoom +
                               "' --find water_bottle --models models --distractors 1 --catalog '" +
                               catalog + "'",
                           dir);
  ASSERT_EQ(s.code, 0) << s.err;
  const auto sj = nlohmann::json::parse(s.out);
  EXPECT_EQ(sj["objects"].size(), 2u);
  EXPECT_EQ(sj["objects"][0]["class"], "water_bottle");
  EXPECT_TRUE(sj["outcome"] == "found" || sj["outcome"] == "false_stop" ||
              sj["outcome"] == "not_found");
  EXPECT_GE(sj["views"].get<int>(), 1);

  // Bad input: one line, non-zero, nothing written.
  const auto before = filesIn(dir);
  expectOneLineError(vantage(rec + " --find teapot", dir), "unknown class 'teapot'");
  expectOneLineError(vantage("train '" + catalog + "' --only teapot -o x", dir),
                     "unknown object 'teapot'");
  expectOneLineError(vantage("train '" + catalog + "' --azimuths 0 -o x", dir), "--azimuths");
  expectOneLineError(vantage("train '" + catalog + "' --distances 9 -o x", dir), "--distances");
  expectOneLineError(vantage("sim b --start 2.5,1.5,0 --find cube", dir), "--sensor rendered");
  expectOneLineError(
      vantage("sim b --start 2.5,1.5,0 --sensor rendered --world '" + kRoom + "' --find cube", dir),
      "--models");
  expectOneLineError(vantage("sim b --start 2.5,1.5,0 --sensor rendered --world '" + kRoom +
                                 "' --find teapot --models models",
                             dir),
                     "unknown class 'teapot'");
  fs::copy(dir / "models", dir / "old", fs::copy_options::recursive);
  nlohmann::json old = m;
  old["vantage_model_store"] = 0;
  std::ofstream(dir / "old/manifest.json") << old.dump();
  expectOneLineError(vantage("recognize f.pcd --models old", dir), "model store format 0");
  fs::remove(dir / "models/index.flann");
  expectOneLineError(vantage("recognize f.pcd --models models", dir), "index.flann is missing");
  fs::remove_all(dir / "old");
  auto after = filesIn(dir);
  EXPECT_EQ(after, before);
}

}  // namespace
}  // namespace vantage

namespace vantage {
namespace {

TEST(Cli, RobotProfilesSetTheCameraAndAreRecorded) {
  const fs::path dir = test::scratchDir();
  ASSERT_EQ(vantage("map '" + kRoom + "' -o room.bt -q --robot turtlebot2_kinect", dir).code, 0);
  const std::string sem = (test::sourceDir() / "maps/semantics.yaml").string();
  const CliRun bake =
      vantage("bake room.bt --semantics '" + sem + "' -o b --robot fetch_head -q", dir);
  ASSERT_EQ(bake.code, 0) << bake.err;
  std::ifstream in(dir / "b/manifest.json");
  const auto m = nlohmann::json::parse(in);
  EXPECT_EQ(m["options"]["robot"], "fetch_head");
  EXPECT_EQ(m["options"]["camera_height_m"], 1.3);
  EXPECT_EQ(m["options"]["tilts_deg"].size(), 3u);
  EXPECT_EQ(m["sizes"]["orientations"], 24);  // 8 yaws × 3 tilts
  EXPECT_EQ(m["options"]["robot_sha256"].get<std::string>().size(), 64u);
  // The room's start pose, from room.bt.json, chose the reachable region.
  EXPECT_EQ(m["options"]["start_positions_m"].size(), 1u);
  EXPECT_NE(m["coverage"]["reachable_region"].get<std::string>().find("1 start pose"),
            std::string::npos);
  std::ifstream rec(dir / "room.bt.json");
  EXPECT_EQ(nlohmann::json::parse(rec)["robot"]["name"], "turtlebot2_kinect");
  // plan --robot: the profile's speeds, recorded in the JSON; a warning when the bundle was
  // baked for another robot.
  const CliRun plan = vantage("plan b --pose 2.5,1.5,0 --robot fetch_head", dir);
  ASSERT_EQ(plan.code, 0) << plan.err;
  EXPECT_EQ(nlohmann::json::parse(plan.out)["robot"]["base"]["linear_speed_mps"], 0.5);
  EXPECT_TRUE(plan.err.empty()) << plan.err;
  const CliRun other = vantage("plan b --pose 2.5,1.5,0 --robot turtlebot2_kinect", dir);
  ASSERT_EQ(other.code, 0);
  EXPECT_NE(other.err.find("baked for robot 'fetch_head'"), std::string::npos) << other.err;
  const CliRun info = vantage("info b", dir);
  EXPECT_NE(info.out.find("robot      fetch_head"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("coverage   ceiling"), std::string::npos) << info.out;
}

TEST(Cli, BadRobotProfilesAreOneLineErrors) {
  const fs::path dir = test::scratchDir();
  ASSERT_EQ(vantage("map '" + kRoom + "' -o room.bt -q", dir).code, 0);
  const std::string bake = "bake room.bt --semantics '" +
                           (test::sourceDir() / "maps/semantics.yaml").string() +
                           "' -o b -q --robot ";
  expectOneLineError(vantage(bake + "nobody", dir), "built in: fetch_head, pan_tilt_kinect");
  test::writeText(dir / "typo.yaml",
                  "vantage_robot: 1\nmount:\n  height_m: 1.0\n  pich_down_deg: 20\nbase:\n  "
                  "radius_m: 0.2\n");
  expectOneLineError(vantage(bake + "typo.yaml", dir),
                     "typo.yaml:4: unknown key 'mount.pich_down_deg'");
  test::writeText(dir / "version.yaml", "vantage_robot: 1.5\nmount: {height_m: 1}\nbase: {}\n");
  expectOneLineError(vantage(bake + "version.yaml", dir), "'vantage_robot: 1'");
  // No camera, or half of one: once the default Kinect was baked without a word.
  test::writeText(dir / "nocamera.yaml",
                  "vantage_robot: 1\nmount: {height_m: 1}\nbase: {linear_speed_mps: 0.3}\n");
  expectOneLineError(vantage(bake + "nocamera.yaml", dir),
                     "nocamera.yaml: the profile has no 'camera:' section");
  test::writeText(dir / "halfcamera.yaml",
                  "vantage_robot: 1\ncamera:\n  width_px: 320\n  height_px: 240\n"
                  "mount: {height_m: 1}\nbase: {}\n");
  expectOneLineError(vantage(bake + "halfcamera.yaml", dir),
                     "halfcamera.yaml:3: camera: has no 'fx_px'");
  const std::string camera =
      "camera: {width_px: 640, height_px: 480, fx_px: 525, fy_px: 525, cx_px: 319.5, "
      "cy_px: 239.5, min_range_m: 0.5, max_range_m: 4}\n";
  test::writeText(dir / "nobase.yaml", "vantage_robot: 1\n" + camera + "mount: {height_m: 1}\n");
  expectOneLineError(vantage(bake + "nobase.yaml", dir), "no 'base:' section");
  // A value out of range is named by the profile's key, at its line (not by the option it sets).
  test::writeText(dir / "slow.yaml", "vantage_robot: 1\n" + camera +
                                         "mount: {height_m: 1}\nbase:\n  linear_speed_mps: 0\n");
  expectOneLineError(vantage(bake + "slow.yaml", dir),
                     "slow.yaml:5: base.linear_speed_mps = 0 must be in (0, 100] m/s");
  test::writeText(dir / "dwell.yaml",
                  "vantage_robot: 1\n" + camera + "mount: {height_m: 1}\nbase: {}\ndwell_s: -2\n");
  expectOneLineError(vantage(bake + "dwell.yaml", dir),
                     "dwell.yaml:5: dwell_s = -2 must be in (0, 3600] s");
  test::writeText(dir / "range.yaml",
                  "vantage_robot: 1\ncamera:\n  min_range_m: 5\n  max_range_m: 4\n"
                  "  width_px: 640\n  height_px: 480\n  fx_px: 525\n  fy_px: 525\n"
                  "  cx_px: 319.5\n  cy_px: 239.5\nmount: {height_m: 1}\nbase: {}\n");
  expectOneLineError(vantage(bake + "range.yaml", dir),
                     "range.yaml:3: camera.min_range_m = 5 must be >= 0 and below max_range_m");
  EXPECT_FALSE(fs::exists(dir / "b"));
}

TEST(Cli, BakeWarnsWhenMostOfTheContainerAreaCanNeverBeSeen) {
  const fs::path dir = test::scratchDir();
  ASSERT_EQ(vantage("map '" + kRoom + "' -o room.bt -q", dir).code, 0);
  const CliRun r =
      vantage("bake room.bt --semantics '" + (test::sourceDir() / "maps/semantics.yaml").string() +
                  "' -o b -q --robot turtlebot2_stock",
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: 100% of the container area can never be seen"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("raise camera_height_m above them"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("coverage ceiling: 0.0%"), std::string::npos) << r.out;
}

TEST(Cli, AnIdealSearchReachesTheCoverageCeiling) {
  const fs::path dir = test::scratchDir();
  ASSERT_EQ(vantage("map '" + kRoom + "' -o room.bt -q", dir).code, 0);
  ASSERT_EQ(vantage("bake room.bt --semantics '" +
                        (test::sourceDir() / "maps/semantics.yaml").string() + "' -o b -q",
                    dir)
                .code,
            0);
  const CliRun r = vantage("sim b --start 2.5,1.5,0", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  // The search ends when no reachable view adds area: exactly the ceiling the bake computed.
  EXPECT_NE(r.out.find("(100% of the "), std::string::npos) << r.out;
}

TEST(Cli, MapsAGazeboWorldWithABrokenModelAndListsWhatItSkipped) {
  const fs::path dir = test::scratchDir();
  fs::create_directories(dir / "worlds");
  test::writeText(
      dir / "worlds/w.world",
      "<sdf version='1.9'><world name='w'>"
      "<include><uri>https://fuel.gazebosim.org/1.0/OpenRobotics/models/Ground "
      "Plane</uri></include>"
      "<model name='floor'><link name='l'><visual name='v'><geometry><box><size>4 3 "
      "0.1</size></box></geometry></visual></link><pose>2 1.5 -0.05 0 0 0</pose></model>"
      "<model name='table'><pose>2 1.5 0.7 0 0 0</pose><link name='l'><visual "
      "name='v'><geometry><box><size>1 0.6 0.05</size></box></geometry></visual>"
      "</link></model>"
      "<include><uri>model://missing_chair</uri><pose>1 1 0 0 0 0</pose></include>"
      "</world></sdf>");
  const CliRun r = vantage("map worlds/w.world -o w.bt -q --seed-pose 1,2.5", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream rec(dir / "w.bt.json");
  const auto j = nlohmann::json::parse(rec);
  ASSERT_EQ(j["world"]["skipped"].size(), 1u);
  EXPECT_EQ(j["world"]["skipped"][0]["name"], "model://missing_chair");
  EXPECT_EQ(j["world"]["start_poses"]["seed_pose_1"][0], 1.0);  // the bake starts there
  const CliRun strict = vantage("map worlds/w.world -o s.bt -q --strict --seed-pose 1,2.5", dir);
  expectOneLineError(strict, "--strict");
  EXPECT_FALSE(fs::exists(dir / "s.bt"));
  expectOneLineError(vantage("map worlds/w.world -o b.bt -q --bounds 1,2,3", dir),
                     "XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX");
}

// Issue 14, classes 6, 7 and 9: --force replaces only a file of the output's own kind (a map
// over a map, never over a user's notes), and a disk that fills (here: RLIMIT_FSIZE 0, so every
// write to a regular file fails as on a full disk) fails the command and leaves nothing behind.
TEST(Cli, ForceReplacesOnlyFilesOfItsOwnKindAndAFullDiskLeavesNothing) {
  const fs::path dir = test::scratchDir();
  ASSERT_NO_FATAL_FAILURE(mapAndBakeRoom(dir));
  test::writeText(dir / "notes.bt", "my notes\n");
  test::writeText(dir / "j.bt.json", "{\"mine\": 1}\n");
  test::writeText(dir / "essay.txt", "an essay\n");
  test::writeText(dir / "essay.png", "an essay named .png\n");
  const auto kept = [&] {
    return sha256File(dir / "notes.bt") + sha256File(dir / "j.bt.json") +
           sha256File(dir / "essay.txt") + sha256File(dir / "essay.png");
  };
  const std::string before = kept();
  expectOneLineError(vantage("map '" + kRoom + "' -o notes.bt -q --force", dir),
                     "notes.bt: exists and is not an OctoMap file, so it is not replaced");
  expectOneLineError(vantage("map '" + kRoom + "' -o j.bt -q --force", dir),
                     "j.bt.json: exists and is not a record vantage wrote");
  EXPECT_FALSE(fs::exists(dir / "j.bt"));
  expectOneLineError(vantage("sim b --start 2.5,1.5,0 --plot essay.png --force", dir),
                     "is not a PNG image");
  // What is written is what the name says (issue 34): a PNG is not named .jpg or .txt.
  expectOneLineError(vantage("sim b --start 2.5,1.5,0 --plot essay.txt --force", dir),
                     "essay.txt: a PNG image is written here; name it with .png");
  expectOneLineError(vantage("sim b --start 2.5,1.5,0 --plot p.jpg", dir), "name it with .png");
  EXPECT_FALSE(fs::exists(dir / "p.jpg"));
  expectOneLineError(vantage("plan b --pose 2.5,1.5,0 --write-explored essay.txt --force", dir),
                     "is not an explored mask vantage wrote");
  if (VANTAGE_HAVE_PCL) {
    expectOneLineError(
        vantage("render '" + kRoom + "' --pose 2.5,1.5,0 -o f.pcd --depth-png essay.png --force",
                dir),
        "is not a PNG image");
    EXPECT_FALSE(fs::exists(dir / "f.pcd"));
    expectOneLineError(vantage("render '" + kRoom + "' --pose 2.5,1.5,0 -o f.txt", dir),
                       "f.txt: a PCD point cloud is written here; name it with .pcd");
    EXPECT_FALSE(fs::exists(dir / "f.txt"));
  }
  // A folder that is not a bundle is never replaced by a bake, nor a file by a bundle.
  fs::create_directory(dir / "photos");
  test::writeText(dir / "photos/cat.jpg", "a cat");
  expectOneLineError(
      vantage("bake room.bt --semantics '" + kSemantics + "' -o photos -q --force", dir),
      "exists and is not one of vantage's outputs, so it is not replaced");
  expectOneLineError(
      vantage("bake room.bt --semantics '" + kSemantics + "' -o essay.txt -q --force", dir),
      "exists and is not a folder");
  EXPECT_EQ(filesIn(dir / "photos"), std::vector<std::string>{"cat.jpg"});
  EXPECT_EQ(kept(), before);
  // Over one of its own kind, --force replaces.
  EXPECT_EQ(vantage("map '" + kRoom + "' -o room.bt -q --force", dir).code, 0);
  EXPECT_EQ(vantage("sim b --start 2.5,1.5,0 --plot p.png", dir).code, 0);
  EXPECT_EQ(vantage("sim b --start 2.5,1.5,0 --plot p.png --force", dir).code, 0);

  // A full disk: the write fails, the command says so, and no file (or temporary) is left.
  const auto on_full_disk = [&](const std::string& args) {
    // stderr through the pipe: under the limit, vantage could not write it to a file either.
    CliRun r = shell("cd '" + dir.string() + "' && sh -c \"trap '' XFSZ; ulimit -f 0; exec '" +
                     VANTAGE_BINARY + "' " + args + "\" 2>&1 >/dev/null");
    r.err = r.out;
    return r;
  };
  const auto files = filesIn(dir);
  expectOneLineError(on_full_disk("plan b --pose 2.5,1.5,0 --write-explored m.npy"),
                     "could not be written (disk full or read-only?)");
  // (A sanitizer build's OctoMap may print its own "Writing N nodes" line first.)
  const CliRun map_full = on_full_disk("map '" + kRoom + "' -o full.bt -q");
  EXPECT_NE(map_full.code, 0);
  EXPECT_NE(map_full.err.find("vantage: error: full.bt"), std::string::npos) << map_full.err;
  expectOneLineError(on_full_disk("sim b --start 2.5,1.5,0 --plot full.png"), "full.png");
  EXPECT_EQ(filesIn(dir), files);
}

// vantage sim runs one SearchSession: its views are the session's, driven here view by view
// with the ideal sensor, for each policy.
TEST(Cli, SimIsOneSearchSession) {
  const fs::path dir = test::scratchDir();
  ASSERT_NO_FATAL_FAILURE(mapAndBakeRoom(dir));
  const Bundle b = Bundle::load(dir / "b");
  for (const char* policy : {"viewpoint_time", "viewpoint_only", "frontier", "frontier_clusters"}) {
    const CliRun r = vantage(std::string("sim b --start 2.5,1.5,0 --json --policy ") + policy, dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    SessionOptions o;
    o.policy = parsePolicy(policy);
    SearchSession session(b, o);
    Pose2 pose{2.5, 1.5, 0};
    double t = 0;
    std::vector<int64_t> views;
    for (Plan p = session.next(pose); !p.done(); p = session.next(pose)) {
      views.push_back(p.decision.viewpoint);
      t += p.decision.time_s;
      pose = p.view;
      session.taken(p.decision.viewpoint);
    }
    std::vector<int64_t> theirs;
    for (const auto& step : j["steps"]) theirs.push_back(step["viewpoint"].get<int64_t>());
    EXPECT_EQ(theirs, views) << policy;
    EXPECT_GE(views.size(), 1u);
    EXPECT_EQ(j["time_s"].get<double>(), t);
    EXPECT_NEAR(j["coverage"].get<double>(), session.coverage(), 1e-12);
    EXPECT_EQ(j["end_reason"], noneReasonText(session.next(pose).decision.why_none)) << r.out;
  }
}

// The refusals the library makes (blacklist, region, tilt, robot profile) in the command line's
// spelling; Python and the ROS node give the same words in theirs (their own tests).
TEST(Cli, RefusesABadBlacklistRegionTiltOrRobotAsTheLibraryDoes) {
  const fs::path dir = test::scratchDir();
  ASSERT_NO_FATAL_FAILURE(mapAndBakeRoom(dir));
  const std::string plan = "plan b --pose 2.5,1.5,0 ";
  expectOneLineError(vantage(plan + "--blacklist 99999", dir),
                     "--blacklist 99999: not a viewpoint of b (0 to ");
  expectOneLineError(vantage(plan + "--region '1,1;2,2'", dir),
                     "--region: 2 corners; at least 3 are needed");
  expectOneLineError(vantage(plan + "--camera-tilt 95", dir),
                     "--camera-tilt 95.000000: must be in [-90, 90] degrees");
  expectOneLineError(vantage(plan + "--robot no_such_robot", dir), "no_such_robot");
}

// Issue 14, classes 4, 8 and 9: numbers outside what they can mean, malformed lists, control
// bytes in arguments and files, FIFOs where files belong, and profiles with infinite values are
// one line each — never a signal, a hang, a silent acceptance or the terminal's escape codes.
TEST(Cli, OutOfRangeNumbersMalformedArgumentsAndSpecialFilesAreOneLine) {
  const fs::path dir = test::scratchDir();
  ASSERT_NO_FATAL_FAILURE(mapAndBakeRoom(dir));
  const auto files = filesIn(dir);
  const std::string plan = "plan b --pose 2.5,1.5,0 ";
  expectOneLineError(
      vantage("bake room.bt --semantics '" + kSemantics + "' -o x -q --viewpoint-stride 1e300",
              dir),
      "viewpoint_stride_m must be in (0, 100] m");
  std::string heights;
  for (int i = 0; i < 17; ++i) heights += " 1.0";
  expectOneLineError(vantage("map '" + kRoom + "' -o y.bt -q --sensor-heights" + heights, dir),
                     "1 to 16 heights");
  expectOneLineError(vantage("plan b --pose 2.5,1.5,1e300", dir), "YAW must be in radians");
  expectOneLineError(vantage("plan b --pose 1,1,0,", dir), "X,Y,YAW");
  expectOneLineError(vantage(plan + "--region '0,0;4,0;4,3;'", dir), "X,Y;X,Y;X,Y");
  expectOneLineError(vantage(plan + "--blacklist -1", dir), "--blacklist -1: not a viewpoint");
  const CliRun seed = vantage("sim b --start 2.5,1.5,0 --seed -1", dir);
  EXPECT_EQ(seed.code, 2);
  expectOneLineError(seed, "--seed");
  // Control bytes in an argument come back as '?', never as escape codes.
  const CliRun ctrl =
      vantage("map '" + kRoom + "' -o z.bt -q --insertion \"$(printf '\\033[31mx\\a')\"", dir);
  expectOneLineError(ctrl, "?[31mx? not in");
  EXPECT_EQ(ctrl.err.find('\033'), std::string::npos) << ctrl.err;
  // Robot profiles with values no robot has.
  std::ifstream base_in(test::sourceDir() / "maps/robots/turtlebot2_kinect.yaml");
  const std::string base((std::istreambuf_iterator<char>(base_in)), {});
  const auto profile = [&](const std::string& name, const std::string& from,
                           const std::string& to) {
    std::string text = base;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    test::writeText(dir / name, text);
    return name;
  };
  expectOneLineError(
      vantage(plan + "--robot " + profile("r1.yaml", "dwell_s: 1.0", "dwell_s: .inf"), dir),
      "r1.yaml:32: dwell_s = inf must be in (0, 3600] s");
  expectOneLineError(
      vantage(plan + "--robot " + profile("r2.yaml", "width_px: 640", "width_px: 2000000000"), dir),
      "camera.width_px = 2e+09 must be 1 to 16384 px");
  expectOneLineError(
      vantage(plan + "--robot " + profile("r3.yaml", "max_range_m: 4.0", "max_range_m: 1e300"),
              dir),
      "camera.max_range_m = 1e+300 must be in (0, 1000) m");
  expectOneLineError(
      vantage(plan + "--robot " + profile("r4.yaml", "tilts_deg: [0.0]", "tilts_deg: [.nan]"), dir),
      "mount.tilts_deg = nan takes the pitch (pitch_down_deg + tilt) outside");
  // FIFOs where a map or a mesh belongs are refused, not read forever.
  ASSERT_EQ(::mkfifo((dir / "fifo.bt").c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo((dir / "fifo.obj").c_str(), 0600), 0);
  expectOneLineError(vantage(plan + "--map fifo.bt", dir), "not a regular file");
  test::writeText(
      dir / "fifo_mesh.yaml",
      "vantage_world: 1\nname: t\nobjects:\n  - {class: table, mesh: {path: fifo.obj}}\n");
  expectOneLineError(vantage("map fifo_mesh.yaml -o w.bt -q", dir), "not a regular file");
  // A folder where the semantics file belongs.
  fs::create_directory(dir / "sem_dir");
  expectOneLineError(vantage("bake room.bt --semantics sem_dir -o x -q", dir),
                     "is a folder, not a file");
  // Maps: control bytes in the tree type, data after a header of size 0.
  test::writeText(dir / "ctrl.bt",
                  "# Octomap OcTree binary file\nid \033[31mEvil\a\nsize 0\nres 0.05\ndata\n");
  const CliRun id = vantage("info ctrl.bt", dir);
  expectOneLineError(id, "is not a class name");
  EXPECT_EQ(id.err.find('\033'), std::string::npos) << id.err;
  test::writeText(
      dir / "size0.bt",
      "# Octomap OcTree binary file\nid OcTree\nsize 0\nres 0.05\ndata\n\x55\x55\x55\x55");
  expectOneLineError(vantage("info size0.bt", dir), "goes on after the header's 0 nodes");
  // A class of the semantics without one of its ranges gets no default.
  test::writeText(dir / "sem.yaml",
                  "vantage_semantics: 1\ncontainers:\n  counter: {height_m: [0.8, 1.0]}\n");
  expectOneLineError(vantage("bake room.bt --semantics sem.yaml -o x -q", dir),
                     "container class 'counter' needs 'area_m2: [min, max]'");
  test::writeText(dir / "sem.yaml",
                  "vantage_semantics: 1\ncontainers:\n  table: {height_m: [0.6, 0.9], area_m2: "
                  "[0.1, 9]}\nhand_containers:\n  - {name: h, class: table, polygon: [[1, 1], "
                  "[2, 1], [2, 2]]}\n");
  expectOneLineError(vantage("bake room.bt --semantics sem.yaml -o x -q", dir),
                     "a hand container needs 'height_m'");
  test::writeText(dir / "sem.yaml",
                  "vantage_semantics: 1\nclearance_m: .inf\ncontainers:\n  table: {height_m: "
                  "[0.6, 0.9], area_m2: [0.1, 9]}\n");
  expectOneLineError(vantage("bake room.bt --semantics sem.yaml -o x -q", dir),
                     "clearance_m must be in (0, 3] m");
  expectOneLineError(
      vantage("bake room.bt --semantics '" + kSemantics + "' -o x -q --start 100,100", dir),
      "start position (100, 100) lies off the map");
  for (const char* f : {"r1.yaml", "r2.yaml", "r3.yaml", "r4.yaml", "fifo.bt", "fifo.obj",
                        "fifo_mesh.yaml", "sem_dir", "ctrl.bt", "size0.bt", "sem.yaml"})
    fs::remove(dir / f);
  EXPECT_EQ(filesIn(dir), files);  // nothing written, nothing half-written
}

// Issue 14, class 7: a map's record holds the map's hash, so a record left beside another map
// (a kill between the two renames, or a copy by hand) is never read as that map's.
TEST(Cli, AMapsRecordIsUsedOnlyForTheMapItDescribes) {
  const fs::path dir = test::scratchDir();
  ASSERT_EQ(vantage("map '" + kRoom + "' -o room.bt -q", dir).code, 0);
  ASSERT_EQ(vantage("map '" + kRoom + "' -o other.bt -q --resolution 0.1", dir).code, 0);
  const CliRun ok = vantage("info room.bt", dir);
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(ok.err.find("warning"), std::string::npos) << ok.err;
  fs::copy_file(dir / "other.bt", dir / "room.bt", fs::copy_options::overwrite_existing);
  const CliRun swapped = vantage("info room.bt --json", dir);
  ASSERT_EQ(swapped.code, 0) << swapped.err;
  EXPECT_NE(swapped.err.find("room.bt.json describes another map than room.bt"), std::string::npos)
      << swapped.err;
  EXPECT_EQ(nlohmann::json::parse(swapped.out)["resolution_m"], 0.1);  // the map, not the record
}

}  // namespace
}  // namespace vantage
