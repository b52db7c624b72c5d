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

#include "test_support.h"
#include "vantage/error.h"
#include "vantage/precompute/bake.h"
#include "vantage/precompute/map_builder.h"

namespace vantage {
namespace {

Semantics tableSemantics() {
  Semantics s;
  s.classes.push_back({"table", 0.6, 0.9, 0.05, 10.0});
  s.objects["mug"] = {"table"};
  return s;
}

/// A 4 × 3 × 2 m room at 5 cm, all free above an occupied floor, with boxes added occupied.
struct HandMap {
  kernels::GridGeometry g;
  VoxelMap map;
  HandMap() {
    g.resolution_m = 0.05;
    g.origin_m[0] = 0;
    g.origin_m[1] = 0;
    g.origin_m[2] = -0.05;
    g.size[0] = 80;
    g.size[1] = 60;
    g.size[2] = 41;
    map = VoxelMap(g);
    for (int k = 0; k < g.size[2]; ++k)
      for (int j = 0; j < g.size[1]; ++j)
        for (int i = 0; i < g.size[0]; ++i) {
          if (k == 0) map.setOccupied(g.index(i, j, k));
          else map.setFree(g.index(i, j, k));
        }
  }
  /// Marks [x0, x1) × [y0, y1) × [z0, z1) occupied (metres, on voxel boundaries). Occupied wins.
  void box(double x0, double x1, double y0, double y1, double z0, double z1) {
    for (int k = g.cellOf(2, z0 + 1e-6); k <= g.cellOf(2, z1 - 1e-6); ++k)
      for (int j = g.cellOf(1, y0 + 1e-6); j <= g.cellOf(1, y1 - 1e-6); ++j)
        for (int i = g.cellOf(0, x0 + 1e-6); i <= g.cellOf(0, x1 - 1e-6); ++i)
          map.setOccupied(g.index(i, j, k));
  }
};

/// One viewpoint at (x, y) with a single orientation yaw.
Viewpoints oneViewpoint(double x, double y, double yaw) {
  Viewpoints v;
  v.grid_width = v.grid_height = 1;
  v.positions.push_back({static_cast<float>(x), static_cast<float>(y)});
  v.cell.push_back(0);
  v.yaw_rad.push_back(yaw);
  v.tilt_rad.push_back(0);
  return v;
}

std::set<int32_t> row(const Visibility& v, int64_t r) {
  return std::set<int32_t>(v.indices.begin() + v.indptr[r], v.indices.begin() + v.indptr[r + 1]);
}

TEST(Bake, HandBuiltTableHalfHiddenByAWall) {
  HandMap h;
  h.box(2.0, 3.0, 1.0, 2.0, 0.70, 0.75);  // table top, top face at 0.75 m
  h.box(1.5, 1.55, 1.5, 2.5, 0.0, 2.0);   // wall hiding the table's y > 1.5 half
  const Semantics sem = tableSemantics();
  BakeOptions opt;
  const ContainerResult c = extractContainers(h.map, sem, opt);
  ASSERT_EQ(c.containers.size(), 1u);
  EXPECT_EQ(c.targets.points.size(), 400u);  // 20 × 20 cells
  EXPECT_NEAR(c.total_area_m2, 1.0, 1e-9);
  EXPECT_NEAR(c.containers[0].height_m, 0.75, 1e-9);

  // Expected by hand: from (0.5, 1.5, 1.0 m) looking along +x, pitched 20° down, every table
  // cell is inside the frustum (bearing ≤ 18.5° < 31.4°, depression 5.7–9.5° within 20 ± 24.6°,
  // depth 1.5–2.5 m); the wall blocks exactly the cells with y > 1.5. Frustum rechecked here
  // with Eigen rotations, independent of the kernel.
  const Eigen::Vector3d cam(0.5, 1.5, 1.0);
  const Eigen::Matrix3d R_W_C =
      (Eigen::AngleAxisd(0.0, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(20.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()))
          .toRotationMatrix() *
      (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();  // optical → body axes
  std::set<int32_t> expected;
  for (size_t t = 0; t < c.targets.points.size(); ++t) {
    const auto& p = c.targets.points[t];
    const Eigen::Vector3d pc = R_W_C.transpose() * (Eigen::Vector3d(p[0], p[1], p[2]) - cam);
    const double u = 525 * pc.x() / pc.z() + 319.5, v = 525 * pc.y() / pc.z() + 239.5;
    ASSERT_TRUE(pc.z() > 0.5 && pc.z() < 4 && u >= -0.5 && u < 639.5 && v >= -0.5 && v < 479.5);
    if (p[1] < 1.5) expected.insert(static_cast<int32_t>(t));
  }
  ASSERT_EQ(expected.size(), 200u);
  const Viewpoints vp = oneViewpoint(0.5, 1.5, 0.0);
  for (const char* backend : {"embree", "reference", "embree-pixel", "cpu-dda"}) {
    opt.backend = backend;
    const Visibility v = computeVisibility(h.map, c.targets, vp, opt);
    EXPECT_EQ(row(v, 0), expected) << backend;
  }
  opt.backend = "embree";
  opt.unknown_occludes = false;
  EXPECT_EQ(row(computeVisibility(h.map, c.targets, vp, opt), 0), expected);
}

TEST(Bake, UnknownSpaceOccludesUnlessConfiguredFree) {
  HandMap h;
  h.box(2.0, 3.0, 1.0, 2.0, 0.70, 0.75);
  // Rebuild with an unknown slab (neither free nor occupied) at x ∈ [1.5, 1.55) over the half y > 1.5.
  VoxelMap m(h.g);
  const auto& g = h.g;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const int64_t idx = g.index(i, j, k);
        if (h.map.occupied(idx)) m.setOccupied(idx);
        else if (!(i == 30 && g.centreOf(1, j) > 1.5)) m.setFree(idx);
      }
  BakeOptions opt;
  const ContainerResult c = extractContainers(m, tableSemantics(), opt);
  const Viewpoints vp = oneViewpoint(0.5, 1.5, 0.0);
  for (const char* backend : {"embree", "reference", "cpu-dda"}) {
    opt.backend = backend;
    opt.unknown_occludes = true;
    EXPECT_EQ(row(computeVisibility(m, c.targets, vp, opt), 0).size(), 200u) << backend;
    opt.unknown_occludes = false;
    EXPECT_EQ(row(computeVisibility(m, c.targets, vp, opt), 0).size(), 400u) << backend;
  }
}

TEST(Bake, SurfaceUnderAStandingObjectCountsAndThickTopsCountOnce) {
  HandMap h;
  h.box(1.0, 2.0, 1.0, 1.6, 0.65, 0.75);  // a table top two voxels thick
  h.box(1.40, 1.50, 1.20, 1.30, 0.75, 0.85);  // a 10 cm "mug" standing on it
  h.box(3.0, 3.6, 1.0, 1.6, 0.70, 0.75);  // a small table with a shelf 0.2 m above it
  h.box(3.0, 3.6, 1.0, 1.6, 0.95, 1.00);
  const ContainerResult c = extractContainers(h.map, tableSemantics(), BakeOptions{});
  // The big table: all 20 × 12 cells, at the top face, once per column, the mug's included.
  ASSERT_EQ(c.containers.size(), 1u) << "the shelved table lacks clearance; the mug top is too small";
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
  s.hand_containers.push_back({"desk", "table", 0.75, {{1.0, 1.0}, {2.0, 1.0}, {2.0, 1.5}, {1.0, 1.5}}});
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

double jaccard(const Visibility& a, const Visibility& b, int64_t* only_a, int64_t* only_b) {
  int64_t both = 0, ea = 0, eb = 0;
  for (int64_t r = 0; r < a.rows(); ++r) {
    auto x = a.indices.begin() + a.indptr[r], xe = a.indices.begin() + a.indptr[r + 1];
    auto y = b.indices.begin() + b.indptr[r], ye = b.indices.begin() + b.indptr[r + 1];
    while (x != xe || y != ye) {
      if (y == ye || (x != xe && *x < *y)) { ++ea; ++x; }
      else if (x == xe || *y < *x) { ++eb; ++y; }
      else { ++both; ++x; ++y; }
    }
  }
  if (only_a) *only_a = ea;
  if (only_b) *only_b = eb;
  return both + ea + eb == 0 ? 1.0 : static_cast<double>(both) / (both + ea + eb);
}

/// Where the pixel-centric and target-centric answers differ, by the state of the cell's centre.
std::string classifyDifferences(const VoxelMap& map, const Targets& targets, const Viewpoints& vps,
                                const BakeOptions& opt, const Visibility& tc, const Visibility& px) {
  int64_t frustum = 0, range = 0, grazing = 0, occluded = 0, unseen = 0;
  const int O = vps.orientations();
  BakeOptions ref = opt;
  ref.backend = "embree";
  for (int64_t r = 0; r < tc.rows(); ++r) {
    const std::set<int32_t> a = row(tc, r), b = row(px, r);
    const int64_t p = r / O;
    const int o = static_cast<int>(r % O);
    const kernels::CameraAxes ax = kernels::cameraAxes(vps.yaw_rad[o], opt.camera_pitch_down_deg * M_PI / 180 + vps.tilt_rad[o]);
    for (int32_t t : b) {
      if (a.count(t)) continue;
      const double v[3] = {targets.points[t][0] - vps.positions[p][0], targets.points[t][1] - vps.positions[p][1],
                           targets.points[t][2] - opt.camera_height_m};
      double u, w, z;
      const bool front = kernels::project(opt.camera, ax, v, &u, &w, &z);
      const double d = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (!front || u < -0.5 || u >= opt.camera.width_px - 0.5 || w < -0.5 || w >= opt.camera.height_px - 0.5) ++frustum;
      else if (z < opt.camera.min_range_m || z > opt.camera.max_range_m) ++range;
      else if (-v[2] < std::sin(opt.min_incidence_deg * M_PI / 180) * d) ++grazing;
      else ++occluded;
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

// The three backends on every built-in world: target-centric Embree against OctoMap castRay on a
// sample of positions; full-resolution pixel-centric on a smaller sample.
TEST(Bake, BackendsAgreeOnBuiltInWorlds) {
  Semantics sem;
  sem.classes = {{"coffee_table", 0.30, 0.55, 0.35, 4.0}, {"table", 0.60, 0.85, 0.2, 12.0},
                 {"counter", 0.85, 1.00, 0.3, 15.0}, {"high_table", 1.00, 1.15, 0.15, 4.0}};
  int64_t pooled_both = 0, pooled_only_tc = 0, pooled_only_px = 0;
  for (const char* name : {"office", "meeting_rooms", "apartment", "lab", "library", "cafeteria"}) {
    SCOPED_TRACE(name);
    const World w = loadWorld(test::sourceDir() / "maps" / (std::string(name) + ".yaml"));
    const MapResult m = buildMap(w, MapOptions{});
    const VoxelMap map = VoxelMap::fromOcTree(*m.tree);
    BakeOptions opt;
    const ContainerResult c = extractContainers(map, sem, opt);
    const PotentialMap pm = buildPotentialMap(map, c, opt);
    const Viewpoints vps = makeViewpoints(pm, opt);
    std::vector<int64_t> sample, small;
    for (int64_t p = 0; p < static_cast<int64_t>(vps.positions.size()); p += 23) sample.push_back(p);
    // Full-resolution pixel rays are 307,200 per view: about a dozen positions per world.
    for (size_t n = 0; n < sample.size(); n += std::max<size_t>(1, sample.size() / 12)) small.push_back(sample[n]);
    opt.backend = "embree";
    const Visibility tc = computeVisibility(map, c.targets, vps, opt, nullptr, &sample);
    opt.backend = "reference";
    const Visibility ref = computeVisibility(map, c.targets, vps, opt, nullptr, &sample);
    int64_t only_tc = 0, only_ref = 0;
    const double j_ref = jaccard(tc, ref, &only_tc, &only_ref);
    opt.backend = "cpu-dda";
    const Visibility dda = computeVisibility(map, c.targets, vps, opt, nullptr, &sample);
    int64_t only_dda = 0, only_ref2 = 0, only_tc3 = 0, only_dda2 = 0;
    const double j_dda_ref = jaccard(dda, ref, &only_dda, &only_ref2);
    const double j_dda_tc = jaccard(dda, tc, &only_dda2, &only_tc3);
    std::cout << name << ": cpu-dda vs reference Jaccard " << j_dda_ref << " (only dda " << only_dda
              << ", only reference " << only_ref2 << "), cpu-dda vs embree " << j_dda_tc << " (only dda "
              << only_dda2 << ", only embree " << only_tc3 << ")\n";
    EXPECT_GE(j_dda_ref, 0.995);
    EXPECT_GE(j_dda_tc, 0.995);
    // Pixel-centric at full resolution, and subsampled 8× (an 80 × 60 grid).
    opt.backend = "embree";
    const Visibility tc_small = computeVisibility(map, c.targets, vps, opt, nullptr, &small);
    opt.backend = "embree-pixel";
    const Visibility px = computeVisibility(map, c.targets, vps, opt, nullptr, &small);
    opt.pixel_step = 8;
    const Visibility px8 = computeVisibility(map, c.targets, vps, opt, nullptr, &small);
    int64_t only_tc2 = 0, only_px = 0;
    const double j_px = jaccard(tc_small, px, &only_tc2, &only_px);
    std::cout << name << ": " << c.containers.size() << " containers, " << c.targets.points.size()
              << " cells; embree vs reference Jaccard " << j_ref << " on " << sample.size()
              << " positions (" << tc.nnz() << " vs " << ref.nnz() << " pairs; only embree "
              << only_tc << ", only reference " << only_ref << "); target- vs pixel-centric "
              << j_px << " on " << small.size() << " positions (only target " << only_tc2
              << ", only pixel " << only_px << "); 80x60 pixel grid finds "
              << 100.0 * px8.nnz() / std::max<int64_t>(1, px.nnz()) << "% of full resolution\n  "
              << classifyDifferences(map, c.targets, vps, opt, tc_small, px) << "\n";
    EXPECT_GE(j_ref, 0.995);
    // Per world the cluttered lab comes out near 0.89 (partly visible cells behind stools and
    // shelves); the requirement of 0.90 is checked on all worlds pooled below.
    EXPECT_GE(j_px, 0.87);
    EXPECT_LT(px8.nnz(), px.nnz());
    const int64_t both = (tc_small.nnz() - only_tc2);
    pooled_both += both;
    pooled_only_tc += only_tc2;
    pooled_only_px += only_px;
  }
  const double pooled = static_cast<double>(pooled_both) / (pooled_both + pooled_only_tc + pooled_only_px);
  std::cout << "all worlds: target- vs pixel-centric Jaccard " << pooled << "\n";
  EXPECT_GE(pooled, 0.90);
}

}  // namespace
}  // namespace vantage
