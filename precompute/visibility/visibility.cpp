// Which container cells each viewpoint sees (paper §4.1): the dispatcher over the backends
// (backends.h; one file each) and what the target-centric ones share.
#include "vantage/precompute/visibility.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "backends.h"
#include "vantage/core/error.h"
#include "vantage/densebake/pair_frusta.h"
#include "vantage/densebake/problem.h"

namespace vantage {

namespace visibility {

CsrPattern assemble(Rows& rows, int64_t cols) {
  CsrPattern v;
  v.rows = static_cast<int64_t>(rows.counts.size());
  v.cols = cols;
  v.indptr.assign(rows.counts.size() + 1, 0);
  for (size_t r = 0; r < rows.counts.size(); ++r) v.indptr[r + 1] = v.indptr[r] + rows.counts[r];
  v.indices.resize(static_cast<size_t>(v.indptr.back()));
  tbb::parallel_for(size_t{0}, rows.at.size(), [&](size_t p) {
    std::vector<int32_t>& at = rows.at[p];
    std::copy(at.begin(), at.end(), v.indices.begin() + v.indptr[p * rows.O]);
    std::vector<int32_t>().swap(at);
  });
  return v;
}

std::unique_ptr<RayScene> faceScene(const Job& job, double* setup_s, int64_t* faces,
                                    const std::vector<VoxelBox>& regions) {
  const auto t0 = std::chrono::steady_clock::now();
  const QuadMesh mesh = exposedFaces(job.map, job.options.unknown_occludes, regions);
  if (mesh.quads.empty()) {
    if (regions.empty()) throw Error("the map has no surfaces to cast rays against");
    *faces = 0;
    *setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return nullptr;  // nothing can block a segment: every caller treats null as "all clear"
  }
  auto scene = std::make_unique<RayScene>(mesh);
  *faces = static_cast<int64_t>(mesh.quads.size());
  *setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return scene;
}

std::vector<VoxelBox> segmentRegions(const Job& job) {
  if (job.work.empty()) return {};
  const auto& g = job.map.grid();
  // The bounds of every position, not only job.work's: a sharded bake's ranks then build the
  // very scene the single process builds. A scene of other faces answers a few rays that graze
  // face edges otherwise (each rank's own regions changed 85 of the small house's 94,232 rows of
  // V; the whole map's faces change 183), so V would depend on how positions were shared out.
  double pmin[2] = {INFINITY, INFINITY}, pmax[2] = {-INFINITY, -INFINITY};
  for (const auto& p : job.vps.positions)
    for (int a = 0; a < 2; ++a) {
      pmin[a] = std::min(pmin[a], static_cast<double>(p[a]));
      pmax[a] = std::max(pmax[a], static_cast<double>(p[a]));
    }
  const double reach = job.test.reach_m;
  const double zc = job.options.floor() + job.options.camera_height_m;
  std::vector<VoxelBox> regions;
  for (const kernels::TargetRun& b : job.box_bounds) {
    double lo[3], hi[3];
    for (int a = 0; a < 2; ++a) {
      lo[a] = std::max(b.lo[a] - reach, std::min(pmin[a], b.lo[a]));
      hi[a] = std::min(b.hi[a] + reach, std::max(pmax[a], b.hi[a]));
    }
    lo[2] = std::min(zc, b.lo[2]);
    hi[2] = std::max(zc, b.hi[2]);
    VoxelBox v;
    for (int a = 0; a < 3; ++a) {
      // Clamped to a voxel outside the grid before the cast (a far-off box stays an int).
      const double lim = g.size[a] + 2.0;
      v.lo[a] = static_cast<int>(
          std::clamp(std::floor((lo[a] - g.origin_m[a]) / g.resolution_m) - 1.0, -2.0, lim));
      v.hi[a] = static_cast<int>(
          std::clamp(std::floor((hi[a] - g.origin_m[a]) / g.resolution_m) + 2.0, -2.0, lim));
    }
    regions.push_back(v);
  }
  return regions;
}

namespace {

static_assert(sizeof(std::array<float, 3>) == 3 * sizeof(float),
              "targets.points must be plain xyz floats for pairFrusta");

/// Appends the targets [first, last) that some orientation of `candidates` sees from c:
/// densebake::pairFrusta, four targets at a time on an AVX2 CPU.
void targetsInFrustum(const Job& job, const double c[3], int64_t first, int64_t last,
                      uint64_t candidates, Candidates* out) {
  constexpr int64_t kChunk = kernels::kTargetRunCells;  // a run's cells: one chunk
  uint64_t masks[kChunk];
  kernels::PairRay rays[kChunk];
  for (int64_t start = first; start < last; start += kChunk) {
    const int64_t n = std::min(kChunk, last - start);
    densebake::pairFrusta(job.test, c, job.targets.points[start].data(), n, candidates, masks,
                          rays);
    for (int64_t i = 0; i < n; ++i) {
      if (!masks[i]) continue;
      out->cell.push_back(static_cast<int32_t>(start + i));
      out->mask.push_back(masks[i]);
      out->ray.push_back(rays[i]);
    }
  }
}

}  // namespace

void frustumCandidates(const Job& job, const double c[3], Candidates* out) {
  out->clear();
  const double reach2 = job.test.reach_m * job.test.reach_m;
  // Pads the bounds past the targets' float rounding.
  constexpr double kPad_m = 1e-3;
  for (size_t n = 0; n < job.boxes.size(); ++n) {
    const auto& b = job.boxes[n];
    if (kernels::boxDistance2(b, c[0], c[1]) > reach2) continue;
    // The orientations that may see some cell of the box, then of each run of cells: the
    // others are not tested per cell.
    const uint64_t in_box =
        kernels::runCandidates(job.test, c, job.box_bounds[n], ~uint64_t{0}, kPad_m);
    if (!in_box) continue;
    for (size_t k = job.box_runs[n]; k < job.box_runs[n + 1]; ++k) {
      const kernels::TargetRun& run = job.runs[k];
      const uint64_t candidates = kernels::runCandidates(job.test, c, run, in_box, kPad_m);
      if (!candidates) continue;
      targetsInFrustum(job, c, run.first, run.first + run.count, candidates, out);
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
  visibility::Job job{
      map, targets, vps, opt, {}, {}, {}, targetBoxes(targets), request.cast_rays, request.progress,
      {},  {},      {}};
  if (request.only_positions) {
    job.work = *request.only_positions;
  } else {
    job.work.resize(vps.positions.size());
    std::iota(job.work.begin(), job.work.end(), int64_t{0});
  }
  job.axes = orientationAxes(vps, opt);
  job.test = pairTest(opt, job.axes);
  job.runs = densebake::targetRuns(targets.points, job.boxes, &job.box_runs, &job.box_bounds);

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
