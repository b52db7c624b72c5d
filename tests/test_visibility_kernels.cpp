// The occupancy-grid kernels against plain references: the brick-packed walk against
// walkSegment (itself checked against dense sampling in test_dda.cpp) with a per-voxel bit test,
// the pixel-ray hit against hand geometry, and OctoMap keys against the formula OctoMap uses.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "random_grid.h"
#include "vantage/kernels/visibility.h"

namespace vantage::kernels {
namespace {

using test::RandomGrid;

TEST(OccupancyView, BitsAddressOneVoxelEach) {
  RandomGrid r(0, 0, 1);
  const auto& g = r.g;
  std::vector<uint64_t> seen(r.occ.size(), 0);
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const uint64_t bit = uint64_t{1} << OccupancyGridView::bitOf(i, j, k);
        ASSERT_FALSE(seen[r.view.brickOf(i, j, k)] & bit);
        seen[r.view.brickOf(i, j, k)] |= bit;
      }
  for (uint64_t w : seen) EXPECT_EQ(w, ~uint64_t{0});  // every bit of every brick used once
  EXPECT_EQ(r.view.bricks().size[0], 12);
  EXPECT_DOUBLE_EQ(r.view.bricks().resolution_m, 0.2);
}

TEST(OccupancyView, FirstBlockingVoxelMatchesAVoxelByVoxelWalk) {
  for (const bool unknown_occludes : {true, false}) {
    RandomGrid r(0.01, 0.01, unknown_occludes ? 3 : 4);
    r.view.unknown_occludes = unknown_occludes;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> ux(-1.3, 1.3), uy(0.3, 2.5), uz(-0.2, 1.2);
    int blocked = 0, left = 0;
    for (int trial = 0; trial < 3000; ++trial) {
      const double a[3] = {ux(rng) * 0.9, 0.45 + (uy(rng) - 0.3) * 0.9, uz(rng) * 0.9 + 0.01};
      const double b[3] = {ux(rng), uy(rng), uz(rng)};
      int32_t want[3] = {-1, -1, -1};
      bool found = false;
      const WalkEnd we =
          walkSegment(r.g, a, b, true, [&](int32_t i, int32_t j, int32_t k, int64_t) {
            if (!r.view.blocked(i, j, k)) return true;
            want[0] = i, want[1] = j, want[2] = k;
            found = true;
            return false;
          });
      int32_t hit[3] = {-1, -1, -1};
      const SegmentEnd e = firstBlockingVoxel(r.view, a, b, hit);
      if (found) {
        ++blocked;
        ASSERT_EQ(e, SegmentEnd::kBlocked) << "trial " << trial;
        EXPECT_EQ(hit[0], want[0]);
        EXPECT_EQ(hit[1], want[1]);
        EXPECT_EQ(hit[2], want[2]);
      } else {
        ASSERT_EQ(e, we == WalkEnd::kLeftGrid ? SegmentEnd::kLeftGrid : SegmentEnd::kClear)
            << "trial " << trial;
        left += e == SegmentEnd::kLeftGrid;
      }
      EXPECT_EQ(segmentClear(r.view, a, b),
                !found && (we != WalkEnd::kLeftGrid || !unknown_occludes));
    }
    EXPECT_GT(blocked, 300);  // both outcomes are exercised
    EXPECT_GT(3000 - blocked, 300);
    EXPECT_GT(left, 10);
  }
}

TEST(OccupancyView, PixelRayHitsTheTopFaceOfASlab) {
  RandomGrid r(0, 0, 5);
  // A table top: voxels k = 15 (z in [0.65, 0.70)) over i in [20, 40), j in [10, 30).
  for (int j = 10; j < 30; ++j)
    for (int i = 20; i < 40; ++i)
      r.occ[r.view.brickOf(i, j, 15)] |= uint64_t{1} << OccupancyGridView::bitOf(i, j, 15);
  const double o[3] = {-0.5, 1.4, 1.05};
  // Aim at the top-face point (0.6, 1.4, 0.70): hand-computed direction and distance.
  const double to[3] = {0.6 - o[0], 1.4 - o[1], 0.70 - o[2]};
  const double len = std::sqrt(to[0] * to[0] + to[1] * to[1] + to[2] * to[2]);
  const double dir[3] = {to[0] / len, to[1] / len, to[2] / len};
  PixelHit hit;
  ASSERT_EQ(castPixelRay(r.view, o, dir, 4.0, &hit), SegmentEnd::kBlocked);
  EXPECT_EQ(hit.voxel[0], r.g.cellOf(0, 0.6));
  EXPECT_EQ(hit.voxel[1], r.g.cellOf(1, 1.4));
  EXPECT_EQ(hit.voxel[2], 15);
  EXPECT_EQ(hit.face_axis, 2);
  EXPECT_NEAR(hit.t_m, len, 1e-9);
  // Too short to reach it: nothing; pointing up: nothing before leaving the grid.
  EXPECT_EQ(castPixelRay(r.view, o, dir, len - 0.01, &hit), SegmentEnd::kClear);
  const double up[3] = {0, 0, 1};
  EXPECT_EQ(castPixelRay(r.view, o, up, 4.0, &hit), SegmentEnd::kLeftGrid);
}

TEST(OccupancyView, PairVisibilityCombinesFrustumRangeIncidenceAndOcclusion) {
  RandomGrid r(0, 0, 6);
  const PinholeCamera cam;
  CameraAxes axes[2] = {cameraAxes(0.0, 20 * M_PI / 180), cameraAxes(M_PI, 20 * M_PI / 180)};
  PairTest t;
  t.camera = cam;
  t.axes = axes;
  t.orientations = 2;
  t.sin_incidence = std::sin(5 * M_PI / 180);
  t.reach_m = maxSeeingDistance(cam);
  const double c[3] = {-0.8, 1.4, 1.0};
  const double ahead[3] = {0.6, 1.4, 0.5};  // 1.4 m ahead, 0.5 m down: orientation 0 only
  bool cast = false;
  EXPECT_EQ(pairVisibility(t, r.view, c, ahead, &cast), 1u);
  EXPECT_TRUE(cast);
  const double level[3] = {0.6, 1.4, 1.0};  // level with the camera: below the incidence limit
  EXPECT_EQ(pairVisibility(t, r.view, c, level, &cast), 0u);
  EXPECT_FALSE(cast);
  const double near[3] = {-0.6, 1.4, 0.9};  // 0.22 m away: inside the minimum range
  EXPECT_EQ(pairVisibility(t, r.view, c, near, &cast), 0u);
  // A voxel on the segment hides it.
  const int32_t i = r.g.cellOf(0, -0.1), j = r.g.cellOf(1, 1.4), k = r.g.cellOf(2, 0.75);
  r.occ[r.view.brickOf(i, j, k)] |= uint64_t{1} << OccupancyGridView::bitOf(i, j, k);
  EXPECT_EQ(pairVisibility(t, r.view, c, ahead, &cast), 0u);
  EXPECT_TRUE(cast);
}

TEST(BoxFrustumMask, NeverRulesOutAnOrientationThatSeesAPointOfTheBox) {
  // Random boxes around random cameras (8 yaws, pitched down as the bake's, some tilted): every
  // orientation for which some point of the box passes inFrustum keeps its bit. Points: the
  // corners, the centre and random points inside, also boxes flat in z (a table top's cells).
  PinholeCamera cam;
  std::vector<CameraAxes> axes;
  for (int o = 0; o < 8; ++o)
    axes.push_back(cameraAxes(o * M_PI / 4, (20.0 + 15.0 * (o % 3)) * M_PI / 180.0));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  int culled = 0, kept = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      const double c = (a == 2 ? -1.2 : -5.0) + (a == 2 ? 1.4 : 10.0) * u(rng);
      const double h = (a == 2 && trial % 2) ? 0.0 : 0.02 + 1.5 * u(rng);
      lo[a] = c - h;
      hi[a] = c + h;
    }
    const uint64_t mask = boxFrustumMask(cam, axes.data(), 8, lo, hi);
    for (int o = 0; o < 8; ++o) {
      if (mask >> o & 1u) {
        ++kept;
        continue;
      }
      ++culled;
      for (int q = 0; q < 64 + 9; ++q) {
        double v[3];
        for (int a = 0; a < 3; ++a) {
          const double f = q < 8 ? ((q >> a) & 1) : q == 8 ? 0.5 : u(rng);
          v[a] = lo[a] + f * (hi[a] - lo[a]);
        }
        ASSERT_FALSE(inFrustum(cam, axes[o], v))
            << "trial " << trial << " orientation " << o << " point " << q;
      }
    }
  }
  // The cull is not vacuous: it rules most orientations out and keeps some.
  EXPECT_GT(culled, kept);
  EXPECT_GT(kept, 1000);
  // A candidate mask limits what is tested.
  const double lo[3] = {0.5, -0.2, -0.9}, hi[3] = {1.5, 0.2, -0.5};
  EXPECT_EQ(boxFrustumMask(cam, axes.data(), 8, lo, hi) & 1u, 1u);  // straight ahead of yaw 0
  EXPECT_EQ(boxFrustumMask(cam, axes.data(), 8, lo, hi, 1e-6, ~uint64_t{1}) & 1u, 0u);
}

