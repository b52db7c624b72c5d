#pragma once
/// @file lockstep_walk.h
/// The cpu-dda backend's occlusion walks, eight segments at a time: the Amanatides–Woo steps of
/// kernels::firstBlockingVoxel, each in one lane of AVX-512 registers, over a plain bit grid
/// (one bit per voxel, x fastest) instead of the 4³ bricks. A lane whose segment ends (blocked,
/// or at its end voxel) takes the next segment at once, so the lanes stay busy until the queue
/// runs dry. Every lane performs the scalar walk's own double additions and comparisons in the
/// scalar walk's order, and each segment's start (the voxel, the boundary parameters, the end
/// voxel) is kernels::ddaBegin's arithmetic done eight lanes at a time; the file is compiled
/// without floating-point contraction (no fused multiply-add): each answer is
/// kernels::segmentClear's, bit for bit. Without AVX-512 (another CPU, or another architecture)
/// the same calls run the scalar walk.

#include <cstdint>
#include <vector>

#include "vantage/kernels/occupancy_view.h"

namespace vantage::densebake {

/// An occlusion segment a → b (metres, grid frame).
struct WalkSegment {
  double a[3], b[3];
};

/// The blocking voxels of an OccupancyGridView's block as one bit per voxel: bit
/// ((k · ny + j) · nx + i) of `words`, voxel (i, j, k) counted from the block's first voxel.
struct BlockingBits {
  int32_t lo[3] = {0, 0, 0};    ///< the block's first voxel (grid voxel indices)
  int64_t size[3] = {0, 0, 0};  ///< voxels per axis
  std::vector<uint64_t> words;
  /// Occupied voxels, and unknown ones where the view says unknown occludes.
  static BlockingBits of(const kernels::OccupancyGridView& view);
};

/// Whether this CPU runs the lock-step walk (AVX-512 F and DQ); false: segmentsClear walks one
/// segment at a time. VANTAGE_DDA_LOCKSTEP=0 in the environment turns it off (for benchmarks).
bool lockstepAvailable();

/// clear[i] = kernels::segmentClear(view, segs[i].a, segs[i].b) for i < n. `bits` is
/// BlockingBits::of(view); as for segmentClear, every segment must stay inside the view's block.
/// `lockstep` false runs the scalar walk (what a CPU without AVX-512 runs).
void segmentsClear(const kernels::OccupancyGridView& view, const BlockingBits& bits,
                   const WalkSegment* segs, int64_t n, uint8_t* clear, bool lockstep = true);

}  // namespace vantage::densebake
