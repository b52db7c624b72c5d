#pragma once
/// @file visibility.h
/// The per-pair visibility test shared by the CPU DDA backend (and, later, the GPU): a dense
/// bit grid of blocking voxels, and "is the segment from the camera to a target point clear?".
/// Header-only, allocation-free.

#include <cstdint>

#include "vantage/kernels/camera.h"
#include "vantage/kernels/dda.h"
#include "vantage/kernels/grid_view.h"
#include "vantage/kernels/host_device.h"

namespace vantage::kernels {

/// Blocking voxels (occupied, and unknown where unknown occludes), one bit each, x fastest,
/// over `grid`. Outside the grid counts as blocking when `outside_blocks`.
struct BlockingGridView {
  GridGeometry grid;
  const uint64_t* bits = nullptr;
  bool outside_blocks = true;

  VANTAGE_HOST_DEVICE bool blocked(int64_t index) const {
    return (bits[index >> 6] >> (index & 63)) & 1u;
  }
};

/// Whether the segment from `a` to `b` (metres) crosses no blocking voxel, the voxel holding `b`
/// included (callers end the segment just short of the target's surface, so that voxel is the
/// one in front of the target, e.g. an object standing on it).
VANTAGE_HOST_DEVICE inline bool segmentClear(const BlockingGridView& v, const double a[3],
                                             const double b[3]) {
  bool clear = true;
  const WalkEnd end = walkSegment(v.grid, a, b, true, [&](int32_t, int32_t, int32_t, int64_t idx) {
    if (v.blocked(idx)) {
      clear = false;
      return false;
    }
    return true;
  });
  if (end == WalkEnd::kLeftGrid && v.outside_blocks) return false;
  return clear;
}

/// Bit o set when orientation o's frustum holds the target (offset v from the camera centre)
/// and the camera is at least asin(sin_incidence) above the target's horizontal surface.
VANTAGE_HOST_DEVICE inline uint64_t frustumMask(const PinholeCamera& cam, const CameraAxes* axes,
                                                int orientations, const double v[3],
                                                double sin_incidence) {
  const double d2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  if (-v[2] < sin_incidence * sqrt(d2)) return 0;  // grazing, or seen from below
  uint64_t mask = 0;
  for (int o = 0; o < orientations; ++o)
    if (inFrustum(cam, axes[o], v)) mask |= uint64_t{1} << o;
  return mask;
}

}  // namespace vantage::kernels
