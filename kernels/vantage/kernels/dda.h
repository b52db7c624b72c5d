#pragma once
/// @file dda.h
/// Amanatides & Woo's 3D DDA ("A Fast Voxel Traversal Algorithm for Ray Tracing", 1987) over a
/// GridGeometry: visits, in order, every voxel a segment passes through. Header-only and
/// allocation-free; the visitor decides what to do with each voxel and may stop the walk.

#include <cfloat>
#include <cmath>
#include <cstdint>

#include "vantage/kernels/grid_view.h"
#include "vantage/kernels/host_device.h"

namespace vantage::kernels {

/// Why a traversal ended.
enum class WalkEnd : uint8_t {
  kReachedEnd,   ///< the segment's end voxel was reached (and visited only if include_end)
  kStopped,      ///< the visitor returned false
  kLeftGrid,     ///< the segment left the grid (or never entered it)
};

/// Walks the voxels of the segment from `a` to `b` (metres, grid frame).
/// Starts at the voxel holding `a` (which must be inside the grid, else kLeftGrid without a visit).
/// @param[in] include_end whether the voxel holding `b` is passed to the visitor.
/// @param[in] visit       callable `bool(int32_t i, int32_t j, int32_t k)`; return false to stop.
/// @return how the walk ended.
template <typename Visitor>
VANTAGE_HOST_DEVICE WalkEnd walkSegment(const GridGeometry& g, const double a[3],
                                        const double b[3], bool include_end, Visitor&& visit) {
  int32_t cell[3], end[3], step[3];
  double t_max[3], t_delta[3];
  double d[3];
  for (int ax = 0; ax < 3; ++ax) {
    cell[ax] = g.cellOf(ax, a[ax]);
    end[ax] = g.cellOf(ax, b[ax]);
    d[ax] = b[ax] - a[ax];
  }
  if (!g.contains(cell[0], cell[1], cell[2])) return WalkEnd::kLeftGrid;
  for (int ax = 0; ax < 3; ++ax) {
    if (d[ax] > 0.0) {
      step[ax] = 1;
      const double boundary = g.origin_m[ax] + (cell[ax] + 1) * g.resolution_m;
      t_max[ax] = (boundary - a[ax]) / d[ax];
      t_delta[ax] = g.resolution_m / d[ax];
    } else if (d[ax] < 0.0) {
      step[ax] = -1;
      const double boundary = g.origin_m[ax] + cell[ax] * g.resolution_m;
      t_max[ax] = (boundary - a[ax]) / d[ax];
      t_delta[ax] = -g.resolution_m / d[ax];
    } else {
      step[ax] = 0;
      t_max[ax] = DBL_MAX;
      t_delta[ax] = DBL_MAX;
    }
  }
  // Upper bound on steps guards against float round-off walking past the end voxel.
  const int64_t max_steps = static_cast<int64_t>(fabs(static_cast<double>(end[0] - cell[0]))) +
                            static_cast<int64_t>(fabs(static_cast<double>(end[1] - cell[1]))) +
                            static_cast<int64_t>(fabs(static_cast<double>(end[2] - cell[2])));
  for (int64_t n = 0;; ++n) {
    const bool at_end = (cell[0] == end[0] && cell[1] == end[1] && cell[2] == end[2]) ||
                        n >= max_steps;
    if (at_end) {
      if (include_end && !visit(cell[0], cell[1], cell[2])) return WalkEnd::kStopped;
      return WalkEnd::kReachedEnd;
    }
    if (!visit(cell[0], cell[1], cell[2])) return WalkEnd::kStopped;
    int ax = 0;
    if (t_max[1] < t_max[ax]) ax = 1;
    if (t_max[2] < t_max[ax]) ax = 2;
    cell[ax] += step[ax];
    t_max[ax] += t_delta[ax];
    if (!g.contains(cell[0], cell[1], cell[2])) return WalkEnd::kLeftGrid;
  }
}

}  // namespace vantage::kernels
