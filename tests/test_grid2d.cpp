// erodeByDisk (core/grid2d.h) against its definition: every non-free cell clears the cells of the
// robot's disk around it (offsets within radius_m, centre to centre), the scatter written out
// here cell by cell, on random masks of several densities, shapes and radii.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "vantage/core/grid2d.h"

namespace vantage {
namespace {

std::vector<uint8_t> scatterErosion(const std::vector<uint8_t>& free, int w, int h, double cell_m,
                                    double radius_m) {
  const int rad = static_cast<int>(std::ceil(radius_m / cell_m));
  std::vector<uint8_t> out = free;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      if (free[static_cast<size_t>(j) * w + i]) continue;
      for (int dj = -rad; dj <= rad; ++dj)
        for (int di = -rad; di <= rad; ++di) {
          if (std::hypot(di * cell_m, dj * cell_m) > radius_m + 1e-9) continue;
          const int a = i + di, b = j + dj;
          if (a >= 0 && b >= 0 && a < w && b < h) out[static_cast<size_t>(b) * w + a] = 0;
        }
    }
  return out;
}

TEST(Grid2d, ErodeByDiskIsEachNonFreeCellsDiskCleared) {
  std::mt19937 rng(3);
  int64_t kept = 0, cleared = 0;
  for (const double density : {0.02, 0.3, 0.9})
    for (const auto& [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {1, 17}, {23, 1}, {61, 47}})
      for (const double cell : {0.05, 0.1})
        for (const double radius : {0.0, 0.05, 0.1, 0.17, 0.2, 0.3, 0.45}) {
          std::bernoulli_distribution blocked(density);
          std::vector<uint8_t> free(static_cast<size_t>(w) * h);
          for (auto& f : free) f = blocked(rng) ? 0 : 1;
          const auto want = scatterErosion(free, w, h, cell, radius);
          ASSERT_EQ(erodeByDisk(free, w, h, cell, radius), want)
              << w << "x" << h << ", density " << density << ", cell " << cell << ", radius "
              << radius;
          for (size_t n = 0; n < free.size(); ++n) {
            kept += want[n];
            cleared += free[n] && !want[n];
          }
        }
  EXPECT_GT(kept, 1000);
  EXPECT_GT(cleared, 1000);
}

}  // namespace
}  // namespace vantage
