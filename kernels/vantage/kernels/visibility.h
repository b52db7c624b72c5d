#pragma once
/// @file visibility.h
/// The visibility tests shared by the cpu-dda and cuda backends: walking a segment through the
/// occupancy grid to its first blocking voxel, the per-orientation visibility of one (camera
/// position, container cell) pair, and the pixel-ray variant (what one depth pixel sees).
/// Header-only, allocation-free.

#include <cmath>
#include <cstdint>

#include "vantage/kernels/camera.h"
#include "vantage/kernels/dda.h"
#include "vantage/kernels/grid_view.h"
#include "vantage/kernels/host_device.h"
#include "vantage/kernels/occupancy_view.h"

namespace vantage::kernels {

/// How a segment walk through the occupancy grid ended.
enum class SegmentEnd : uint8_t {
  kClear,     ///< no blocking voxel up to the segment's end (its voxel included)
  kBlocked,   ///< a blocking voxel was found (see `hit`)
  kLeftGrid,  ///< the segment left the grid, or starts outside it, before anything blocked
};

/// Walks the segment a → b (metres) in order and stops at its first blocking voxel, written to
/// hit[3] (voxel indices): Amanatides–Woo over the voxels (ddaBegin), each tested against the
/// blocking word of its brick, which is reloaded only when the walk crosses into another brick.
/// The voxel holding `b` is tested too. The loop keeps its state in scalars, not the DdaWalk's
/// arrays: indexing them by the stepped axis chains every step through memory (1.5x slower
/// on the CPU). Skipping empty bricks was measured too, and did not pay: crossing a brick costs
/// as much as crossing a voxel, and about a third of a ray's bricks are not empty.
VANTAGE_HOST_DEVICE inline SegmentEnd firstBlockingVoxel(const OccupancyGridView& v,
                                                         const double a[3], const double b[3],
                                                         int32_t hit[3]) {
  DdaWalk w;
  if (!ddaBegin(v.grid, a, b, &w)) return SegmentEnd::kLeftGrid;
  const int32_t bx = v.blockSize(0), by = v.blockSize(1);
  const int64_t brick_x = w.step[0], brick_y = static_cast<int64_t>(w.step[1]) * bx,
                brick_z = static_cast<int64_t>(w.step[2]) * bx * by;
  const int32_t sx = w.step[0], sy = w.step[1], sz = w.step[2];
  const int32_t ex = w.end[0], ey = w.end[1], ez = w.end[2];
  const double dx = w.t_delta[0], dy = w.t_delta[1], dz = w.t_delta[2];
  int32_t cx = w.cell[0], cy = w.cell[1], cz = w.cell[2];
  int32_t lx = cx & 3, ly = cy & 3, lz = cz & 3;  // position inside the brick
  double tx = w.t_max[0], ty = w.t_max[1], tz = w.t_max[2];
  int64_t brick = v.brickOf(cx, cy, cz);
  uint64_t word = v.blockingWord(brick);
  for (int32_t remaining = w.remaining;; --remaining) {
    if ((word >> ((lz << 4) | (ly << 2) | lx)) & 1u) {
      hit[0] = cx;
      hit[1] = cy;
      hit[2] = cz;
      return SegmentEnd::kBlocked;
    }
    if (remaining == 0) break;
    // The axis whose next boundary comes first (the lowest on ties, as ddaStep); an axis at its
    // end voxel has t = DBL_MAX.
    if (tx <= ty && tx <= tz) {
      cx += sx;
      lx += sx;
      tx = cx == ex ? DBL_MAX : tx + dx;
      if (lx & ~3) {
        lx &= 3;
        brick += brick_x;
        word = v.blockingWord(brick);
      }
    } else if (ty <= tz) {
      cy += sy;
      ly += sy;
      ty = cy == ey ? DBL_MAX : ty + dy;
      if (ly & ~3) {
        ly &= 3;
        brick += brick_y;
        word = v.blockingWord(brick);
      }
    } else {
      cz += sz;
      lz += sz;
      tz = cz == ez ? DBL_MAX : tz + dz;
      if (lz & ~3) {
        lz &= 3;
        brick += brick_z;
        word = v.blockingWord(brick);
      }
    }
  }
  return w.leaves ? SegmentEnd::kLeftGrid : SegmentEnd::kClear;
}

/// Whether the segment a → b crosses no blocking voxel, the voxel holding `b` included (callers
/// end the segment just short of the target's surface, so that voxel is the one in front of the
/// target, e.g. an object standing on it). Leaving the grid blocks when unknown occludes.
VANTAGE_HOST_DEVICE inline bool segmentClear(const OccupancyGridView& v, const double a[3],
                                             const double b[3]) {
  int32_t hit[3];
  const SegmentEnd e = firstBlockingVoxel(v, a, b, hit);
  return e == SegmentEnd::kClear || (e == SegmentEnd::kLeftGrid && !v.unknown_occludes);
}

/// Bit o set when orientation o's frustum holds the target (offset v from the camera centre)
/// and the camera is at least asin(sin_incidence) above the target's horizontal surface.
/// Only the orientations in `candidates` are tested (boxFrustumMask rules the others out).
VANTAGE_HOST_DEVICE inline uint64_t frustumMask(const PinholeCamera& cam, const CameraAxes* axes,
                                                int orientations, const double v[3],
                                                double sin_incidence,
                                                uint64_t candidates = ~uint64_t{0}) {
  const double d2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  // Grazing, or seen from below: -v_z < sin_incidence·|v|, squared (no square root per pair).
  if (-v[2] < 0.0 || v[2] * v[2] < sin_incidence * sin_incidence * d2) return 0;
  if (orientations < 64) candidates &= (uint64_t{1} << orientations) - 1;
  uint64_t mask = 0;
  for (uint64_t m = candidates; m; m &= m - 1) {
    const int o = lowestBit(m);
    if (inFrustum(cam, axes[o], v)) mask |= uint64_t{1} << o;
  }
  return mask;
}

/// The orientations whose frustum may hold a point of the box [lo, hi] (offsets from the camera
/// centre, metres): bit o is cleared only when the whole box lies outside one of orientation o's
/// six planes (near, far, the four image sides) by more than `margin_m`, so no point inside it
/// can pass inFrustum. A conservative cull: it never clears a bit inFrustum would set for a
/// point of the box (the margin absorbs the two tests' different rounding). Only the
/// orientations in `candidates` are tested.
VANTAGE_HOST_DEVICE inline uint64_t boxFrustumMask(const PinholeCamera& cam, const CameraAxes* axes,
                                                   int orientations, const double lo[3],
                                                   const double hi[3], double margin_m = 1e-6,
                                                   uint64_t candidates = ~uint64_t{0}) {
  const double mid[3] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  const double half[3] = {0.5 * (hi[0] - lo[0]), 0.5 * (hi[1] - lo[1]), 0.5 * (hi[2] - lo[2])};
  // The largest value of n·v over the box.
  auto top = [&](const double n[3]) {
    return n[0] * mid[0] + n[1] * mid[1] + n[2] * mid[2] + fabs(n[0]) * half[0] +
           fabs(n[1]) * half[1] + fabs(n[2]) * half[2];
  };
  // Image sides in the form n·v >= 0 (x >= left·z, x < right·z; the same for y).
  const double left = -0.5 - cam.cx_px, right = cam.width_px - 0.5 - cam.cx_px;
  const double up = -0.5 - cam.cy_px, down = cam.height_px - 0.5 - cam.cy_px;
  if (orientations < 64) candidates &= (uint64_t{1} << orientations) - 1;
  uint64_t mask = 0;
  for (uint64_t m = candidates; m; m &= m - 1) {
    const int o = lowestBit(m);
    const CameraAxes& a = axes[o];
    const double fwd[3] = {a.forward[0], a.forward[1], a.forward[2]};
    const double back[3] = {-a.forward[0], -a.forward[1], -a.forward[2]};
    double sides[4][3];
    for (int i = 0; i < 3; ++i) {
      sides[0][i] = cam.fx_px * a.right[i] - left * a.forward[i];
      sides[1][i] = right * a.forward[i] - cam.fx_px * a.right[i];
      sides[2][i] = cam.fy_px * a.down[i] - up * a.forward[i];
      sides[3][i] = down * a.forward[i] - cam.fy_px * a.down[i];
    }
    bool outside = top(fwd) < cam.min_range_m - margin_m || -top(back) > cam.max_range_m + margin_m;
    // The side planes' coefficients are in pixels per metre: scale the margin alike.
    for (int s = 0; s < 4 && !outside; ++s) {
      const double scale = fabs(sides[s][0]) + fabs(sides[s][1]) + fabs(sides[s][2]);
      outside = top(sides[s]) < -margin_m * scale;
    }
    if (!outside) mask |= uint64_t{1} << o;
  }
  return mask;
}

/// What decides whether a camera sees a container cell.
struct PairTest {
  PinholeCamera camera;
  const CameraAxes* axes = nullptr;  ///< per orientation (at most 64)
  int32_t orientations = 0;
  double sin_incidence = 0.0;      ///< sine of the smallest angle above the cell's surface
  double target_epsilon_m = 1e-3;  ///< the occlusion segment stops this short of the cell
  double reach_m = 0.0;            ///< maxSeeingDistance(camera): farther cells are never seen
};

/// The frustum half of the pair test: bit o set when orientation o's frustum holds the target at
/// `target` (its top-face centre) seen from the camera centre `c`, within the depth range and
/// above the incidence limit. `ray` receives the offset from `c` to the target and its length;
/// the occlusion segment runs from `c` towards the target and stops target_epsilon_m short of
/// it. Every backend runs this test; they differ only in how they test that segment.
struct PairRay {
  double v[3];        ///< target − camera centre (m)
  double distance_m;  ///< |v|
};
/// `candidates` limits the orientations tested (boxFrustumMask of a box holding the target).
VANTAGE_HOST_DEVICE inline uint64_t pairFrustum(const PairTest& t, const double c[3],
                                                const double target[3], PairRay* ray,
                                                uint64_t candidates = ~uint64_t{0}) {
  const double v[3] = {target[0] - c[0], target[1] - c[1], target[2] - c[2]};
  const double d2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  if (d2 > t.reach_m * t.reach_m || d2 < t.camera.min_range_m * t.camera.min_range_m) return 0;
  const uint64_t mask =
      frustumMask(t.camera, t.axes, t.orientations, v, t.sin_incidence, candidates);
  if (!mask) return 0;
  for (int a = 0; a < 3; ++a) ray->v[a] = v[a];
  ray->distance_m = sqrt(d2);
  return mask;
}

/// Where the occlusion segment from the camera centre `c` along `ray` ends: target_epsilon_m
/// short of the target.
VANTAGE_HOST_DEVICE inline void occlusionSegmentEnd(const PairTest& t, const double c[3],
                                                    const PairRay& ray, double end[3]) {
  const double d = ray.distance_m, f = (d - t.target_epsilon_m) / d;
  for (int a = 0; a < 3; ++a) end[a] = c[a] + f * ray.v[a];
}

/// Per-yaw visibility of one (camera position, container cell) pair: pairFrustum, then the
/// segment to the cell walked through the bit grid. One occlusion walk serves every
/// orientation. `*cast` tells whether the walk was needed.
VANTAGE_HOST_DEVICE inline uint64_t pairVisibility(const PairTest& t, const OccupancyGridView& grid,
                                                   const double c[3], const double target[3],
                                                   bool* cast) {
  PairRay ray;
  const uint64_t mask = pairFrustum(t, c, target, &ray);
  *cast = mask != 0;
  if (!mask) return 0;
  double end[3];
  occlusionSegmentEnd(t, c, ray, end);
  return segmentClear(grid, c, end) ? mask : 0;
}

/// Container cells [first, first + count) and their xy bounding box (for the reach test).
struct TargetBox {
  int64_t first = 0, count = 0;
  float min_x = 0, min_y = 0, max_x = 0, max_y = 0;
};

/// Squared xy distance from (x, y) to the box (0 inside): a box farther than PairTest::reach_m
/// holds no cell the camera can see.
VANTAGE_HOST_DEVICE inline double boxDistance2(const TargetBox& b, double x, double y) {
  const double dx = fmax(fmax(double(b.min_x) - x, 0.0), x - double(b.max_x));
  const double dy = fmax(fmax(double(b.min_y) - y, 0.0), y - double(b.max_y));
  return dx * dx + dy * dy;
}

/// A run of consecutive container cells [first, first + count) of one box and the bounds of
/// their top-face centres: the frustum stage culls a run as a whole (runCandidates) before it
/// tests its cells one by one.
struct TargetRun {
  int64_t first = 0, count = 0;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
};

/// The most cells a run holds (consecutive cells of a container lie side by side).
constexpr int64_t kTargetRunCells = 32;

/// The orientations of `candidates` that may see some cell of run r from the camera centre c:
/// 0 when every cell is beyond the reach or nearer than the minimum range, else
/// boxFrustumMask of the run's bounds (padded by pad_m for float-rounded coordinates).
VANTAGE_HOST_DEVICE inline uint64_t runCandidates(const PairTest& t, const double c[3],
                                                  const TargetRun& r,
                                                  uint64_t candidates = ~uint64_t{0},
                                                  double pad_m = 1e-3) {
  double lo[3], hi[3], near2 = 0, far2 = 0;
  for (int a = 0; a < 3; ++a) {
    lo[a] = r.lo[a] - pad_m - c[a];
    hi[a] = r.hi[a] + pad_m - c[a];
    const double near = fmax(fmax(lo[a], -hi[a]), 0.0);
    const double far = fmax(fabs(lo[a]), fabs(hi[a]));
    near2 += near * near;
    far2 += far * far;
  }
  if (near2 > t.reach_m * t.reach_m || far2 < t.camera.min_range_m * t.camera.min_range_m) return 0;
  return boxFrustumMask(t.camera, t.axes, t.orientations, lo, hi, 1e-6, candidates);
}

/// What one pixel ray hits: the first blocking voxel, the ray parameter (metres) where it enters
/// it, and the axis of the face it enters through (2 with a downward ray = a top face).
struct PixelHit {
  int32_t voxel[3] = {-1, -1, -1};
  double t_m = 0.0;
  int32_t face_axis = -1;
};

/// The pixel-ray variant: casts the ray from `origin` along unit `dir` up to `max_t_m`.
/// @return kBlocked with `hit` filled, kClear (nothing within max_t_m) or kLeftGrid.
VANTAGE_HOST_DEVICE inline SegmentEnd castPixelRay(const OccupancyGridView& v,
                                                   const double origin[3], const double dir[3],
                                                   double max_t_m, PixelHit* hit) {
  const double b[3] = {origin[0] + max_t_m * dir[0], origin[1] + max_t_m * dir[1],
                       origin[2] + max_t_m * dir[2]};
  const SegmentEnd e = firstBlockingVoxel(v, origin, b, hit->voxel);
  if (e != SegmentEnd::kBlocked) return e;
  // Entry point: the largest near-slab parameter of the hit voxel's box.
  hit->t_m = 0.0;
  hit->face_axis = -1;
  for (int ax = 0; ax < 3; ++ax) {
    if (dir[ax] == 0.0) continue;
    const double lo = v.grid.origin_m[ax] + hit->voxel[ax] * v.grid.resolution_m;
    const double near = dir[ax] > 0.0 ? lo : lo + v.grid.resolution_m;
    const double t = (near - origin[ax]) / dir[ax];
    if (t > hit->t_m) {
      hit->t_m = t;
      hit->face_axis = ax;
    }
  }
  return e;
}

}  // namespace vantage::kernels
