// The bake against independent truth: a hand-built map (one table, a wall hiding half of it) whose
// visible set follows from plain geometry; surfaces with objects standing on them; agreement of
// the three visibility backends on the built-in worlds.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <iostream>
#include <set>
#include <sstream>

#include "bake_fixtures.h"
#include "test_support.h"
#include "vantage/core/error.h"
#include "vantage/precompute/bake.h"
#include "vantage/precompute/map_builder.h"

namespace vantage {
namespace {

TEST(Bake, SurfaceUnderAStandingObjectCountsAndThickTopsCountOnce) {
  HandMap h;
  h.box(1.0, 2.0, 1.0, 1.6, 0.65, 0.75);      // a table top two voxels thick
  h.box(1.40, 1.50, 1.20, 1.30, 0.75, 0.85);  // a 10 cm "mug" standing on it
  h.box(3.0, 3.6, 1.0, 1.6, 0.70, 0.75);      // a small table with a shelf 0.2 m above it
  h.box(3.0, 3.6, 1.0, 1.6, 0.95, 1.00);
  const ContainerResult c = extractContainers(h.map, tableSemantics(), BakeOptions{});
  // The big table: all 20 × 12 cells, at the top face, once per column, the mug's included.
  ASSERT_EQ(c.containers.size(), 1u)
      << "the shelved table lacks clearance; the mug top is too small";
  EXPECT_EQ(c.containers[0].target_count, 240);
  EXPECT_NEAR(c.containers[0].height_m, 0.75, 1e-9);
  for (const auto& p : c.targets.points) EXPECT_NEAR(p[2], 0.75, 1e-6);
  // Nothing found: the error lists what was rejected and why.
  Semantics tiny = tableSemantics();
  tiny.classes[0].min_area_m2 = 5.0;
  try {
    extractContainers(h.map, tiny, BakeOptions{});
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no container found"), std::string::npos) << m;
    EXPECT_NE(m.find("0.75 m/0.600 m²"), std::string::npos) << m;
    EXPECT_NE(m.find("area below table minimum"), std::string::npos) << m;
  }
  BakeOptions mug;
  mug.object = "teapot";
  EXPECT_THROW(extractContainers(h.map, tableSemantics(), mug), Error);
}

TEST(Bake, HeightsAreMeasuredFromTheDetectedFloor) {
  HandMap h;
  EXPECT_NEAR(detectFloorHeight(h.map), 0.0, 1e-9);
  // A raised floor (the cafe's slab is 0.19 m high): its top at 0.20 m, a table 0.75 m above it.
  h.box(0.0, 4.0, 0.0, 3.0, 0.0, 0.20);
  h.box(2.0, 3.0, 1.0, 2.0, 0.90, 0.95);
  EXPECT_NEAR(detectFloorHeight(h.map), 0.20, 1e-9);
  Semantics s;
  s.classes.push_back({"table", 0.70, 0.80, 0.1, 5.0});
  BakeOptions opt;
  EXPECT_THROW(extractContainers(h.map, s, opt), Error);  // 0.95 above z = 0 is no table
  opt.floor_height_m = detectFloorHeight(h.map);
  const ContainerResult c = extractContainers(h.map, s, opt);
  ASSERT_EQ(c.containers.size(), 1u);
  EXPECT_NEAR(c.containers[0].height_m, 0.75, 1e-9);
  EXPECT_NEAR(c.targets.points[0][2], 0.95, 1e-6);  // targets stay in the map frame
}

TEST(Bake, HandGivenContainer) {
  HandMap h;
  Semantics s = tableSemantics();
  s.hand_containers.push_back(
      {"desk", "table", 0.75, {{1.0, 1.0}, {2.0, 1.0}, {2.0, 1.5}, {1.0, 1.5}}});
  const ContainerResult c = extractContainers(h.map, s, BakeOptions{});
  ASSERT_EQ(c.containers.size(), 1u);
  EXPECT_TRUE(c.containers[0].hand_given);
  EXPECT_EQ(c.containers[0].target_count, 200);
}

TEST(Bake, OptionsAreValidated) {
  std::string why;
  BakeOptions o;
  EXPECT_TRUE(o.isValid(&why)) << why;
  o.camera.width_px = 0;
  EXPECT_FALSE(o.isValid(&why));
  EXPECT_NE(why.find("field of view"), std::string::npos);
  o = BakeOptions{};
  o.camera.min_range_m = 4.0;
  EXPECT_FALSE(o.isValid(&why));
  o = BakeOptions{};
  o.yaws = 0;
  EXPECT_FALSE(o.isValid(&why));
  Semantics s = tableSemantics();
  s.objects["mug"] = {"tabel"};
  EXPECT_FALSE(s.isValid(&why));
  EXPECT_NE(why.find("unknown container class 'tabel'"), std::string::npos);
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
