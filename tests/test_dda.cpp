// The 3D DDA against brute force: dense sampling of the segment finds the voxels it crosses.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "vantage/kernels/dda.h"

namespace vantage::kernels {
namespace {

using Cell = std::tuple<int, int, int>;

GridGeometry testGrid() {
  GridGeometry g;
  g.origin_m[0] = -1.0;
  g.origin_m[1] = -2.0;
  g.origin_m[2] = 0.0;
  g.resolution_m = 0.1;
  g.size[0] = 40;
  g.size[1] = 50;
  g.size[2] = 20;
  return g;
}

std::vector<Cell> walk(const GridGeometry& g, const double a[3], const double b[3], bool end) {
  std::vector<Cell> cells;
  walkSegment(g, a, b, end, [&](int32_t i, int32_t j, int32_t k, int64_t index) {
    EXPECT_EQ(index, g.index(i, j, k));
    cells.emplace_back(i, j, k);
    return true;
  });
  return cells;
}

TEST(Dda, AxisAlignedSegmentVisitsEveryVoxelOnce) {
  const GridGeometry g = testGrid();
  const double a[3] = {-0.95, -1.95, 0.05}, b[3] = {0.25, -1.95, 0.05};
  const auto cells = walk(g, a, b, true);
  ASSERT_EQ(cells.size(), 13u);  // x voxels 0..12
  for (int i = 0; i < 13; ++i) EXPECT_EQ(cells[i], Cell(i, 0, 0));
  EXPECT_EQ(walk(g, a, b, false).size(), 12u);  // without the end voxel
}

TEST(Dda, MatchesDenseSamplingOnRandomSegments) {
  const GridGeometry g = testGrid();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-0.99, 2.99), uy(-1.99, 2.99), uz(0.01, 1.99);
  for (int trial = 0; trial < 500; ++trial) {
    const double a[3] = {ux(rng), uy(rng), uz(rng)}, b[3] = {ux(rng), uy(rng), uz(rng)};
    const auto cells = walk(g, a, b, true);
    // Consecutive voxels are face neighbours and each voxel appears once.
    std::set<Cell> unique(cells.begin(), cells.end());
    ASSERT_EQ(unique.size(), cells.size());
    for (size_t n = 1; n < cells.size(); ++n) {
      const auto [i0, j0, k0] = cells[n - 1];
      const auto [i1, j1, k1] = cells[n];
      ASSERT_EQ(std::abs(i1 - i0) + std::abs(j1 - j0) + std::abs(k1 - k0), 1);
    }
    EXPECT_EQ(cells.front(), Cell(g.cellOf(0, a[0]), g.cellOf(1, a[1]), g.cellOf(2, a[2])));
    EXPECT_EQ(cells.back(), Cell(g.cellOf(0, b[0]), g.cellOf(1, b[1]), g.cellOf(2, b[2])));
    // Every voxel a dense sample lands in is visited (samples away from voxel corners).
    for (int s = 0; s <= 20000; ++s) {
      const double t = s / 20000.0;
      const double p[3] = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]),
                           a[2] + t * (b[2] - a[2])};
      const Cell c(g.cellOf(0, p[0]), g.cellOf(1, p[1]), g.cellOf(2, p[2]));
      ASSERT_TRUE(unique.count(c)) << "trial " << trial << " sample " << s;
    }
  }
}

TEST(Dda, StopsWhenTheVisitorSaysSoAndWhenLeavingTheGrid) {
  const GridGeometry g = testGrid();
  const double a[3] = {-0.95, -1.95, 0.05}, b[3] = {2.95, -1.95, 0.05};
  int visited = 0;
  const WalkEnd e = walkSegment(g, a, b, true, [&](int32_t i, int32_t, int32_t, int64_t) {
    ++visited;
    return i < 5;
  });
  EXPECT_EQ(e, WalkEnd::kStopped);
  EXPECT_EQ(visited, 6);
  const double far[3] = {9.0, -1.95, 0.05};
  EXPECT_EQ(walk(g, a, far, true).size(), 40u);
  EXPECT_EQ(walkSegment(g, a, far, true, [](int32_t, int32_t, int32_t, int64_t) { return true; }),
            WalkEnd::kLeftGrid);
  const double outside[3] = {-5, 0, 0};
  EXPECT_EQ(
      walkSegment(g, outside, a, true, [](int32_t, int32_t, int32_t, int64_t) { return true; }),
      WalkEnd::kLeftGrid);
}

}  // namespace
}  // namespace vantage::kernels
