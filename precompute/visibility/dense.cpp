// cpu-dda and cuda: the dense pipeline (densebake/) over the map's bit grid — the kernels' DDA
// on the CPU's cores or on an NVIDIA GPU.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "backends.h"
#include "vantage/densebake/free_space.h"
#include "vantage/kernels/occupancy_view.h"

namespace vantage {

densebake::Problem denseProblem(const VoxelMap& map, const Targets& targets, const Viewpoints& vps,
                                const BakeOptions& opt, const std::vector<int64_t>& positions) {
  const auto& g = map.grid();
  densebake::Problem p;
  p.grid = g;
  for (int a = 0; a < 3; ++a)
    p.grid.size[a] =
        (g.size[a] + kernels::kBrickVoxels - 1) / kernels::kBrickVoxels * kernels::kBrickVoxels;
  const kernels::OccupancyGridView shape{p.grid, nullptr, nullptr, opt.unknown_occludes};
  const kernels::GridGeometry bricks = shape.bricks();
  p.occupied.assign(static_cast<size_t>(bricks.voxelCount()), 0);
  p.unknown.assign(static_cast<size_t>(bricks.voxelCount()), 0);
  // Brick words, a brick row at a time; voxels of the padding are unknown (like outside the map).
  tbb::parallel_for(0, bricks.size[2] * bricks.size[1], [&](int row) {
    const int bk = row / bricks.size[1], bj = row % bricks.size[1];
    for (int bi = 0; bi < bricks.size[0]; ++bi) {
      uint64_t occ = 0, unk = 0;
      for (int lk = 0; lk < 4; ++lk)
        for (int lj = 0; lj < 4; ++lj)
          for (int li = 0; li < 4; ++li) {
            const int i = bi * 4 + li, j = bj * 4 + lj, k = bk * 4 + lk;
            const uint64_t bit = uint64_t{1} << kernels::OccupancyGridView::bitOf(i, j, k);
            if (!g.contains(i, j, k)) {
              unk |= bit;
              continue;
            }
            const auto state = map.state(g.index(i, j, k));
            if (state == VoxelMap::State::kOccupied)
              occ |= bit;
            else if (state == VoxelMap::State::kUnknown)
              unk |= bit;
          }
      const int64_t b = bricks.index(bi, bj, bk);
      p.occupied[static_cast<size_t>(b)] = occ;
      p.unknown[static_cast<size_t>(b)] = unk;
    }
  });
  p.unknown_occludes = opt.unknown_occludes;
  p.camera = opt.camera;
  p.axes = orientationAxes(vps, opt);
  p.sin_incidence = std::sin(opt.min_incidence_deg * M_PI / 180.0);
  p.target_epsilon_m = visibility::kTargetEpsilon_m;
  const float z = static_cast<float>(opt.floor() + opt.camera_height_m);
  if (positions.empty())
    for (const auto& xy : vps.positions) p.cameras.push_back({xy[0], xy[1], z});
  else
    for (int64_t q : positions) p.cameras.push_back({vps.positions[q][0], vps.positions[q][1], z});
  p.targets = targets.points;
  p.boxes = targetBoxes(targets);
  return p;
}

namespace visibility {

CsrPattern densePipeline(const Job& job, VisibilityStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  const densebake::Problem p = denseProblem(job.map, job.targets, job.vps, job.options, job.work);
  const double setup_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  densebake::RunOptions run;
  run.device =
      job.options.backend == Backend::kCuda ? densebake::Device::kCuda : densebake::Device::kCpu;
  run.memory_budget_bytes = static_cast<size_t>(job.options.device_memory_mb * 1024.0 * 1024.0);
  run.skip_free_space = densebake::FreeSpace::enabled();
  if (job.progress) run.progress = [&](double f) { job.progress("visibility", f); };
  densebake::RunStats st;
  CsrPattern csr = densebake::computeVisibility(p, run, &st);
  const int O = job.orientations();
  const auto& work = job.work;
  CsrPattern vis;
  if (work.size() == job.vps.positions.size() && std::is_sorted(work.begin(), work.end())) {
    vis = std::move(csr);
  } else {  // a sample of positions: their rows in place, the others empty
    vis.rows = job.vps.count();
    vis.cols = csr.cols;
    vis.indptr.assign(static_cast<size_t>(vis.rows) + 1, 0);
    for (size_t q = 0; q < work.size(); ++q)
      for (int o = 0; o < O; ++o)
        vis.indptr[work[q] * O + o + 1] = csr.indptr[q * O + o + 1] - csr.indptr[q * O + o];
    std::partial_sum(vis.indptr.begin(), vis.indptr.end(), vis.indptr.begin());
    vis.indices.resize(csr.indices.size());
    for (size_t q = 0; q < work.size(); ++q)
      for (int o = 0; o < O; ++o)
        std::copy(csr.indices.begin() + csr.indptr[q * O + o],
                  csr.indices.begin() + csr.indptr[q * O + o + 1],
                  vis.indices.begin() + vis.indptr[work[q] * O + o]);
  }
  if (stats) {
    stats->rays = st.rays;
    stats->rays_skipped = st.skipped;
    stats->pairs_tested = st.pairs;
    stats->seconds_setup = setup_s;
    stats->ray_seconds = st.kernel_seconds;
    stats->tiles = st.tiles;
    stats->device = st.device_name;
  }
  return vis;
}

}  // namespace visibility

}  // namespace vantage
