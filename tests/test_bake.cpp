// The bake against independent truth: a hand-built map (one table, a wall hiding half of it) whose
// visible set follows from plain geometry; surfaces with objects standing on them; agreement of
// the three visibility backends on the built-in worlds.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <tuple>

#include "bake_fixtures.h"
#include "test_support.h"
#include "vantage/core/error.h"
#include "vantage/precompute/bake.h"
#include "vantage/precompute/map_builder.h"
#include "vantage/precompute/ray_scene.h"
#include "vantage/precompute/visibility.h"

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

}  // namespace
}  // namespace vantage

namespace vantage {
namespace {

TEST(Bake, PackedTransposeIsCholmodsTransposePacked) {
  // Random patterns (empty rows and columns, several chunks' worth of entries, row gaps of every
  // varint length) against transposePattern (CHOLMOD) packed by packPattern: the same bytes.
  std::mt19937 rng(3);
  for (const auto& [rows, cols, density] :
       std::vector<std::tuple<int64_t, int64_t, double>>{{1, 1, 1.0},
                                                         {7, 0, 0.0},
                                                         {0, 5, 0.0},
                                                         {300, 40, 0.2},
                                                         {20000, 1500, 0.03},
                                                         {2200000, 20, 0.0005}}) {
    CsrPattern a;
    a.rows = rows;
    a.cols = cols;
    a.indptr.push_back(0);
    std::bernoulli_distribution keep(density);
    for (int64_t r = 0; r < rows; ++r) {
      if (r % 11 != 3)  // some empty rows
        for (int64_t c = 0; c < cols; ++c)
          if (c % 13 != 5 && keep(rng)) a.indices.push_back(static_cast<int32_t>(c));
      a.indptr.push_back(static_cast<int64_t>(a.indices.size()));
    }
    // Column 18 (no random entry: 18 % 13 = 5) seen by rows far apart: gaps of 2, 3 and 4 bytes.
    if (rows == 2200000)
      for (const int64_t r : {int64_t{5}, int64_t{200}, int64_t{30000}, int64_t{2199999}}) {
        const auto b = a.indices.begin() + a.indptr[r], e = a.indices.begin() + a.indptr[r + 1];
        a.indices.insert(std::lower_bound(b, e, 18), 18);
        for (int64_t q = r + 1; q <= rows; ++q) ++a.indptr[q];
      }
    const PackedPattern t = packTransposed(a);
    const PackedPattern expected = packPattern(transposePattern(a));
    const PackedPattern wide = packTransposed(a, true);  // 64-bit counts and cursors
    EXPECT_EQ(wide.offsets, expected.offsets) << rows << " x " << cols;
    EXPECT_EQ(wide.bytes, expected.bytes) << rows << " x " << cols;
    EXPECT_EQ(t.rows, expected.rows);
    EXPECT_EQ(t.cols, expected.cols);
    EXPECT_EQ(t.nnz, expected.nnz);
    EXPECT_EQ(t.offsets, expected.offsets) << rows << " x " << cols;
    EXPECT_EQ(t.bytes, expected.bytes) << rows << " x " << cols;
    int64_t nnz = -1;
    EXPECT_EQ(checkPacked(t.rows, t.cols, t.offsets.data(), static_cast<int64_t>(t.offsets.size()),
                          t.bytes.data(), static_cast<int64_t>(t.bytes.size()), &nnz),
              "");
    EXPECT_EQ(nnz, a.nnz());
    // Column 18: its count, then gaps 5, 194, 29799 and 2169998: 1 + 1 + 2 + 3 + 4 bytes.
    if (rows == 2200000) {
      EXPECT_EQ(t.offsets[19] - t.offsets[18], 11);
    }
  }
  CsrPattern bad;
  bad.rows = 1;
  bad.cols = 2;
  bad.indptr = {0, 1};
  bad.indices = {2};
  EXPECT_THROW(packTransposed(bad), Error);  // a column out of range
  bad.indptr = {0, 2};
  bad.indices = {1, 1};
  EXPECT_THROW(packTransposed(bad), Error);  // a column twice in a row
}

/// The hand-built room with `count` random boxes on voxel boundaries (seed `seed`).
HandMap roomWithBoxes(int count, unsigned seed) {
  HandMap h;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (int b = 0; b < count; ++b) {
    const double x = 0.2 + 3.4 * u(rng), y = 0.2 + 2.4 * u(rng), z = 1.6 * u(rng);
    h.box(std::floor(x * 20) / 20, std::floor(x * 20) / 20 + 0.05 * (1 + b % 4),
          std::floor(y * 20) / 20, std::floor(y * 20) / 20 + 0.05 * (1 + b % 3),
          std::floor(z * 20) / 20, std::floor(z * 20) / 20 + 0.1);
  }
  return h;
}

TEST(Bake, RayScenePacketWidthsAnswerAlike) {
  // The room with boxes: occlusion and closest hits of random rays in 4-, 8- and 16-ray packets
  // (VANTAGE_EMBREE_PACKET) must be the same ray for ray; an odd count leaves a part packet.
  const HandMap h = roomWithBoxes(200, 5);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  const QuadMesh faces = exposedFaces(h.map, true);
  std::vector<float> org, dir, tfar;
  const int n = 4999;
  for (int s = 0; s < n; ++s) {
    const double a[3] = {0.1 + 3.8 * u(rng), 0.1 + 2.8 * u(rng), 0.1 + 1.8 * u(rng)};
    double d[3] = {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int k = 0; k < 3; ++k) {
      org.push_back(static_cast<float>(a[k]));
      dir.push_back(static_cast<float>(d[k] / len));
    }
    tfar.push_back(static_cast<float>(3.0 * u(rng)));
  }
  std::vector<std::vector<uint8_t>> blocked;
  std::vector<std::vector<RayScene::Hit>> hits;
  for (const char* width : {"4", "8", "16"}) {
    const test::ScopedEnv env("VANTAGE_EMBREE_PACKET", width);
    const RayScene scene(faces);
    EXPECT_EQ(scene.packetWidth(), std::atoi(width));
    blocked.emplace_back(n);
    scene.occluded(org.data(), dir.data(), tfar.data(), n, blocked.back().data());
    hits.emplace_back(n);
    scene.intersect(org.data(), dir.data(), n, 3.0f, hits.back().data());
  }
  const int64_t n_blocked = std::count(blocked[0].begin(), blocked[0].end(), 1);
  EXPECT_GT(n_blocked, n / 10);
  EXPECT_LT(n_blocked, n * 9 / 10);
  for (size_t w = 1; w < blocked.size(); ++w) {
    EXPECT_EQ(blocked[w], blocked[0]) << "width " << (4 << w);
    for (int q = 0; q < n; ++q) {
      ASSERT_EQ(hits[w][q].primitive, hits[0][q].primitive) << "ray " << q;
      ASSERT_EQ(hits[w][q].t, hits[0][q].t) << "ray " << q;
    }
  }
  {
    const RayScene native(faces);
    EXPECT_TRUE(native.packetWidth() == 4 || native.packetWidth() == 8 ||
                native.packetWidth() == 16);
  }
  const test::ScopedEnv bad("VANTAGE_EMBREE_PACKET", "12");
  try {
    const RayScene scene(faces);
    FAIL() << "VANTAGE_EMBREE_PACKET=12 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("set it to 4, 8 or 16"), std::string::npos) << e.what();
  }
}

TEST(Bake, ExposedFacesCoverEveryExposedVoxelFaceOnceFacingOutward) {
  // A grid of random occupied, free and unknown voxels. Every unit face between a blocking voxel
  // (inside the regions, when there are some) and a non-blocking one, found here voxel by voxel,
  // must lie in exactly one merged quad, whose winding faces the non-blocking side; no quad may
  // cover any other face.
  kernels::GridGeometry g;
  g.resolution_m = 0.05;
  g.origin_m[0] = 1.0, g.origin_m[1] = -2.0, g.origin_m[2] = 0.0;
  g.size[0] = 37, g.size[1] = 29, g.size[2] = 23;
  VoxelMap map(g);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0, 1);
  for (int64_t i = 0; i < g.size[0] * int64_t{g.size[1]} * g.size[2]; ++i) {
    const double x = u(rng);
    if (x < 0.15)
      map.setOccupied(i);
    else if (x < 0.85)
      map.setFree(i);
  }
  VoxelBox a_box, b_box;  // two overlapping regions inside the grid
  a_box.lo[0] = 3, a_box.lo[1] = 2, a_box.lo[2] = 4, a_box.hi[0] = 20, a_box.hi[1] = 25;
  a_box.hi[2] = 15;
  b_box.lo[0] = 15, b_box.lo[1] = 10, b_box.lo[2] = 1, b_box.hi[0] = 33, b_box.hi[1] = 27;
  b_box.hi[2] = 21;
  for (const bool unknown_occludes : {true, false})
    for (const std::vector<VoxelBox>& regions :
         {std::vector<VoxelBox>{}, std::vector<VoxelBox>{a_box, b_box}}) {
      auto blocks = [&](int i, int j, int k) {
        if (!g.contains(i, j, k)) return unknown_occludes;
        const int64_t idx = g.index(i, j, k);
        return map.occupied(idx) || (unknown_occludes && !map.free(idx));
      };
      auto kept = [&](int i, int j, int k) {
        if (regions.empty()) return true;
        for (const VoxelBox& b : regions)
          if (i >= b.lo[0] && i < b.hi[0] && j >= b.lo[1] && j < b.hi[1] && k >= b.lo[2] &&
              k < b.hi[2])
            return true;
        return false;
      };
      // (axis, plane, cell along the next axis, cell along the one after) -> +1 / -1 normal.
      std::map<std::array<int, 4>, int> expected;
      for (int k = -1; k <= g.size[2]; ++k)
        for (int j = -1; j <= g.size[1]; ++j)
          for (int i = -1; i <= g.size[0]; ++i)
            for (int a = 0; a < 3; ++a) {
              int n[3] = {i, j, k};
              ++n[a];
              if (n[a] > g.size[a]) continue;
              const int v[3] = {i, j, k};
              const bool here = blocks(i, j, k), there = blocks(n[0], n[1], n[2]);
              const std::array<int, 4> face = {a, n[a], v[(a + 1) % 3], v[(a + 2) % 3]};
              if (here && !there && kept(i, j, k)) expected[face] = +1;
              if (there && !here && kept(n[0], n[1], n[2])) expected[face] = -1;
            }
      const QuadMesh mesh = exposedFaces(map, unknown_occludes, regions);
      std::map<std::array<int, 4>, int> covered;
      int64_t unit_faces = 0;
      for (const auto& q : mesh.quads) {
        double lo[3], hi[3];
        for (int c = 0; c < 3; ++c) lo[c] = INFINITY, hi[c] = -INFINITY;
        for (uint32_t vi : q)
          for (int c = 0; c < 3; ++c) {
            lo[c] = std::min(lo[c], double(mesh.vertices[vi][c]));
            hi[c] = std::max(hi[c], double(mesh.vertices[vi][c]));
          }
        int a = -1;
        for (int c = 0; c < 3; ++c)
          if (hi[c] - lo[c] < 1e-6) a = c;
        ASSERT_GE(a, 0) << "a quad that is not axis-aligned";
        // The winding's normal: (v1 - v0) × (v2 - v0) along a.
        const auto& v0 = mesh.vertices[q[0]];
        const auto& v1 = mesh.vertices[q[1]];
        const auto& v2 = mesh.vertices[q[2]];
        const int b = (a + 1) % 3, c = (a + 2) % 3;
        const double cross = (v1[b] - v0[b]) * (v2[c] - v0[c]) - (v1[c] - v0[c]) * (v2[b] - v0[b]);
        const int sign = cross > 0 ? +1 : -1;
        auto cell = [&](int axis, double x) {
          return static_cast<int>(std::lround((x - g.origin_m[axis]) / g.resolution_m));
        };
        const int plane = cell(a, lo[a]);
        for (int cb = cell(b, lo[b]); cb < cell(b, hi[b]); ++cb)
          for (int cc = cell(c, lo[c]); cc < cell(c, hi[c]); ++cc) {
            ++unit_faces;
            ASSERT_TRUE(covered.emplace(std::array<int, 4>{a, plane, cb, cc}, sign).second)
                << "a face covered twice";
          }
      }
      EXPECT_EQ(covered, expected)
          << "unknown_occludes " << unknown_occludes << ", " << regions.size() << " regions";
      EXPECT_GT(static_cast<int64_t>(expected.size()), 1000);
      EXPECT_LT(static_cast<int64_t>(mesh.quads.size()), unit_faces);  // faces were merged
    }
}

TEST(Bake, CroppedOccluderScenesAnswerSegmentsInsideTheirRegionsAsTheWholeMap) {
  // The room with random boxes in it; a scene of the faces of one region's voxels against the
  // whole map's scene, on random segments that stay a voxel inside the region.
  const HandMap h = roomWithBoxes(400, 9);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  const QuadMesh all = exposedFaces(h.map, true);
  VoxelBox region;
  region.lo[0] = 10, region.lo[1] = 8, region.lo[2] = 6;
  region.hi[0] = 60, region.hi[1] = 50, region.hi[2] = 30;
  VoxelBox other;  // a second region, partly outside the grid
  other.lo[0] = 70, other.lo[1] = -5, other.lo[2] = 0;
  other.hi[0] = 90, other.hi[1] = 10, other.hi[2] = 12;
  const QuadMesh some = exposedFaces(h.map, true, {region, other});
  ASSERT_FALSE(some.quads.empty());
  EXPECT_LT(some.quads.size(), all.quads.size());
  const RayScene whole(all), cropped(some);
  const auto& g = h.g;
  std::vector<float> org, dir, tfar;
  for (int s = 0; s < 20000; ++s) {
    double a[3], b[3];
    for (int k = 0; k < 3; ++k) {
      const double lo = g.origin_m[k] + (region.lo[k] + 1) * g.resolution_m;
      const double hi = g.origin_m[k] + (region.hi[k] - 1) * g.resolution_m;
      a[k] = lo + (hi - lo) * u(rng);
      b[k] = lo + (hi - lo) * u(rng);
    }
    const double d = std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
                               (b[2] - a[2]) * (b[2] - a[2]));
    for (int k = 0; k < 3; ++k) {
      org.push_back(static_cast<float>(a[k]));
      dir.push_back(static_cast<float>((b[k] - a[k]) / d));
    }
    tfar.push_back(static_cast<float>(d));
  }
  const int n = static_cast<int>(tfar.size());
  std::vector<uint8_t> bw(n), bc(n);
  whole.occluded(org.data(), dir.data(), tfar.data(), n, bw.data());
  cropped.occluded(org.data(), dir.data(), tfar.data(), n, bc.data());
  int blocked = 0, differ = 0;
  for (int q = 0; q < n; ++q) {
    blocked += bw[q];
    differ += bw[q] != bc[q];
  }
  EXPECT_GT(blocked, n / 10);  // the boxes do block
  EXPECT_LT(blocked, n * 9 / 10);
  // Only rays through a merged quad's edge may tell the two tessellations apart.
  EXPECT_LE(differ, n / 5000) << differ << " of " << n;
  // No regions inside the grid: nothing to cast against.
  VoxelBox away;
  away.lo[0] = 200, away.hi[0] = 210, away.hi[1] = 5, away.hi[2] = 5;
  EXPECT_TRUE(exposedFaces(h.map, true, {away}).quads.empty());
}

}  // namespace
}  // namespace vantage
