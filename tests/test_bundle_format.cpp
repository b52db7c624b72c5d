// The bundle format module and the atomic writes every output goes through: a manifest written
// and read back field by field, and what a reader refuses (each with its fix); outputs that
// appear whole or not at all and never replace a folder that is not ours.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.h"
#include "vantage/core/atomic_write.h"
#include "vantage/core/bundle_format.h"
#include "vantage/core/error.h"
#include "vantage/core/hash.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;

bundle::Manifest sampleManifest() {
  bundle::Manifest m;
  m.provenance = {"0.1.0",
                  {"vantage", "bake", "m.bt"},
                  "2026-12-15T10:00:00Z",
                  {"m.bt", std::string(64, 'a')},
                  "OcTree",
                  {"s.yaml", std::string(64, 'b')}};
  m.map_resolution_m = 0.05;
  m.map_grid_origin_m = {-1.0, -2.0, -0.05};
  m.map_grid_size = {200, 100, 60};
  m.options_json = R"({"backend":"embree","object":"coffee_mug","yaws":8,
      "camera":{"width_px":640,"height_px":480,"fx_px":525.0,"fy_px":525.0,"cx_px":319.5,
                "cy_px":239.5,"min_range_m":0.5,"max_range_m":4.0},
      "camera_height_m":1.1,"camera_pitch_down_deg":25.0,"tilts_deg":[0.0,-10.0]})";
  m.sizes = {
      10, 8, 80, 500, 3, 1234, 1.25, {20, 10, 0.1, -1.0, -2.0}, {200, 100, 0.05, -1.0, -2.0}};
  m.timings_s = {{"containers", 0.5}, {"visibility", 1.5}};
  m.floor_height_m = 0.2;
  m.visibility = {"embree", "cpu", 0, 4000, 4200, 1.5};
  m.heatmaps = {"heatmap_fused.png"};
  return m;
}

fs::path writeBundleDir(const bundle::Manifest& m) {
  const fs::path dir = test::scratchDir() / "b";
  fs::create_directories(dir);
  std::ofstream(dir / bundle::files::kManifest) << bundle::toJson(m);
  return dir;
}

TEST(BundleFormat, ManifestRoundTripsEveryField) {
  bundle::Manifest m = sampleManifest();
  const fs::path dir = writeBundleDir(m);
  const bundle::Manifest r = bundle::readManifest(dir);
  EXPECT_EQ(r.provenance.map.sha256, m.provenance.map.sha256);
  EXPECT_EQ(r.provenance.semantics.path, "s.yaml");
  EXPECT_EQ(r.provenance.command, m.provenance.command);
  EXPECT_EQ(r.provenance.map_tree_type, "OcTree");
  EXPECT_DOUBLE_EQ(r.map_resolution_m, 0.05);
  EXPECT_EQ(r.map_grid_size, m.map_grid_size);
  EXPECT_EQ(r.map_grid_origin_m, m.map_grid_origin_m);
  EXPECT_EQ(r.object, "coffee_mug");
  EXPECT_EQ(r.sizes.viewpoints, 80);
  EXPECT_EQ(r.sizes.viewpoint_grid.width, 20);
  EXPECT_DOUBLE_EQ(r.sizes.viewpoint_grid.cell_m, 0.1);
  EXPECT_DOUBLE_EQ(r.sizes.potential_map.origin_y_m, -2.0);
  EXPECT_EQ(r.timings_s, m.timings_s);
  EXPECT_DOUBLE_EQ(r.floor_height_m, 0.2);
  EXPECT_EQ(r.visibility.rays, 4000);
  EXPECT_EQ(r.heatmaps, m.heatmaps);
  // The camera the bake assumed, for the runtime's observation.
  EXPECT_EQ(r.camera.camera.width_px, 640);
  EXPECT_DOUBLE_EQ(r.camera.camera.max_range_m, 4.0);
  EXPECT_DOUBLE_EQ(r.camera.height_m, 1.1);
  EXPECT_DOUBLE_EQ(r.camera.pitch_down_deg, 25.0);
  EXPECT_EQ(r.camera.tilts_deg, (std::vector<double>{0.0, -10.0}));
  EXPECT_DOUBLE_EQ(r.camera.floor_height_m, 0.2);
  EXPECT_TRUE(bundle::isBundle(dir));
  // The options record keeps what the writer put in it.
  EXPECT_EQ(nlohmann::json::parse(r.options_json)["yaws"], 8);
}

TEST(BundleFormat, HeatmapNamesAsThePaperFigures) {
  EXPECT_EQ(bundle::files::heatmap(3, 135, false, 0), "heatmap_o03_yaw135.png");
  EXPECT_EQ(bundle::files::heatmap(0, 0, true, -10), "heatmap_o00_yaw000_tilt-10.png");
}

