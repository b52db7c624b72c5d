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
/// kernels::segmentClear's, bit for bit. With AVX2 but not AVX-512 the same loop runs in four
/// lanes of AVX2 registers, each segment's start computed by kernels::ddaBegin itself. Without
/// either (another CPU, or another architecture) the same calls run the scalar walk.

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

/// How many lanes the lock-step walk runs in on this CPU: 8 (AVX-512 F and DQ), 4 (AVX2), 0
/// (neither: segmentsClear walks one segment at a time). VANTAGE_DDA_LOCKSTEP in the environment
/// overrides it: 0 turns the walk off, 4 takes the AVX2 walk on a CPU with AVX-512 (benchmarks,
/// tests).
int lockstepLanes();

/// Whether this CPU runs the lock-step walk (lockstepLanes() > 0).
inline bool lockstepAvailable() { return lockstepLanes() > 0; }

/// Whether this CPU can run the walk in `lanes` lanes (8, 4, or 0: the scalar walk), whatever
/// the environment says.
bool lockstepRuns(int lanes);

/// clear[i] = kernels::segmentClear(view, segs[i].a, segs[i].b) for i < n. `bits` is
/// BlockingBits::of(view); as for segmentClear, every segment must stay inside the view's block.
/// `lanes`: 8 or 4 walks in that many lanes, 0 runs the scalar walk (what a CPU without AVX2
/// runs), −1 lockstepLanes(). Throws std::invalid_argument for lanes this CPU cannot run.
void segmentsClear(const kernels::OccupancyGridView& view, const BlockingBits& bits,
                   const WalkSegment* segs, int64_t n, uint8_t* clear, int lanes = -1);

}  // namespace vantage::densebake
