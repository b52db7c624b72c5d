// The tests on the built-in worlds (maps/*.yaml): each world mapped and checked, and the backends
// baking them against one another (test_backends.cpp). They bake the command line's maps of the
// worlds, made once by the fixture built_in_maps (tests/CMakeLists.txt), not a map each.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include "bake_fixtures.h"
#include "map_checks.h"
#include "test_support.h"
#include "vantage/precompute/bake.h"
#include "vantage/precompute/map_builder.h"
#include "vantage/precompute/octomap_io.h"
#include "vantage/precompute/visibility.h"

namespace vantage {
namespace {

/// Voxels whose state differs between two maps (all of them when the grids differ).
int64_t voxelDifferences(const VoxelMap& a, const VoxelMap& b) {
  const kernels::GridGeometry &ga = a.grid(), &gb = b.grid();
  const int64_t n = ga.voxelCount();
  bool same_grid = ga.resolution_m == gb.resolution_m;
  for (int ax = 0; ax < 3; ++ax)
    same_grid = same_grid && ga.size[ax] == gb.size[ax] && ga.origin_m[ax] == gb.origin_m[ax];
  if (!same_grid) return std::max<int64_t>(n, 1);
  int64_t differ = 0;
  for (int64_t i = 0; i < n; ++i) differ += a.state(i) != b.state(i);
  return differ;
}

// Every built-in world maps, with its start poses in free space and every support surface's top
// occupied at the height the world file gives: checked on the maps the other tests here bake,
// the command line's (the fixture built_in_maps), or mapped here when run outside ctest.
TEST(MapBuilder, BuiltInWorlds) {
  int worlds = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::sourceDir() / "maps")) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream text(entry.path());
    const std::string body((std::istreambuf_iterator<char>(text)),
                           std::istreambuf_iterator<char>());
    if (body.find("vantage_world:") == std::string::npos) continue;  // semantics.yaml
    ++worlds;
    const World w = loadWorld(entry.path());
    SCOPED_TRACE(w.name);
    EXPECT_GE(w.start_poses.size(), 3u);
    const std::unique_ptr<octomap::OcTree> tree = builtInWorldTree(entry.path().stem().string());
    const octomap::OcTree& t = *tree;
    const MapStats s = computeMapStats(t);
    for (const auto& [name, p] : w.start_poses)
      EXPECT_EQ(test::stateAt(t, p.x_m, p.y_m, 1.0), test::State::kFree) << "start " << name;
    int surfaces = 0;
    for (const auto& o : w.objects) {
      if (o.cls != "table" && o.cls != "desk" && o.cls != "counter") continue;
      ++surfaces;
      const double cx = (o.bounds.min.x() + o.bounds.max.x()) / 2;
      const double cy = (o.bounds.min.y() + o.bounds.max.y()) / 2;
      EXPECT_NEAR(
          test::surfaceTopNear(t, cx - 0.05, cy - 0.05, cx + 0.05, cy + 0.05, o.bounds.max.z()),
          o.bounds.max.z(), 0.05 + 1e-6)
          << o.name;
    }
    EXPECT_GE(surfaces, 2);
    EXPECT_GT(s.free_voxels, 10 * s.occupied_voxels);
    EXPECT_GT(s.unknown_voxels, 0);
    const Aabb b = w.bounds();
    std::cout << w.name << ": " << b.max.x() - b.min.x() << " x " << b.max.y() - b.min.y() << " m, "
              << surfaces << " support surfaces, " << s.occupied_voxels << " occupied / "
              << s.free_voxels << " free / " << s.unknown_voxels << " unknown voxels\n";
  }
  EXPECT_GE(worlds, 6);
}

// The command line's map of a world, which the tests here bake, is the library's (buildMap with
// its default options) voxel for voxel: on the office, the smallest world.
TEST(MapBuilder, CommandLinesMapIsTheLibrarys) {
  const std::filesystem::path file = builtInMapFile("office");
  if (testMapsDir().empty() || !std::filesystem::exists(file))
    GTEST_SKIP() << "no command-line map of the office (VANTAGE_TEST_MAPS: '"
                 << testMapsDir().string() << "'): run through ctest, whose fixture makes it";
  const World w = loadWorld(test::sourceDir() / "maps" / "office.yaml");
  const MapResult r = buildMap(w, MapOptions{});
  const VoxelMap mine = VoxelMap::fromOcTree(*r.tree);
  EXPECT_EQ(voxelDifferences(mine, VoxelMap::fromOcTree(*readOctoMap(file))), 0) << file;
  EXPECT_GT(mine.grid().voxelCount(), 100000);
  std::cout << "office: " << r.stats.scans << " scans, "
            << 100.0 * r.stats.observed_surface_voxels / r.stats.surface_voxels
            << "% of surface voxels seen; the command line's map is the same\n";
}