/// The message of readManifest on `dir`, or "" when it reads.
std::string refusal(const fs::path& dir) {
  try {
    bundle::readManifest(dir);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(BundleFormat, RefusesWhatItCannotReadWithTheFix) {
  const fs::path dir = writeBundleDir(sampleManifest());
  auto edit = [&](auto&& change) {
    nlohmann::json j = nlohmann::json::parse(std::ifstream(dir / "manifest.json"));
    change(j);
    std::ofstream(dir / "manifest.json") << j.dump();
  };
  edit([](nlohmann::json& j) { j["sizes"].erase("viewpoint_grid"); });

  EXPECT_NE(refusal(dir).find("'sizes.viewpoint_grid.width' is missing"), std::string::npos)
      << refusal(dir);
  EXPECT_NE(refusal(dir).find("re-run vantage bake"), std::string::npos);

  fs::remove(dir / "manifest.json");
  std::ofstream(dir / "manifest.json") << bundle::toJson(sampleManifest());
  edit([](nlohmann::json& j) { j["sizes"]["positions"] = "ten"; });
  EXPECT_NE(refusal(dir).find("'sizes.positions' has the wrong type"), std::string::npos);

  std::ofstream(dir / "manifest.json") << bundle::toJson(sampleManifest());
  edit([](nlohmann::json& j) { j["format_version"] = bundle::kFormatVersion + 1; });
  EXPECT_NE(refusal(dir).find("re-run vantage bake with this version"), std::string::npos);

  std::ofstream(dir / "manifest.json") << bundle::toJson(sampleManifest());
  edit([](nlohmann::json& j) { j["files_sha256"]["../../etc/passwd"] = std::string(64, '0'); });
  EXPECT_NE(refusal(dir).find("outside the bundle"), std::string::npos);

  std::ofstream(dir / "manifest.json") << "{ not json";
  EXPECT_NE(refusal(dir).find("not a vantage bundle manifest"), std::string::npos);
  EXPECT_FALSE(bundle::isBundle(dir));
  EXPECT_NE(refusal(dir / "nowhere").find("does not exist"), std::string::npos);
}

TEST(BundleFormat, DamagedFilesAreNamed) {
  bundle::Manifest m = sampleManifest();
  const fs::path dir = writeBundleDir(m);
  test::writeText(dir / "a.npy", "data");
  test::writeText(dir / "b.npy", "data");
  m.files_sha256 = {{"a.npy", sha256File(dir / "a.npy")},
                    {"b.npy", sha256File(dir / "b.npy")},
                    {"c.npy", sha256Hex("gone")}};
  test::writeText(dir / "b.npy", "changed");
  const auto damaged = bundle::damagedFiles(dir, m);
  const auto named = [&](const std::string& what) {
    return std::find(damaged.begin(), damaged.end(), what) != damaged.end();
  };
  EXPECT_TRUE(named("b.npy was modified"));
  EXPECT_TRUE(named("c.npy is missing"));
  // A manifest that leaves out a file every bundle has covers less than the bundle: each such
  // file is named (issue 14: a manifest with an empty hash list read as "all 0 files match").
  for (const char* f : {"viewpoints.npy", "targets.npy", "visibility_rows.npy", "strength.npy",
                        "containers.json", "potential.pgm"})
    EXPECT_TRUE(named(std::string(f) + " has no hash in manifest.json")) << f;
  m.files_sha256.clear();
  EXPECT_GE(bundle::damagedFiles(dir, m).size(), 12u);
}

TEST(AtomicWrite, FailedWriteLeavesNothingAndKeepsTheOld) {
  const fs::path dir = test::scratchDir();
  const fs::path target = dir / "out.txt";
  test::writeText(target, "old");
  EXPECT_THROW(writeAtomically(
                   target,
                   [](const fs::path& tmp) {
                     test::writeText(tmp, "half");
                     throw Error("disk full");
                   },
                   true),
               Error);
  std::ifstream in(target);
  std::string text;
  in >> text;
  EXPECT_EQ(text, "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  // Without overwrite an existing output is refused, naming the option that would allow it.
  try {
    writeAtomically(
        target, [](const fs::path& tmp) { test::writeText(tmp, "new"); }, false);
    FAIL() << "an existing output was replaced without overwrite";
  } catch (const Error& e) {
    EXPECT_EQ(e.options(), std::vector<std::string>{"overwrite"});
  }
}

TEST(AtomicWrite, FoldersAreReplacedOnlyWhenOurs) {
  const fs::path dir = test::scratchDir();
  const fs::path target = dir / "bundle";
  fs::create_directories(target);
  test::writeText(target / "thesis.tex", "a user's file");
  auto write = [](const fs::path& tmp) { test::writeText(tmp / "manifest.json", "{}"); };
  auto never = [](const fs::path&) { return false; };
  AtomicOutputs refused(true);
  EXPECT_THROW(refused.folder(target, write, never), Error);
  EXPECT_TRUE(fs::exists(target / "thesis.tex"));
  {
    AtomicOutputs out(true);
    out.folder(target, write, [](const fs::path& p) { return fs::exists(p / "thesis.tex"); });
    out.commit();
  }
  EXPECT_TRUE(fs::exists(target / "manifest.json"));
  EXPECT_FALSE(fs::exists(target / "thesis.tex"));
  // Staged but not committed: nothing appears, no temporary stays behind.
  {
    AtomicOutputs abandoned(false);
    abandoned.file(dir / "never.txt", [](const fs::path& tmp) { test::writeText(tmp, "x"); });
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

}  // namespace
}  // namespace vantage
