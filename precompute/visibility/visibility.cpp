// Which container cells each viewpoint sees (paper §4.1): the dispatcher over the backends
// (backends.h; one file each) and what the target-centric ones share.
#include "vantage/precompute/visibility.h"

#include <chrono>
#include <cmath>
#include <numeric>

#include "backends.h"
#include "vantage/core/error.h"

namespace vantage {

namespace visibility {

CsrPattern assemble(Rows& rows, int64_t cols) {
  CsrPattern v;
  v.rows = static_cast<int64_t>(rows.size());
  v.cols = cols;
  v.indptr.assign(rows.size() + 1, 0);
  for (size_t r = 0; r < rows.size(); ++r)
    v.indptr[r + 1] = v.indptr[r] + static_cast<int64_t>(rows[r].size());
  v.indices.reserve(static_cast<size_t>(v.indptr.back()));
  for (auto& row : rows) {
    v.indices.insert(v.indices.end(), row.begin(), row.end());
    std::vector<int32_t>().swap(row);
  }
  return v;
}

std::unique_ptr<RayScene> faceScene(const Job& job, double* setup_s) {
  const auto t0 = std::chrono::steady_clock::now();
  const QuadMesh faces = exposedFaces(job.map, job.options.unknown_occludes);
  if (faces.quads.empty()) throw Error("the map has no surfaces to cast rays against");
  auto scene = std::make_unique<RayScene>(faces);
  *setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return scene;
}

void frustumCandidates(const Job& job, const double c[3], Candidates* out) {
  out->clear();
  const double reach2 = job.test.reach_m * job.test.reach_m;
  for (const auto& b : job.boxes) {
    if (kernels::boxDistance2(b, c[0], c[1]) > reach2) continue;
    for (int64_t t = b.first; t < b.first + b.count; ++t) {
      const auto& tp = job.targets.points[t];
      const double x[3] = {tp[0], tp[1], tp[2]};
      kernels::PairRay ray;
      const uint64_t mask = kernels::pairFrustum(job.test, c, x, &ray);
      if (!mask) continue;
      out->cell.push_back(static_cast<int32_t>(t));
      out->mask.push_back(mask);
      out->ray.push_back(ray);
    }
  }
}

}  // namespace visibility

std::vector<kernels::CameraAxes> orientationAxes(const Viewpoints& vps, const BakeOptions& opt) {
  std::vector<kernels::CameraAxes> axes;
  for (int o = 0; o < vps.orientations(); ++o)
    axes.push_back(kernels::cameraAxes(vps.yaw_rad[o],
                                       opt.camera_pitch_down_deg * M_PI / 180.0 + vps.tilt_rad[o]));
  return axes;
}

kernels::PairTest pairTest(const BakeOptions& opt, const std::vector<kernels::CameraAxes>& axes) {
  kernels::PairTest t;
  t.camera = opt.camera;
  t.axes = axes.data();
  t.orientations = static_cast<int32_t>(axes.size());
  t.sin_incidence = std::sin(opt.min_incidence_deg * M_PI / 180.0);
  t.target_epsilon_m = visibility::kTargetEpsilon_m;
  t.reach_m = kernels::maxSeeingDistance(opt.camera);
  return t;
}

CsrPattern computeVisibility(const VoxelMap& map, const Targets& targets, const Viewpoints& vps,
                             const BakeOptions& opt, VisibilityStats* stats,
                             const VisibilityRequest& request) {
  std::string why;
  if (!opt.isValid(&why)) throw Error("invalid bake options: " + why);
  const auto t0 = std::chrono::steady_clock::now();
  visibility::Job job{map,
                      targets,
                      vps,
                      opt,
                      {},
                      {},
                      {},
                      targetBoxes(targets),
                      request.cast_rays,
                      request.progress};
  if (request.only_positions) {
    job.work = *request.only_positions;
  } else {
    job.work.resize(vps.positions.size());
    std::iota(job.work.begin(), job.work.end(), int64_t{0});
  }
  job.axes = orientationAxes(vps, opt);
  job.test = pairTest(opt, job.axes);

  CsrPattern v;
  switch (opt.backend) {
    case Backend::kEmbree:
      v = visibility::embreeTargetCentric(job, stats);
      break;
    case Backend::kEmbreePixel:
      v = visibility::embreePixel(job, stats);
      break;
    case Backend::kReference:
      v = visibility::referenceCastRay(job, stats);
      break;
    case Backend::kCpuDda:
    case Backend::kCuda:
      v = visibility::densePipeline(job, stats);
      break;
  }
  if (stats)
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return v;
}

}  // namespace vantage