TEST(BoxFrustumMask, FrustumMaskWithTheBoxCandidatesIsTheFullMask) {
  // What the bake does per cell: frustumMask restricted to the box's candidates equals the
  // unrestricted mask for every point inside the box.
  PinholeCamera cam;
  std::vector<CameraAxes> axes;
  for (int o = 0; o < 8; ++o) axes.push_back(cameraAxes(o * M_PI / 4, 20.0 * M_PI / 180.0));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  int64_t seen = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      const double c = a == 2 ? -0.5 + 0.3 * u(rng) : -4.0 + 8.0 * u(rng);
      const double h = a == 2 ? 0.0 : 0.05 + 0.8 * u(rng);
      lo[a] = c - h;
      hi[a] = c + h;
    }
    const uint64_t candidates = boxFrustumMask(cam, axes.data(), 8, lo, hi);
    for (int q = 0; q < 50; ++q) {
      double v[3];
      for (int a = 0; a < 3; ++a) v[a] = lo[a] + u(rng) * (hi[a] - lo[a]);
      const uint64_t full = frustumMask(cam, axes.data(), 8, v, 0.1);
      ASSERT_EQ(frustumMask(cam, axes.data(), 8, v, 0.1, candidates), full);
      seen += full != 0;
    }
  }
  EXPECT_GT(seen, 10000);
}

TEST(GridGeometry, OctomapKeysFollowOctomapsFormula) {
  GridGeometry g;
  g.resolution_m = 0.05;
  g.origin_m[0] = -3.0;
  g.origin_m[1] = 1.25;
  g.origin_m[2] = -0.1;
  g.size[0] = g.size[1] = g.size[2] = 100;
  for (int a = 0; a < 3; ++a)
    for (int v : {0, 1, 37, 99}) {
      // OcTreeKey: floor(c / r) + 32768 for depth 16, at the voxel's centre.
      const int expected = static_cast<int>(std::floor(g.centreOf(a, v) / 0.05)) + 32768;
      EXPECT_EQ(g.keyOf(a, v), expected);
      EXPECT_EQ(octomapKey(g.centreOf(a, v), 0.05), expected);
      EXPECT_EQ(g.cellOfKey(a, g.keyOf(a, v)), v);
    }
}

}  // namespace
}  // namespace vantage::kernels
