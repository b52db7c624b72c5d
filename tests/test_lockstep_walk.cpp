// The cpu-dda backend's lock-step occlusion walk (densebake/lockstep_walk.h) against the scalar
// walk it replaces, kernels::segmentClear (itself checked voxel by voxel in
// test_visibility_kernels.cpp): random grids, random and degenerate segments, unknown space
// blocking or not, and a block of bricks cropped out of the grid as the tiles use.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "random_grid.h"
#include "vantage/densebake/lockstep_walk.h"
#include "vantage/kernels/visibility.h"

namespace vantage::densebake {
namespace {

using kernels::OccupancyGridView;
using test::RandomGrid;

TEST(LockstepWalk, BlockingBitsHoldTheViewsBlockingVoxels) {
  const int lo[3] = {2, 1, 1}, size[3] = {7, 5, 4};
  for (const bool unknown_occludes : {true, false}) {
    RandomGrid r(0.2, 0.2, 5, lo, size);
    r.view.unknown_occludes = unknown_occludes;
    const BlockingBits bits = BlockingBits::of(r.view);
    EXPECT_EQ(bits.size[0], 28);
    EXPECT_EQ(bits.lo[1], 4);
    int64_t set = 0;
    for (int k = 4; k < 20; ++k)
      for (int j = 4; j < 24; ++j)
        for (int i = 8; i < 36; ++i) {
          const int64_t at = ((k - 4) * bits.size[1] + (j - 4)) * bits.size[0] + (i - 8);
          const bool bit = (bits.words[static_cast<size_t>(at >> 6)] >> (at & 63)) & 1u;
          ASSERT_EQ(bit, r.view.blocked(i, j, k)) << i << " " << j << " " << k;
          set += bit;
        }
    EXPECT_GT(set, unknown_occludes ? 3000 : 1500);
  }
}

TEST(LockstepWalk, AnswersAsTheScalarWalkOnRandomSegments) {
  std::vector<int> lane_counts;  // each walk this CPU runs
  for (const int lanes : {8, 4})
    if (lockstepRuns(lanes)) lane_counts.push_back(lanes);
  if (lane_counts.empty())
    GTEST_SKIP() << "this CPU has neither AVX-512 nor AVX2: segmentsClear runs the scalar walk, "
                    "which this test would compare with itself";
  if (!lockstepRuns(8))
    std::cout << "this CPU has no AVX-512: the 8-lane walk is not checked here, the 4-lane (AVX2) "
                 "one is\n";
  struct Case {
    int lo[3], size[3];
  };
  // The whole grid, and a crop: bricks x 2..9, y 1..8, z 0..5 (segments stay inside it).
  for (const Case& cs : {Case{{0, 0, 0}, {0, 0, 0}}, Case{{2, 1, 0}, {8, 8, 6}}})
    for (const bool unknown_occludes : {true, false}) {
      RandomGrid r(0.01, 0.01, unknown_occludes ? 3 : 4, cs.lo, cs.size);
      r.view.unknown_occludes = unknown_occludes;
      const BlockingBits bits = BlockingBits::of(r.view);
      // Voxel coordinates the segments may use: inside the block (a crop) or the grid, with a
      // margin outside the grid when the block is the whole grid (segments that leave it).
      double lo[3], hi[3];
      for (int a = 0; a < 3; ++a) {
        const bool crop = cs.size[a] > 0;
        lo[a] = crop ? 4 * cs.lo[a] : -6;
        hi[a] = crop ? 4 * (cs.lo[a] + cs.size[a]) - 1 : r.g.size[a] + 5;
      }
      std::mt19937 rng(21);
      std::uniform_real_distribution<double> u(0, 1);
      std::vector<WalkSegment> segs;
      auto coord = [&](int a) { return lo[a] + (hi[a] - lo[a]) * u(rng) - 0.5; };
      for (int n = 0; n < 20000; ++n) {
        WalkSegment s;
        double a[3], b[3];
        for (int ax = 0; ax < 3; ++ax) {
          a[ax] = coord(ax);
          b[ax] = coord(ax);
        }
        switch (n % 8) {  // degenerate ones: axis-parallel, on voxel boundaries, zero length
          case 1:
            b[1] = a[1], b[2] = a[2];
            break;
          case 2:
            b[0] = a[0];
            break;
          case 3:
            for (int ax = 0; ax < 3; ++ax)
              a[ax] = std::round(a[ax]) - 0.5, b[ax] = std::round(b[ax]);
            break;
          case 4:
            b[0] = a[0], b[1] = a[1], b[2] = a[2];
            break;
          default:
            break;
        }
        r.point(a[0], a[1], a[2], s.a);
        r.point(b[0], b[1], b[2], s.b);
        segs.push_back(s);
      }
      std::vector<uint8_t> scalar(segs.size(), 7);
      segmentsClear(r.view, bits, segs.data(), static_cast<int64_t>(segs.size()), scalar.data(), 0);
      int64_t clear = 0;
      for (size_t n = 0; n < segs.size(); ++n) {
        const bool want = kernels::segmentClear(r.view, segs[n].a, segs[n].b);
        ASSERT_EQ(scalar[n], want) << "segment " << n;
        clear += want;
      }
      for (const int lanes : lane_counts) {
        SCOPED_TRACE(std::to_string(lanes) + " lanes");
        std::vector<uint8_t> lockstep(segs.size(), 7);
        segmentsClear(r.view, bits, segs.data(), static_cast<int64_t>(segs.size()), lockstep.data(),
                      lanes);
        for (size_t n = 0; n < segs.size(); ++n)
          ASSERT_EQ(lockstep[n], scalar[n]) << "segment " << n << " (case " << n % 8 << ")";
        // Fewer segments than lanes, and none.
        std::fill(lockstep.begin(), lockstep.end(), 7);
        segmentsClear(r.view, bits, segs.data(), 3, lockstep.data(), lanes);
        for (int n = 0; n < 3; ++n) EXPECT_EQ(lockstep[n], scalar[n]);
        EXPECT_EQ(lockstep[3], 7);
        segmentsClear(r.view, bits, segs.data(), 0, lockstep.data(), lanes);
      }
      // Both answers are exercised.
      EXPECT_GT(clear, 2000);
      EXPECT_GT(static_cast<int64_t>(segs.size()) - clear, 2000);
    }
}

TEST(LockstepWalk, RefusesLaneCountsThisCpuCannotRun) {
  const int lo[3] = {0, 0, 0}, size[3] = {0, 0, 0};
  RandomGrid r(0.1, 0.1, 2, lo, size);
  const BlockingBits bits = BlockingBits::of(r.view);
  uint8_t clear = 7;
  EXPECT_THROW(segmentsClear(r.view, bits, nullptr, 0, &clear, 3), std::invalid_argument);
  EXPECT_TRUE(lockstepRuns(0));
  EXPECT_FALSE(lockstepRuns(16));
  EXPECT_TRUE(lockstepLanes() == 0 || lockstepRuns(lockstepLanes()));
}

}  // namespace
}  // namespace vantage::densebake
