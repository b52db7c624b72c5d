// Dense surface voxelisation with the exact triangle/box overlap test of Akenine-Möller
// ("Fast 3D Triangle-Box Overlap Testing", 2001): separating axes of the box faces, the triangle
// normal and the nine edge cross products.
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/core/memory.h"
#include "vantage/precompute/map_builder.h"

namespace vantage {

namespace {

using V3 = Eigen::Vector3d;

bool axisSeparates(const V3& axis, const V3& v0, const V3& v1, const V3& v2, const V3& h) {
  const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
  const double r =
      h.x() * std::abs(axis.x()) + h.y() * std::abs(axis.y()) + h.z() * std::abs(axis.z());
  return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
}

/// Whether the triangle (a, b, c) overlaps the box centred at the origin with half sizes h.
bool triangleOverlapsBox(const V3& a, const V3& b, const V3& c, const V3& h) {
  const V3 e[3] = {b - a, c - b, a - c};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      V3 axis = V3::Zero();
      axis[j] = 1;
      axis = axis.cross(e[i]);
      if (axis.squaredNorm() > 1e-30 && axisSeparates(axis, a, b, c, h)) return false;
    }
  for (int j = 0; j < 3; ++j) {
    if (std::min({a[j], b[j], c[j]}) > h[j] || std::max({a[j], b[j], c[j]}) < -h[j]) return false;
  }
  const V3 n = e[0].cross(e[1]);
  if (n.squaredNorm() < 1e-30) return true;  // degenerate: the bbox test above decides
  const double d = n.dot(a);
  const double r = h.x() * std::abs(n.x()) + h.y() * std::abs(n.y()) + h.z() * std::abs(n.z());
  return std::abs(d) <= r;
}

}  // namespace

kernels::GridGeometry gridForWorld(const World& world, double resolution_m, double margin_m) {
  Aabb b = world.bounds();
  for (const auto& p : world.planes) {
    Eigen::Vector3d q =
        b.empty() ? Eigen::Vector3d(0, 0, p.z_m) : Eigen::Vector3d(b.min.x(), b.min.y(), p.z_m);
    b.extend(q);
  }
  kernels::GridGeometry g;
  g.resolution_m = resolution_m;
  if (b.empty()) return g;
  // Sizes in doubles first: a world kilometres wide (or a model posed far away) must give a
  // clear refusal, not an overflowed int or std::bad_alloc.
  double lo[3], n[3], voxels = 1;
  for (int a = 0; a < 3; ++a) {
    // The plane of a floor must get the voxel layer below it too.
    lo[a] = std::floor((b.min[a] - margin_m - (a == 2 ? resolution_m : 0.0)) / resolution_m);
    const double hi = std::ceil((b.max[a] + margin_m) / resolution_m);
    n[a] = std::max(1.0, hi - lo[a]);
    voxels *= n[a];
  }
  std::ostringstream what;
  what.precision(4);
  what << "the map's grid (" << n[0] << " x " << n[1] << " x " << n[2] << " voxels of "
       << resolution_m << " m, for a world of " << b.max.x() - b.min.x() << " x "
       << b.max.y() - b.min.y() << " x " << b.max.z() - b.min.z() << " m)";
  const char* fix =
      "map a smaller region (bounds: objects far from the rest are outliers) or a coarser "
      "resolution_m";
  if (n[0] > 2e9 || n[1] > 2e9 || n[2] > 2e9)
    throw Error(what.str() + " is too large to index; " + fix, {"bounds", "resolution_m"});
  for (int a = 0; a < 2; ++a)
    if (b.max[a] - b.min[a] > kMaxWorldExtentM)
      throw Error(what.str() + " is wider than the " +
                      std::to_string(static_cast<int>(kMaxWorldExtentM)) +
                      " m a side vantage maps; " + fix,
                  {"bounds", "resolution_m"});
  if (voxels > kMaxDenseVoxels)
    throw Error(what.str() + " holds more than the " +
                    std::to_string(static_cast<int64_t>(kMaxDenseVoxels / 1e6)) +
                    " M voxels a map may have; " + fix,
                {"bounds", "resolution_m"});
  // The surface grid (1 byte a voxel), the carved map (2 bits) and the scan's scratch.
  checkMemory(voxels * 2.0, what.str(), fix, {"bounds", "resolution_m"});
  for (int a = 0; a < 3; ++a) {
    g.origin_m[a] = lo[a] * resolution_m;
    g.size[a] = static_cast<int32_t>(n[a]);
  }
  return g;
}

std::vector<uint8_t> voxelizeSurfaces(const World& world, const kernels::GridGeometry& g) {
  std::vector<uint8_t> grid(static_cast<size_t>(g.voxelCount()), 0);
  // Touching a voxel's face is not overlapping it, and each triangle is nudged a hair towards
  // the inside of its solid (against its outward normal): a floor whose top is at z = 0 fills the
  // layer below 0 only, the voxel a ray hitting that top from above ends in. The 10 µm margins
  // are above float round-off of vertex coordinates up to ~100 m.
  const double shrink = 1e-5;
  const V3 h = V3::Constant(g.resolution_m / 2 - shrink);
  const auto& M = world.mesh;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, M.triangles.size(), 1024),
                    [&](const tbb::blocked_range<size_t>& range) {
                      for (size_t t = range.begin(); t != range.end(); ++t) {
                        V3 p[3];
                        for (int k = 0; k < 3; ++k) {
                          const auto& v = M.vertices[M.triangles[t][k]];
                          p[k] = V3(v[0], v[1], v[2]);
                        }
                        const V3 n = (p[1] - p[0]).cross(p[2] - p[0]);
                        if (n.squaredNorm() > 0) {
                          const V3 nudge = n.normalized() * (2 * shrink);
                          for (auto& q : p) q -= nudge;
                        }
                        int32_t lo[3], hi[3];
                        for (int a = 0; a < 3; ++a) {
                          const double mn = std::min({p[0][a], p[1][a], p[2][a]});
                          const double mx = std::max({p[0][a], p[1][a], p[2][a]});
                          lo[a] = std::max(0, g.cellOf(a, mn + shrink));
                          hi[a] = std::min(g.size[a] - 1, g.cellOf(a, mx - shrink));
                        }
                        for (int32_t k = lo[2]; k <= hi[2]; ++k)
                          for (int32_t j = lo[1]; j <= hi[1]; ++j)
                            for (int32_t i = lo[0]; i <= hi[0]; ++i) {
                              const V3 c(g.centreOf(0, i), g.centreOf(1, j), g.centreOf(2, k));
                              if (!triangleOverlapsBox(p[0] - c, p[1] - c, p[2] - c, h)) continue;
                              std::atomic_ref<uint8_t>(grid[static_cast<size_t>(g.index(i, j, k))])
                                  .store(1, std::memory_order_relaxed);
                            }
                      }
                    });
  for (const auto& plane : world.planes) {
    const int32_t k = g.cellOf(2, plane.z_m - shrink);
    if (k < 0 || k >= g.size[2]) continue;
    for (int32_t j = 0; j < g.size[1]; ++j)
      for (int32_t i = 0; i < g.size[0]; ++i) grid[static_cast<size_t>(g.index(i, j, k))] = 1;
  }
  return grid;
}

}  // namespace vantage
