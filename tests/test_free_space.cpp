// Empty-space skipping (densebake/free_space.h) against brute force: the blocking voxels a box
// meets, counted voxel by voxel, and the DDA's own walk (kernels::segmentClear) of every segment
// the table calls clear. Random grids, boxes whose faces lie exactly on voxel boundaries, runs of
// cells on top faces seen from cameras above, below and level with them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <vector>

#include "random_grid.h"
#include "test_support.h"
#include "vantage/densebake/free_space.h"
#include "vantage/kernels/visibility.h"

namespace vantage::densebake {
namespace {

using test::RandomGrid;

/// The table of r's blocking voxels over voxels [lo, hi).
FreeSpace tableOf(const RandomGrid& r, const int lo[3], const int hi[3]) {
  return FreeSpace(r.g, lo, hi, [&](int j, int k, int i0, int n, uint8_t* out) {
    for (int i = 0; i < n; ++i) out[i] = r.view.blocked(i0 + i, j, k);
  });
}

/// Blocking voxels of [lo, hi) whose closed cube meets the box [blo − d, bhi + d] (m), counted
/// one by one; −1 when that box reaches outside [lo, hi).
int64_t bruteCount(const RandomGrid& r, const int lo[3], const int hi[3], const double blo[3],
                   const double bhi[3], double d) {
  int v0[3], v1[3];
  for (int a = 0; a < 3; ++a) {
    const double x0 = (blo[a] - d - r.g.origin_m[a]) / r.g.resolution_m;
    const double x1 = (bhi[a] + d - r.g.origin_m[a]) / r.g.resolution_m;
    // Voxel i's cube is [i, i + 1] in these units.
    v0[a] = static_cast<int>(std::ceil(x0)) - 1;
    v1[a] = static_cast<int>(std::floor(x1));
    if (v0[a] < lo[a] || v1[a] >= hi[a]) return -1;
  }
  int64_t n = 0;
  for (int k = v0[2]; k <= v1[2]; ++k)
    for (int j = v0[1]; j <= v1[1]; ++j)
      for (int i = v0[0]; i <= v1[0]; ++i) n += r.view.blocked(i, j, k);
  return n;
}

TEST(FreeSpace, CountsTheBlockingVoxelsABoxMeets) {
  const int lo[3] = {3, 2, 1}, hi[3] = {45, 37, 20};
  for (const bool unknown_occludes : {true, false}) {
    RandomGrid r(0.03, 0.03, 7);
    r.view.unknown_occludes = unknown_occludes;
    const FreeSpace f = tableOf(r, lo, hi);
    ASSERT_FALSE(f.empty());
    EXPECT_GT(f.pad_m(), 0);
    EXPECT_LT(f.pad_m(), 1e-3 * r.g.resolution_m);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 1);
    int clear = 0, counted = 0, outside = 0;
    for (int n = 0; n < 20000; ++n) {
      double blo[3], bhi[3];
      for (int a = 0; a < 3; ++a) {
        // Voxel coordinates from 1 voxel outside the table to 1 inside its far side; every
        // other box has its faces exactly on voxel boundaries.
        const double span = hi[a] - lo[a] + 2;
        double x0 = lo[a] - 1 + span * u(rng), x1 = x0 + 6 * u(rng) * u(rng);
        if (n % 2) {
          x0 = std::round(x0);
          x1 = std::round(x1);
        }
        blo[a] = r.g.origin_m[a] + x0 * r.g.resolution_m;
        bhi[a] = r.g.origin_m[a] + x1 * r.g.resolution_m;
      }
      const int64_t got = f.blockingIn(blo, bhi);
      const int64_t inner = bruteCount(r, lo, hi, blo, bhi, 0);
      const int64_t outer = bruteCount(r, lo, hi, blo, bhi, 2 * f.pad_m());
      if (got < 0) {
        // Refused only where the padded box reaches out of the table.
        EXPECT_LT(outer, 0);
        ++outside;
        continue;
      }
      ASSERT_GE(inner, 0);
      // Every voxel the box meets, and none beyond the pad.
      EXPECT_GE(got, inner);
      EXPECT_LE(got, outer);
      EXPECT_EQ(f.boxClear(blo, bhi), got == 0);
      clear += got == 0;
      ++counted;
    }
    EXPECT_GT(clear, 1000);
    EXPECT_GT(counted - clear, 1000);
    EXPECT_GT(outside, 100);
  }
}

TEST(FreeSpace, EveryClearSegmentWalksClear) {
  const int lo[3] = {0, 0, 0}, hi[3] = {48, 40, 24};
  RandomGrid r(0.004, 0.004, 11);
  const FreeSpace f = tableOf(r, lo, hi);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  int clear = 0;
  for (int n = 0; n < 50000; ++n) {
    double a[3], b[3];
    for (int x = 0; x < 3; ++x) {
      a[x] = r.g.origin_m[x] + (1 + (r.g.size[x] - 2) * u(rng)) * r.g.resolution_m;
      b[x] = a[x] + (u(rng) - 0.5) * 0.6;
      // Half the segments run along voxel boundaries on one axis.
      if (n % 2 && x == n % 3)
        a[x] = b[x] = r.g.origin_m[x] + std::round((a[x] - r.g.origin_m[x]) / 0.05) * 0.05;
    }
    if (!f.segmentClear(a, b)) continue;
    ++clear;
    ASSERT_TRUE(kernels::segmentClear(r.view, a, b)) << n;
  }
  EXPECT_GT(clear, 5000);
}

// Runs of cells on the top faces of blocking voxels: a run FreeSpace calls clear has every
// occlusion segment (pairFrustum's ray, occlusionSegmentEnd) clear for the DDA; cameras below
// or level with the cells are never called clear.
TEST(FreeSpace, RunsCalledClearWalkClearForEveryCell) {
  const int lo[3] = {0, 0, 0}, hi[3] = {48, 40, 24};
  RandomGrid r(0.0, 0.0, 1);
  // A table top: layer 6 blocking over x 10..29, y 8..19; a few posts above it and some clutter.
  std::vector<uint64_t>& occ = r.occ;
  auto block = [&](int i, int j, int k) {
    occ[r.view.brickOf(i, j, k)] |= uint64_t{1} << kernels::OccupancyGridView::bitOf(i, j, k);
  };
  for (int j = 8; j < 20; ++j)
    for (int i = 10; i < 30; ++i) block(i, j, 6);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  for (int n = 0; n < 40; ++n)
    block(static_cast<int>(48 * u(rng)), static_cast<int>(40 * u(rng)),
          7 + static_cast<int>(15 * u(rng)));
  const FreeSpace f = tableOf(r, lo, hi);
  kernels::PairTest t;
  t.target_epsilon_m = 1e-3;
  const double top = r.g.origin_m[2] + 7 * r.g.resolution_m;
  int runs_clear = 0, refused_low = 0;
  for (int n = 0; n < 4000; ++n) {
    // A run along x of up to 12 cells at the top face's centres.
    const int j = 8 + static_cast<int>(12 * u(rng)), i0 = 10 + static_cast<int>(8 * u(rng));
    const int count = 1 + static_cast<int>(12 * u(rng));
    std::vector<std::array<double, 3>> cells;
    kernels::TargetRun run;
    run.count = count;
    for (int a = 0; a < 3; ++a) {
      run.lo[a] = INFINITY;
      run.hi[a] = -INFINITY;
    }
    for (int q = 0; q < count; ++q) {
      double p[3];
      r.point(i0 + q, j, 0, p);
      p[2] = static_cast<float>(top);  // the targets are floats
      cells.push_back({p[0], p[1], p[2]});
      for (int a = 0; a < 3; ++a) {
        run.lo[a] = std::min(run.lo[a], p[a]);
        run.hi[a] = std::max(run.hi[a], p[a]);
      }
    }
    double c[3];
    r.point(1 + 46 * u(rng), 1 + 38 * u(rng), 0, c);
    c[2] = top + (u(rng) - 0.2) * 0.6;  // a fifth of the cameras below the top
    const bool clear = f.runClear(t, c, run);
    if (c[2] - top < FreeSpace::kMinDrop_m) {
      EXPECT_FALSE(clear);
      ++refused_low;
      continue;
    }
    if (!clear) continue;
    ++runs_clear;
    for (const auto& cell : cells) {
      kernels::PairRay ray;
      for (int a = 0; a < 3; ++a) ray.v[a] = cell[a] - c[a];
      ray.distance_m = std::sqrt(ray.v[0] * ray.v[0] + ray.v[1] * ray.v[1] + ray.v[2] * ray.v[2]);
      double end[3];
      kernels::occlusionSegmentEnd(t, c, ray, end);
      ASSERT_TRUE(kernels::segmentClear(r.view, c, end)) << n;
      // The cell's own voxel is below the segment's end: it was left out of the box, not
      // found empty.
      EXPECT_GT(end[2], top);
    }
  }
  EXPECT_GT(runs_clear, 300);
  EXPECT_GT(refused_low, 300);
}

TEST(FreeSpace, ATableOverItsBudgetIsEmptyAndClearsNothing) {
  RandomGrid r(0.0, 0.0, 1);
  const int lo[3] = {0, 0, 0}, hi[3] = {48, 40, 24};
  const FreeSpace f(
      r.g, lo, hi, [](int, int, int, int n, uint8_t* out) { std::fill_n(out, n, 0); }, 1024);
  EXPECT_TRUE(f.empty());
  const double a[3] = {0, 0.5, 0.2}, b[3] = {0.1, 0.6, 0.3};
  EXPECT_FALSE(f.segmentClear(a, b));
  EXPECT_EQ(f.blockingIn(a, b), -1);
  const FreeSpace whole = tableOf(r, lo, hi);
  EXPECT_TRUE(whole.segmentClear(a, b));
}

TEST(FreeSpace, EnvironmentTurnsItOff) {
  {
    test::ScopedEnv off("VANTAGE_FREE_SPACE", "0");
    EXPECT_FALSE(FreeSpace::enabled());
  }
  test::ScopedEnv on("VANTAGE_FREE_SPACE", "1");
  EXPECT_TRUE(FreeSpace::enabled());
}

}  // namespace
}  // namespace vantage::densebake
