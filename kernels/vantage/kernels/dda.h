#pragma once
/// @file dda.h
/// Amanatides & Woo's 3D DDA ("A Fast Voxel Traversal Algorithm for Ray Tracing", 1987) over a
/// GridGeometry: visits, in order, every voxel a segment passes through. Header-only and
/// allocation-free; the visitor decides what to do with each voxel and may stop the walk.
/// The segment is clipped to the grid first, so the loop needs no bounds checks, and the voxel's
/// linear index is carried along for the visitor.

#include <cfloat>
#include <cmath>
#include <cstdint>

#include "vantage/kernels/grid_view.h"
#include "vantage/kernels/host_device.h"

namespace vantage::kernels {

/// Why a traversal ended.
enum class WalkEnd : uint8_t {
  kReachedEnd,  ///< the segment's end voxel was reached (and visited only if include_end)
  kStopped,     ///< the visitor returned false
  kLeftGrid,    ///< the segment left the grid (its last voxel inside was visited), or the start
                ///< lies outside the grid (nothing visited)
};

/// Walks the voxels of the segment from `a` to `b` (metres, grid frame).
/// Starts at the voxel holding `a`, which must be inside the grid (else kLeftGrid, no visit).
/// @param[in] include_end whether the voxel holding `b` is passed to the visitor (when `b` lies
///                        outside the grid, the walk visits up to the last voxel inside).
/// @param[in] visit       callable `bool(int32_t i, int32_t j, int32_t k, int64_t index)` with
///                        index = g.index(i, j, k); return false to stop.
/// @return how the walk ended.
template <typename Visitor>
VANTAGE_HOST_DEVICE WalkEnd walkSegment(const GridGeometry& g, const double a[3],
                                        const double b[3], bool include_end, Visitor&& visit) {
  int32_t cell[3], end[3], step[3];
  double t_max[3], t_delta[3], d[3];
  double t_exit = 1.0;  // segment parameter where it leaves the grid box
  for (int ax = 0; ax < 3; ++ax) {
    cell[ax] = g.cellOf(ax, a[ax]);
    d[ax] = b[ax] - a[ax];
    if (cell[ax] < 0 || cell[ax] >= g.size[ax]) return WalkEnd::kLeftGrid;
    const double lo = g.origin_m[ax], hi = g.origin_m[ax] + g.size[ax] * g.resolution_m;
    if (d[ax] > 0.0 && b[ax] >= hi) t_exit = fmin(t_exit, (hi - a[ax]) / d[ax]);
    if (d[ax] < 0.0 && b[ax] < lo) t_exit = fmin(t_exit, (lo - a[ax]) / d[ax]);
  }
  const bool leaves = t_exit < 1.0;
  for (int ax = 0; ax < 3; ++ax) {
    if (leaves) {
      // The last voxel inside: the one holding the exit point, nudged back inside.
      const double p = a[ax] + t_exit * d[ax];
      int32_t e = g.cellOf(ax, p);
      e = e < 0 ? 0 : (e >= g.size[ax] ? g.size[ax] - 1 : e);
      end[ax] = e;
    } else {
      end[ax] = g.cellOf(ax, b[ax]);
    }
    if (d[ax] > 0.0) {
      step[ax] = 1;
      t_max[ax] = (g.origin_m[ax] + (cell[ax] + 1) * g.resolution_m - a[ax]) / d[ax];
      t_delta[ax] = g.resolution_m / d[ax];
    } else if (d[ax] < 0.0) {
      step[ax] = -1;
      t_max[ax] = (g.origin_m[ax] + cell[ax] * g.resolution_m - a[ax]) / d[ax];
      t_delta[ax] = -g.resolution_m / d[ax];
    } else {
      step[ax] = 0;
      t_max[ax] = DBL_MAX;
      t_delta[ax] = DBL_MAX;
    }
    // Round-off must not carry an axis past its end voxel (or out of the grid).
    if ((end[ax] - cell[ax]) * step[ax] < 0 || (step[ax] == 0 && end[ax] != cell[ax]))
      end[ax] = cell[ax];
  }
  const int64_t stride[3] = {1, g.size[0], static_cast<int64_t>(g.size[0]) * g.size[1]};
  int64_t index = g.index(cell[0], cell[1], cell[2]);
  int32_t remaining = (end[0] - cell[0]) * step[0] + (end[1] - cell[1]) * step[1] +
                      (end[2] - cell[2]) * step[2];
  for (; remaining > 0; --remaining) {
    if (!visit(cell[0], cell[1], cell[2], index)) return WalkEnd::kStopped;
    // The axis whose next boundary comes first, among those not yet at their end voxel.
    int ax = -1;
    double best = DBL_MAX;
    for (int c = 0; c < 3; ++c)
      if (cell[c] != end[c] && (ax < 0 || t_max[c] < best)) {
        ax = c;
        best = t_max[c];
      }
    cell[ax] += step[ax];
    index += step[ax] * stride[ax];
    t_max[ax] += t_delta[ax];
  }
  if (leaves) {
    if (!visit(cell[0], cell[1], cell[2], index)) return WalkEnd::kStopped;
    return WalkEnd::kLeftGrid;
  }
  if (include_end && !visit(cell[0], cell[1], cell[2], index)) return WalkEnd::kStopped;
  return WalkEnd::kReachedEnd;
}

}  // namespace vantage::kernels
