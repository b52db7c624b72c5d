#pragma once
/// @file pair_passes.h
/// The bodies of the count and fill passes, one call per thread n: written once, run by the CPU
/// executor (problem.cpp, a thread pool) and the CUDA executor (cuda/executor.cu, a grid-stride
/// loop). Raw pointers only; the buffers live in host or device memory.

#include <cstdint>

#include "vantage/kernels/host_device.h"
#include "vantage/kernels/occupancy_view.h"
#include "vantage/kernels/visibility.h"

namespace vantage::densebake {

/// One tile's inputs as the passes see them.
struct TileView {
  kernels::OccupancyGridView grid;
  kernels::PairTest test;          ///< test.axes points to `orientations` CameraAxes
  const float* cameras = nullptr;  ///< 3 per tile position
  const float* targets = nullptr;  ///< 3 per tile target
  const int32_t* item_position = nullptr;
  const int64_t* item_first_target = nullptr;
  const int64_t* item_offset = nullptr;  ///< items + 1
  int64_t items = 0, threads = 0;
};

VANTAGE_HOST_DEVICE inline unsigned long long atomicAddU64(unsigned long long* p,
                                                           unsigned long long v) {
#if defined(__CUDA_ARCH__)
  return atomicAdd(p, v);
#else
  return __atomic_fetch_add(p, v, __ATOMIC_RELAXED);
#endif
}

/// The work item owning thread n: the last item with offset[item] <= n (a binary search; a CPU
/// thread walking consecutive n advances its item instead).
VANTAGE_HOST_DEVICE inline int64_t itemOf(const TileView& v, int64_t n) {
  int64_t lo = 0, hi = v.items;  // offset[lo] <= n < offset[hi]
  while (hi - lo > 1) {
    const int64_t mid = lo + (hi - lo) / 2;
    if (v.item_offset[mid] <= n)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

/// The pair of thread n of work item `item` (itemOf(v, n)): its tile position and target.
VANTAGE_HOST_DEVICE inline void pairOf(const TileView& v, int64_t n, int64_t item,
                                       int32_t* position, int32_t* target) {
  *position = v.item_position[item];
  *target = static_cast<int32_t>(v.item_first_target[item] + (n - v.item_offset[item]));
}

/// The camera centre and target of thread n's pair (position p, target t).
VANTAGE_HOST_DEVICE inline void pairPoints(const TileView& v, int32_t p, int32_t t, double c[3],
                                           double x[3]) {
  for (int a = 0; a < 3; ++a) {
    c[a] = v.cameras[3 * p + a];
    x[a] = v.targets[3 * t + a];
  }
}

/// One count per set bit of `mask` in the row counts of position p (row = p · O + o).
VANTAGE_HOST_DEVICE inline void countRows(const TileView& v, int32_t p, uint64_t mask,
                                          unsigned long long* row_counts) {
  for (uint64_t m = mask; m; m &= m - 1) {
    int o = 0;
    while (!((m >> o) & 1u)) ++o;
    atomicAddU64(&row_counts[static_cast<int64_t>(p) * v.test.orientations + o], 1ull);
  }
}

/// Count pass: masks[n] = which orientations see thread n's pair; one count per set bit in the
/// row counts. @return whether an occlusion walk was cast.
template <typename Mask>
VANTAGE_HOST_DEVICE inline bool countPair(const TileView& v, int64_t n, int64_t item, Mask* masks,
                                          unsigned long long* row_counts) {
  int32_t p, t;
  pairOf(v, n, item, &p, &t);
  double c[3], x[3];
  pairPoints(v, p, t, c, x);
  bool cast = false;
  const uint64_t mask = kernels::pairVisibility(v.test, v.grid, c, x, &cast);
  masks[n] = static_cast<Mask>(mask);
  countRows(v, p, mask, row_counts);
  return cast;
}

/// Fill pass: thread n's target into each row its mask names, at the row's cursor (cursor
/// starts as the row pointers). Rows come out unsorted; a sort pass follows.
template <typename Mask>
VANTAGE_HOST_DEVICE inline void fillPair(const TileView& v, int64_t n, int64_t item,
                                         const Mask* masks, unsigned long long* cursor,
                                         int32_t* indices) {
  const uint64_t mask = masks[n];
  if (!mask) return;
  int32_t p, t;
  pairOf(v, n, item, &p, &t);
  for (uint64_t m = mask; m; m &= m - 1) {
    int o = 0;
    while (!((m >> o) & 1u)) ++o;
    const unsigned long long slot =
        atomicAddU64(&cursor[static_cast<int64_t>(p) * v.test.orientations + o], 1ull);
    indices[slot] = t;
  }
}

}  // namespace vantage::densebake
