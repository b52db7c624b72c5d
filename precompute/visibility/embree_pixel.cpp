// embree-pixel: pixel-centric. Every (pixel_step-th) pixel ray of each view, cast with Embree
// against the map's exposed voxel faces; a ray that lands on a container cell's top face within
// the depth range and above the incidence limit marks that cell seen. What the sensor does.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "backends.h"
#include "vantage/core/error.h"
#include "vantage/precompute/ray_scene.h"

namespace vantage::visibility {

namespace {

struct Scratch {
  std::vector<float> org, dir, t_hit;
  std::vector<uint32_t> stamp;  ///< per target: the view that last marked it
  uint32_t epoch = 0;
};

/// The target whose top face the ray (c, d) hits at distance t, or -1.
int32_t targetHit(const Job& job, const std::vector<std::pair<int64_t, int32_t>>& by_voxel,
                  const double c[3], const double d[3], double t) {
  const auto& g = job.map.grid();
  const double hit[3] = {c[0] + t * d[0], c[1] + t * d[1], c[2] + t * d[2]};
  const int32_t i = g.cellOf(0, hit[0] + 1e-4 * d[0]), j = g.cellOf(1, hit[1] + 1e-4 * d[1]),
                k = g.cellOf(2, hit[2] + 1e-4 * d[2]);
  if (!g.contains(i, j, k)) return -1;
  const double top = g.origin_m[2] + (k + 1) * g.resolution_m;
  if (std::abs(hit[2] - top) > 1e-3) return -1;  // a side face, not the top
  const int64_t idx = g.index(i, j, k);
  auto it = std::lower_bound(by_voxel.begin(), by_voxel.end(), std::make_pair(idx, int32_t{-1}));
  return it == by_voxel.end() || it->first != idx ? -1 : it->second;
}

}  // namespace

CsrPattern embreePixel(const Job& job, VisibilityStats* stats) {
  double setup_s = 0;
  int64_t face_count = 0;
  const std::unique_ptr<RayScene> faces = faceScene(job, &setup_s, &face_count);
  const RayScene& scene = *faces;
  // Target index by voxel index.
  std::vector<std::pair<int64_t, int32_t>> by_voxel;
  for (size_t t = 0; t < job.targets.voxel.size(); ++t)
    by_voxel.emplace_back(job.targets.voxel[t], static_cast<int32_t>(t));
  std::sort(by_voxel.begin(), by_voxel.end());
  const kernels::PinholeCamera& cam = job.options.camera;
  const int O = job.orientations(), step = job.options.pixel_step;
  const size_t M = job.targets.points.size();
  Counters counters;
  counters.faces = face_count;
  Rows rows(job.vps.positions.size(), O);
  forEachPosition<Scratch>(job, [&](int64_t p, Scratch& s) {
    double c[3];
    job.camera(p, c);
    if (s.stamp.size() != M) s.stamp.assign(M, 0);
    for (int o = 0; o < O; ++o) {
      ++s.epoch;
      s.org.clear();
      s.dir.clear();
      for (int v = step / 2; v < cam.height_px; v += step)
        for (int u = step / 2; u < cam.width_px; u += step) {
          double d[3];
          kernels::pixelRay(cam, job.axes[o], u, v, d);
          for (int a = 0; a < 3; ++a) {
            s.org.push_back(static_cast<float>(c[a]));
            s.dir.push_back(static_cast<float>(d[a]));
          }
        }
      const int n = static_cast<int>(s.dir.size() / 3);
      s.t_hit.resize(n);
      // Rays are cast to the far corner distance; depth is checked per hit below.
      counters.timed([&] {
        scene.intersect(s.org.data(), s.dir.data(), n, static_cast<float>(job.test.reach_m),
                        s.t_hit.data());
      });
      counters.rays += n;
      std::vector<int32_t>& row = rows.at[p];  // row p·O + o starts at its end
      const size_t begin = row.size();
      const double* fwd = job.axes[o].forward;
      for (int q = 0; q < n; ++q) {
        const float t = s.t_hit[q];
        if (!std::isfinite(t)) continue;
        const double d[3] = {s.dir[3 * q], s.dir[3 * q + 1], s.dir[3 * q + 2]};
        const double depth = t * (d[0] * fwd[0] + d[1] * fwd[1] + d[2] * fwd[2]);
        if (depth < cam.min_range_m || depth > cam.max_range_m || -d[2] < job.test.sin_incidence)
          continue;
        const int32_t target = targetHit(job, by_voxel, c, d, t);
        if (target < 0 || s.stamp[target] == s.epoch) continue;
        s.stamp[target] = s.epoch;
        row.push_back(target);
      }
      std::sort(row.begin() + static_cast<std::ptrdiff_t>(begin), row.end());
      rows.counts[p * O + o] = static_cast<int64_t>(row.size() - begin);
    }
  });
  counters.fill(stats, setup_s);
  return assemble(rows, static_cast<int64_t>(M));
}

}  // namespace vantage::visibility