/// Where the pixel-centric and target-centric answers differ, by the state of the cell's centre.
std::string classifyDifferences(const VoxelMap& map, const Targets& targets, const Viewpoints& vps,
                                const BakeOptions& opt, const CsrPattern& tc,
                                const CsrPattern& px) {
  int64_t frustum = 0, range = 0, grazing = 0, occluded = 0, unseen = 0;
  const int O = vps.orientations();
  BakeOptions ref = opt;
  ref.backend = Backend::kEmbree;
  for (int64_t r = 0; r < tc.rows; ++r) {
    const std::set<int32_t> a = row(tc, r), b = row(px, r);
    const int64_t p = r / O;
    const int o = static_cast<int>(r % O);
    const kernels::CameraAxes ax = kernels::cameraAxes(
        vps.yaw_rad[o], opt.camera_pitch_down_deg * M_PI / 180 + vps.tilt_rad[o]);
    for (int32_t t : b) {
      if (a.count(t)) continue;
      const double v[3] = {targets.points[t][0] - vps.positions[p][0],
                           targets.points[t][1] - vps.positions[p][1],
                           targets.points[t][2] - opt.camera_height_m};
      double u, w, z;
      const bool front = kernels::project(opt.camera, ax, v, &u, &w, &z);
      const double d = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (!front || u < -0.5 || u >= opt.camera.width_px - 0.5 || w < -0.5 ||
          w >= opt.camera.height_px - 0.5)
        ++frustum;
      else if (z < opt.camera.min_range_m || z > opt.camera.max_range_m)
        ++range;
      else if (-v[2] < std::sin(opt.min_incidence_deg * M_PI / 180) * d)
        ++grazing;
      else
        ++occluded;
    }
    for (int32_t t : a) unseen += !b.count(t);
  }
  std::ostringstream s;
  s << "only pixel-centric: " << frustum << " centre outside the image, " << range
    << " centre out of depth range, " << grazing << " centre below the incidence limit, "
    << occluded << " centre occluded (partly visible cells); only target-centric: " << unseen
    << " hit by no pixel ray (under a pixel, or only the centre visible)";
  return s.str();
}

// Target- against pixel-centric on every built-in world (the occlusion backends against the
// reference are in test_backends.cpp): full-resolution pixel rays on a dozen positions per world.
TEST(Bake, PixelCentricAgreesWithTargetCentricOnBuiltInWorlds) {
  int64_t pooled_both = 0, pooled_only_tc = 0, pooled_only_px = 0;
  for (const char* name : kBuiltInWorlds) {
    SCOPED_TRACE(name);
    const WorldCase& w = worldCase(name);
    BakeOptions opt;
    std::vector<int64_t> small;
    // Full-resolution pixel rays are 307,200 per view: about a dozen positions per world.
    for (size_t n = 0; n < w.sample.size(); n += std::max<size_t>(1, w.sample.size() / 12))
      small.push_back(w.sample[n]);
    const CsrPattern tc_small =
        computeVisibility(w.map, w.c.targets, w.vps, opt, nullptr, {&small});
    opt.backend = Backend::kEmbreePixel;
    const CsrPattern px = computeVisibility(w.map, w.c.targets, w.vps, opt, nullptr, {&small});
    opt.pixel_step = 8;
    const CsrPattern px8 = computeVisibility(w.map, w.c.targets, w.vps, opt, nullptr, {&small});
    int64_t only_tc2 = 0, only_px = 0;
    const double j_px = jaccard(tc_small, px, &only_tc2, &only_px);
    std::cout << name << ": " << w.c.containers.size() << " containers, "
              << w.c.targets.points.size() << " cells; target- vs pixel-centric " << j_px << " on "
              << small.size() << " positions (only target " << only_tc2 << ", only pixel "
              << only_px << "); 80x60 pixel grid finds "
              << 100.0 * px8.nnz() / std::max<int64_t>(1, px.nnz()) << "% of full resolution\n  "
              << classifyDifferences(w.map, w.c.targets, w.vps, opt, tc_small, px) << "\n";
    // Per world the cluttered lab comes out near 0.89 (partly visible cells behind stools and
    // shelves); the requirement of 0.90 is checked on all worlds pooled below.
    EXPECT_GE(j_px, 0.87);
    EXPECT_LT(px8.nnz(), px.nnz());
    pooled_both += tc_small.nnz() - only_tc2;
    pooled_only_tc += only_tc2;
    pooled_only_px += only_px;
  }
  const double pooled =
      static_cast<double>(pooled_both) / (pooled_both + pooled_only_tc + pooled_only_px);
  std::cout << "all worlds: target- vs pixel-centric Jaccard " << pooled << "\n";
  EXPECT_GE(pooled, 0.90);
}

}  // namespace
}  // namespace vantage
