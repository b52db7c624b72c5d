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

/// The state of one Amanatides–Woo traversal: the current voxel, the voxel it ends in, and per
/// axis the segment parameter of the next voxel boundary (infinite once the axis has reached its
/// end voxel, so that round-off never steps past it).
struct DdaWalk {
  int32_t cell[3], end[3], step[3];
  double t_max[3], t_delta[3];
  int64_t index;      ///< g.index(cell)
  int64_t stride[3];  ///< index change of one step along each axis
  int32_t remaining;  ///< steps left to the end voxel
  bool leaves;        ///< the segment leaves the grid (end = the last voxel inside)
};

/// Starts the walk of segment a → b (metres, grid frame) at the voxel holding `a`.
/// @return false when `a` lies outside the grid.
VANTAGE_HOST_DEVICE inline bool ddaBegin(const GridGeometry& g, const double a[3],
                                         const double b[3], DdaWalk* w) {
  double d[3];
  double t_exit = 1.0;  // segment parameter where it leaves the grid box
  for (int ax = 0; ax < 3; ++ax) {
    w->cell[ax] = g.cellOf(ax, a[ax]);
    d[ax] = b[ax] - a[ax];
    if (w->cell[ax] < 0 || w->cell[ax] >= g.size[ax]) return false;
    const double lo = g.origin_m[ax], hi = g.origin_m[ax] + g.size[ax] * g.resolution_m;
    if (d[ax] > 0.0 && b[ax] >= hi) t_exit = fmin(t_exit, (hi - a[ax]) / d[ax]);
    if (d[ax] < 0.0 && b[ax] < lo) t_exit = fmin(t_exit, (lo - a[ax]) / d[ax]);
  }
  w->leaves = t_exit < 1.0;
  for (int ax = 0; ax < 3; ++ax) {
    // The end voxel: b's (b may lie exactly on the grid's upper face), or where the segment
    // leaves the grid, clamped inside.
    const double p = w->leaves ? a[ax] + t_exit * d[ax] : b[ax];
    const int32_t e = g.cellOf(ax, p);
    w->end[ax] = e < 0 ? 0 : (e >= g.size[ax] ? g.size[ax] - 1 : e);
    if (d[ax] > 0.0) {
      w->step[ax] = 1;
      w->t_max[ax] = (g.origin_m[ax] + (w->cell[ax] + 1) * g.resolution_m - a[ax]) / d[ax];
      w->t_delta[ax] = g.resolution_m / d[ax];
    } else if (d[ax] < 0.0) {
      w->step[ax] = -1;
      w->t_max[ax] = (g.origin_m[ax] + w->cell[ax] * g.resolution_m - a[ax]) / d[ax];
      w->t_delta[ax] = -g.resolution_m / d[ax];
    } else {
      w->step[ax] = 0;
      w->t_delta[ax] = DBL_MAX;
    }
    // Round-off must not carry an axis past its end voxel.
    if ((w->end[ax] - w->cell[ax]) * w->step[ax] < 0 ||
        (w->step[ax] == 0 && w->end[ax] != w->cell[ax]))
      w->end[ax] = w->cell[ax];
    if (w->end[ax] == w->cell[ax]) w->t_max[ax] = DBL_MAX;
  }
  w->stride[0] = w->step[0];
  w->stride[1] = static_cast<int64_t>(w->step[1]) * g.size[0];
  w->stride[2] = static_cast<int64_t>(w->step[2]) * g.size[0] * g.size[1];
  w->index = g.index(w->cell[0], w->cell[1], w->cell[2]);
  w->remaining = (w->end[0] - w->cell[0]) * w->step[0] + (w->end[1] - w->cell[1]) * w->step[1] +
                 (w->end[2] - w->cell[2]) * w->step[2];
  return true;
}

/// One step to the next voxel (call only while remaining > 0). @return the axis stepped along.
VANTAGE_HOST_DEVICE inline int ddaStep(DdaWalk* w) {
  // The axis whose next boundary comes first (the lowest axis on ties).
  const double* t = w->t_max;
  const int ax = t[0] <= t[1] ? (t[0] <= t[2] ? 0 : 2) : (t[1] <= t[2] ? 1 : 2);
  w->cell[ax] += w->step[ax];
  w->index += w->stride[ax];
  w->t_max[ax] = w->cell[ax] == w->end[ax] ? DBL_MAX : w->t_max[ax] + w->t_delta[ax];
  --w->remaining;
  return ax;
}

/// Walks the voxels of the segment from `a` to `b` (metres, grid frame).
/// Starts at the voxel holding `a`, which must be inside the grid (else kLeftGrid, no visit).
/// @param[in] include_end whether the voxel holding `b` is passed to the visitor (when `b` lies
///                        outside the grid, the walk visits up to the last voxel inside).
/// @param[in] visit       callable `bool(int32_t i, int32_t j, int32_t k, int64_t index)` with
///                        index = g.index(i, j, k); return false to stop.
/// @return how the walk ended.
template <typename Visitor>
VANTAGE_HOST_DEVICE WalkEnd walkSegment(const GridGeometry& g, const double a[3], const double b[3],
                                        bool include_end, Visitor&& visit) {
  DdaWalk w;
  if (!ddaBegin(g, a, b, &w)) return WalkEnd::kLeftGrid;
  for (; w.remaining > 0; ddaStep(&w))
    if (!visit(w.cell[0], w.cell[1], w.cell[2], w.index)) return WalkEnd::kStopped;
  if (w.leaves) {
    if (!visit(w.cell[0], w.cell[1], w.cell[2], w.index)) return WalkEnd::kStopped;
    return WalkEnd::kLeftGrid;
  }
  if (include_end && !visit(w.cell[0], w.cell[1], w.cell[2], w.index)) return WalkEnd::kStopped;
  return WalkEnd::kReachedEnd;
}

}  // namespace vantage::kernels
