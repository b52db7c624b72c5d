#pragma once
// A random brick-packed occupancy grid for the walk tests (test_visibility_kernels.cpp,
// test_lockstep_walk.cpp): 48 × 40 × 24 voxels of 5 cm, and a view of the bricks
// [lo, lo + size) of it (the whole grid when size is 0), as the dense pipeline's tiles crop it.
#include <cstdint>
#include <random>
#include <vector>

#include "vantage/kernels/occupancy_view.h"

namespace vantage::test {

struct RandomGrid {
  kernels::GridGeometry g;
  std::vector<uint64_t> occ, unk;  ///< the block's words
  kernels::OccupancyGridView view;
  /// Each voxel of the block occupied with probability p_occ, else unknown with p_unk.
  RandomGrid(double p_occ, double p_unk, unsigned seed, const int lo[3] = nullptr,
             const int size[3] = nullptr) {
    g.origin_m[0] = -1.2;
    g.origin_m[1] = 0.4;
    g.origin_m[2] = -0.1;
    g.resolution_m = 0.05;
    g.size[0] = 48;
    g.size[1] = 40;
    g.size[2] = 24;
    view.grid = g;
    for (int a = 0; a < 3; ++a) {
      view.block_lo[a] = lo ? lo[a] : 0;
      view.block_size[a] = size ? size[a] : 0;
    }
    occ.assign(static_cast<size_t>(view.brickCount()), 0);
    unk.assign(occ.size(), 0);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    const int* b = view.block_lo;
    for (int k = 4 * b[2]; k < 4 * (b[2] + view.blockSize(2)); ++k)
      for (int j = 4 * b[1]; j < 4 * (b[1] + view.blockSize(1)); ++j)
        for (int i = 4 * b[0]; i < 4 * (b[0] + view.blockSize(0)); ++i) {
          const double x = u(rng);
          const uint64_t bit = uint64_t{1} << kernels::OccupancyGridView::bitOf(i, j, k);
          if (x < p_occ)
            occ[view.brickOf(i, j, k)] |= bit;
          else if (x < p_occ + p_unk)
            unk[view.brickOf(i, j, k)] |= bit;
        }
    view.occupied = occ.data();
    view.unknown = unk.data();
  }
  /// The point (metres) at voxel coordinates (i, j, k), voxel centres at whole numbers.
  void point(double i, double j, double k, double p[3]) const {
    const double c[3] = {i, j, k};
    for (int a = 0; a < 3; ++a) p[a] = g.origin_m[a] + (c[a] + 0.5) * g.resolution_m;
  }
};

}  // namespace vantage::test
