#pragma once
/// @file free_space.h
/// Empty-space skipping for occlusion segments: a summed-volume table of a grid's blocking
/// voxels over a box of it. It tells in eight reads that a box of space holds no blocking voxel,
/// and from that, that every occlusion segment from a camera centre to a run of container cells
/// is clear, so that none of them is walked. Exact: it answers "clear" only where no blocking
/// voxel comes within a pad of the segments, and the DDA walks only voxels a segment meets, so
/// cpu-dda's batched pass gives the same V with it and without it. (In front of Embree it did not
/// pay: bench/results/bake_speed.md.)

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "vantage/kernels/grid_view.h"
#include "vantage/kernels/visibility.h"

namespace vantage::densebake {

class FreeSpace {
 public:
  /// The most bytes a table may take; a larger box gets an empty table (nothing skipped).
  static constexpr size_t kMaxBytes = size_t{256} << 20;

  /// Knows nothing clear.
  FreeSpace() = default;
  /// Over the voxels [lo, hi) of `grid` (clamped to it). row(j, k, i0, n, out) writes whether
  /// voxels (i0 .. i0 + n − 1, j, k) block, one byte each (0 or 1); it is called from several
  /// threads at once. Empty when the table would take more than max_bytes.
  FreeSpace(const kernels::GridGeometry& grid, const int lo[3], const int hi[3],
            const std::function<void(int j, int k, int i0, int n, uint8_t* out)>& row,
            size_t max_bytes = kMaxBytes);

  bool empty() const { return sum_.empty(); }

  /// Whether the box [lo, hi] (m), padded by pad_m() on every side, lies inside the table and
  /// meets no blocking voxel's closed cube.
  bool boxClear(const double lo[3], const double hi[3]) const;
  /// Whether every occlusion segment (kernels::occlusionSegmentEnd) from c to a cell of `run`
  /// meets no blocking voxel. Only where the camera is above every cell of the run by at
  /// least kMinDrop_m: the segments then end above the cells' top faces, so voxels whose tops
  /// lie at or below the lowest end cannot block them, and the box of c and the run's cells
  /// from that end up is tested. False, conservatively, everywhere else.
  bool runClear(const kernels::PairTest& t, const double c[3],
                const kernels::TargetRun& run) const {
    return runBlocking(t, c, run) == 0;
  }
  /// runClear's box's blocking voxels: 0 clear, −1 not known (outside the table, or the camera
  /// not above the run).
  int64_t runBlocking(const kernels::PairTest& t, const double c[3],
                      const kernels::TargetRun& run) const;
  /// The blocking voxels that meet the padded box [lo, hi]; −1 when it leaves the table.
  int64_t blockingIn(const double lo[3], const double hi[3]) const;
  /// Whether the segment a → b meets no blocking voxel: the box of its two ends is clear.
  bool segmentClear(const double a[3], const double b[3]) const;

  /// The margin a clear box keeps from every blocking voxel: a voxel touching the box's side
  /// counts, and float-rounded coordinates on a map this large stay on their side.
  double pad_m() const { return pad_m_; }
  static constexpr double kMinDrop_m = 0.02;

  /// False when VANTAGE_FREE_SPACE=0 is in the environment (read on every call: benchmarks
  /// and tests compare the backends with and without skipping in one process).
  static bool enabled();

 private:
  int64_t at(int i, int j, int k) const {
    return (static_cast<int64_t>(k) * (n_[1] + 1) + j) * (n_[0] + 1) + i;
  }
  int lo_[3] = {0, 0, 0}, n_[3] = {0, 0, 0};
  double pad_m_ = 0;
  double inv_r_ = 0;
  /// The table's first corner, moved out by the pad: (c − low_) / r is the voxel of a box's low
  /// side c in the table, (c − high_) / r of its high side.
  double low_[3] = {0, 0, 0}, high_[3] = {0, 0, 0};
  std::vector<int32_t> sum_;  ///< sum_[at(i, j, k)]: blocking voxels below (i, j, k) in the box
};

}  // namespace vantage::densebake
