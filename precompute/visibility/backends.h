#pragma once
// The visibility backends behind computeVisibility (visibility.cpp), one file each, and what
// they share: the job, the parallel loop over positions, the frustum stage of the target-centric
// backends and the assembly of V. Private to precompute.
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <vector>

#include "vantage/kernels/camera.h"
#include "vantage/kernels/visibility.h"
#include "vantage/precompute/visibility.h"

namespace vantage::visibility {

/// What every backend is given.
struct Job {
  const VoxelMap& map;
  const Targets& targets;
  const Viewpoints& vps;
  const BakeOptions& options;
  std::vector<int64_t> work;              ///< positions to compute (the other rows stay empty)
  std::vector<kernels::CameraAxes> axes;  ///< per orientation
  kernels::PairTest test;                 ///< test.axes points into axes
  std::vector<kernels::TargetBox> boxes;  ///< the targets container by container
  bool cast_rays = true;
  ProgressFn progress;
  /// The boxes' cells in runs of at most kernels::kTargetRunCells; box n's runs are
  /// [box_runs[n], box_runs[n + 1]), its cells' bounds box_bounds[n] (a run of all of them).
  std::vector<kernels::TargetRun> runs, box_bounds;
  std::vector<size_t> box_runs;

  int orientations() const { return vps.orientations(); }
  /// The camera centre of position p.
  void camera(int64_t p, double c[3]) const {
    c[0] = vps.positions[p][0];
    c[1] = vps.positions[p][1];
    c[2] = options.floor() + options.camera_height_m;
  }
};

/// Occlusion segments stop this far before the target's top face, so that face does not block
/// them.
constexpr double kTargetEpsilon_m = 1e-3;

/// Counts shared by the threads of one backend run.
struct Counters {
  std::atomic<int64_t> rays{0}, pairs{0}, ray_ns{0};
  /// Runs cast() and adds its duration to ray_ns.
  template <typename F>
  void timed(F&& cast) {
    const auto a = std::chrono::steady_clock::now();
    cast();
    ray_ns +=
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - a)
            .count();
  }
  int64_t faces = 0;  ///< the scene's faces (embree backends)
  void fill(VisibilityStats* stats, double setup_s) const {
    if (!stats) return;
    stats->occluder_faces = faces;
    stats->device = "cpu";
    stats->rays = rays;
    stats->pairs_tested = pairs;
    stats->seconds_setup = setup_s;
    stats->ray_seconds = static_cast<double>(ray_ns) * 1e-9;
  }
};

/// V's rows, one per viewpoint, kept position by position: a position's O rows (row p·O + o)
/// lie one after the other in one buffer, filled by one thread; counts has one entry per row.
struct Rows {
  Rows(size_t positions, int orientations)
      : at(positions), counts(positions * static_cast<size_t>(orientations), 0), O(orientations) {}
  std::vector<std::vector<int32_t>> at;  ///< per position: its rows' column indices, o by o
  std::vector<int64_t> counts;           ///< per row: its length
  int O;
};
/// V from sorted rows, copied position by position in parallel; frees the rows as it goes.
CsrPattern assemble(Rows& rows, int64_t cols);

/// Runs body(p, scratch) for every position p of job.work on TBB, with one Scratch per thread,
/// and reports progress about fifty times.
template <typename Scratch, typename Body>
void forEachPosition(const Job& job, Body&& body) {
  tbb::enumerable_thread_specific<Scratch> scratch;
  std::atomic<int64_t> done{0};
  std::mutex progress_mutex;
  const auto n = static_cast<int64_t>(job.work.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, job.work.size(), 4),
                    [&](const tbb::blocked_range<size_t>& range) {
                      Scratch& s = scratch.local();
                      for (size_t w = range.begin(); w != range.end(); ++w) {
                        body(job.work[w], s);
                        const int64_t d = ++done;
                        if (job.progress && d % std::max<int64_t>(1, n / 50) == 0) {
                          std::lock_guard<std::mutex> lock(progress_mutex);
                          job.progress("visibility", static_cast<double>(d) / n);
                        }
                      }
                    });
}

/// The embree backends' scene: the map's exposed voxel faces in Embree, only those of
/// `regions` when given (segmentRegions). @param[out] setup_s the seconds it took, faces how
/// many faces it holds. @throws Error when the map has no surface there.
std::unique_ptr<RayScene> faceScene(const Job& job, double* setup_s, int64_t* faces,
                                    const std::vector<VoxelBox>& regions = {});

/// Where the target-centric occlusion segments of job.work can run, box by box: the box's cells
/// (their height up to the camera's) widened by the reach, within the bounds of the box and the
/// positions, padded by a voxel. A scene of these regions' faces answers every segment as the
/// whole map's does, with far fewer faces on a building-sized map.
std::vector<VoxelBox> segmentRegions(const Job& job);

/// The target-centric backends' frustum stage at one camera centre: the cells of the boxes
/// within reach that some orientation sees (kernels::pairFrustum), in index order.
struct Candidates {
  std::vector<int32_t> cell;
  std::vector<uint64_t> mask;
  std::vector<kernels::PairRay> ray;
  void clear() {
    cell.clear();
    mask.clear();
    ray.clear();
  }
};
void frustumCandidates(const Job& job, const double c[3], Candidates* out);

/// Target-centric: frustumCandidates, then occlude(c, candidates, blocked) marks the blocked
/// ones (when job.cast_rays); the rest enter every row their mask names.
template <typename Occlude>
Rows targetCentric(const Job& job, Counters* counters, Occlude&& occlude) {
  const int O = job.orientations();
  Rows rows(job.vps.positions.size(), O);
  struct Scratch {
    Candidates cand;
    std::vector<uint8_t> blocked;
    std::vector<int64_t> cursor;
  };
  forEachPosition<Scratch>(job, [&](int64_t p, Scratch& s) {
    double c[3];
    job.camera(p, c);
    frustumCandidates(job, c, &s.cand);
    const auto n = static_cast<int>(s.cand.cell.size());
    counters->pairs += n;
    s.blocked.assign(n, 0);
    if (job.cast_rays && n > 0) {
      counters->timed([&] { occlude(c, s.cand, s.blocked.data()); });
      counters->rays += n;
    }
    // Row lengths first, then each cell into the rows its mask names. Targets were visited in
    // index order: every row comes out sorted.
    int64_t* count = rows.counts.data() + p * O;
    for (int q = 0; q < n; ++q) {
      if (s.blocked[q]) continue;
      for (uint64_t mask = s.cand.mask[q]; mask; mask &= mask - 1)
        ++count[kernels::lowestBit(mask)];
    }
    s.cursor.assign(O, 0);
    for (int o = 1; o < O; ++o) s.cursor[o] = s.cursor[o - 1] + count[o - 1];
    std::vector<int32_t>& out = rows.at[p];
    out.resize(static_cast<size_t>(s.cursor[O - 1] + count[O - 1]));
    for (int q = 0; q < n; ++q) {
      if (s.blocked[q]) continue;
      for (uint64_t mask = s.cand.mask[q]; mask; mask &= mask - 1)
        out[s.cursor[kernels::lowestBit(mask)]++] = s.cand.cell[q];
    }
  });
  return rows;
}

CsrPattern embreeTargetCentric(const Job& job, VisibilityStats* stats);
CsrPattern embreePixel(const Job& job, VisibilityStats* stats);
CsrPattern referenceCastRay(const Job& job, VisibilityStats* stats);
/// cpu-dda and cuda: the dense pipeline (densebake/).
CsrPattern densePipeline(const Job& job, VisibilityStats* stats);

}  // namespace vantage::visibility
