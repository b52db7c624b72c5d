// The bake driver: the stages in order, timed; and the strength tensors (paper Fig. 4).
#include "vantage/precompute/bake.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>

#include "vantage/core/error.h"

namespace vantage {

BakeResult bake(const VoxelMap& map, const Semantics& sem, const BakeOptions& options,
                const ProgressFn& progress, const BakeShard* shard) {
  BakeOptions opt = options;
  if (std::isnan(opt.floor_height_m)) opt.floor_height_m = detectFloorHeight(map);
  std::string why;
  if (!opt.isValid(&why)) throw Error("invalid bake options: " + why);
  if (opt.expected_resolution_m > 0 &&
      std::abs(opt.expected_resolution_m - map.grid().resolution_m) > 1e-9)
    throw Error("the map's resolution is " + std::to_string(map.grid().resolution_m) +
                    " m but the config expects " + std::to_string(opt.expected_resolution_m) +
                    " m; re-map at that resolution or change expected_resolution_m",
                {"expected_resolution_m"});
  auto report = [&](std::string_view phase, double f) {
    if (progress) progress(phase, f);
  };
  BakeResult r;
  r.map_grid = map.grid();
  r.floor_height_m = opt.floor_height_m;
  auto t0 = std::chrono::steady_clock::now();
  auto lap = [&](const char* phase) {
    const auto now = std::chrono::steady_clock::now();
    r.seconds[phase] = std::chrono::duration<double>(now - t0).count();
    t0 = now;
  };
  report("containers", 0);
  r.containers = extractContainers(map, sem, opt);
  lap("containers");
  report("potential map", 0);
  r.potential = buildPotentialMap(map, r.containers, opt);
  lap("potential_map");
  // A start off the map is a mistake, never a fallback (a start on the map but away from every
  // navigable position falls back to the largest region, and the coverage record says so).
  const auto& p = r.potential;
  const double x1 = p.origin_x_m + p.width * p.resolution_m;
  const double y1 = p.origin_y_m + p.height * p.resolution_m;
  for (const auto& s : opt.start_positions_m)
    if (!(s[0] >= p.origin_x_m && s[0] <= x1 && s[1] >= p.origin_y_m && s[1] <= y1)) {
      std::ostringstream e;
      e << "start position (" << s[0] << ", " << s[1] << ") lies off the map (x " << p.origin_x_m
        << " to " << x1 << " m, y " << p.origin_y_m << " to " << y1
        << " m); give start positions on the map";
      throw Error(e.str());
    }
  r.viewpoints = makeViewpoints(r.potential, opt);
  lap("viewpoints");
  VisibilityRequest request;
  request.progress = progress;
  if (shard && shard->ranks > 1) {
    // Every rank made the same viewpoints and plan; each computes its chunks' positions.
    const ShardPlan plan = planShards(r.viewpoints, r.containers.targets,
                                      kernels::maxSeeingDistance(opt.camera), shard->ranks);
    const std::vector<int64_t> mine = plan.positions(shard->rank);
    request.only_positions = &mine;
    const CsrPattern local = computeVisibility(map, r.containers.targets, r.viewpoints, opt,
                                               &r.visibility_stats, request);
    lap("visibility");
    std::optional<CsrPattern> merged =
        shard->combine(shardRows(local, plan, shard->rank), plan, local.rows, local.cols);
    lap("merge");
    if (!merged) {
      r.complete = false;
      return r;
    }
    r.visibility = std::move(*merged);
  } else {
    r.visibility = computeVisibility(map, r.containers.targets, r.viewpoints, opt,
                                     &r.visibility_stats, request);
    lap("visibility");
  }
  r.visibility_t = transposeParallel(r.visibility);
  lap("transpose");
  const double cell = map.grid().resolution_m * map.grid().resolution_m;
  r.strengths = computeStrengths(r.visibility, r.viewpoints, cell, r.containers.total_area_m2);
  lap("strengths");
  report("coverage", 0);
  r.coverage =
      coverageCeiling(r.containers, r.viewpoints, r.visibility_t, opt, opt.start_positions_m);
  lap("coverage");
  return r;
}

CsrPattern transposeParallel(const CsrPattern& a) {
  if (static_cast<int64_t>(a.indptr.size()) != a.rows + 1)
    throw Error("sparse matrix: indptr has " + std::to_string(a.indptr.size()) + " entries for " +
                std::to_string(a.rows) + " rows");
  // Chunks of about equal nnz; each counts its entries per column, then writes them at its own
  // offset in every column (chunk order = row order, so the result's rows are sorted).
  const int64_t nnz = a.nnz();
  const int chunks = static_cast<int>(std::clamp<int64_t>(nnz / 200000, 1, 32));
  std::vector<int64_t> first(chunks + 1, a.rows);
  first[0] = 0;
  if (a.rows > std::numeric_limits<int32_t>::max())
    throw Error("sparse matrix: " + std::to_string(a.rows) +
                " rows do not fit the transpose's 32-bit column indices");
  int64_t r = 0;
  for (int c = 1; c < chunks; ++c) {
    while (r < a.rows && a.indptr[r] < nnz * c / chunks) ++r;
    first[c] = r;
  }
  const auto cols = static_cast<size_t>(a.cols);
  std::vector<int64_t> at(static_cast<size_t>(chunks) * cols, 0);  // counts, then cursors
  std::atomic<bool> bad{false};
  tbb::parallel_for(0, chunks, [&](int c) {
    int64_t* count = at.data() + static_cast<size_t>(c) * cols;
    for (int64_t n = a.indptr[first[c]]; n < a.indptr[first[c + 1]]; ++n) {
      const int32_t j = a.indices[n];
      if (j < 0 || j >= a.cols) {
        bad = true;
        return;
      }
      ++count[j];
    }
  });
  if (bad) throw Error("sparse matrix: a column index is out of range");
  CsrPattern t;
  t.rows = a.cols;
  t.cols = a.rows;
  t.indptr.assign(cols + 1, 0);
  for (size_t j = 0; j < cols; ++j) {
    int64_t next = t.indptr[j];
    for (int c = 0; c < chunks; ++c) {
      int64_t& slot = at[static_cast<size_t>(c) * cols + j];
      const int64_t count = slot;
      slot = next;
      next += count;
    }
    t.indptr[j + 1] = next;
  }
  t.indices.resize(static_cast<size_t>(nnz));
  tbb::parallel_for(0, chunks, [&](int c) {
    int64_t* cursor = at.data() + static_cast<size_t>(c) * cols;
    for (int64_t r = first[c]; r < first[c + 1]; ++r)
      for (int64_t n = a.indptr[r]; n < a.indptr[r + 1]; ++n)
        t.indices[static_cast<size_t>(cursor[a.indices[n]]++)] = static_cast<int32_t>(r);
  });
  return t;
}

Strengths computeStrengths(const CsrPattern& vis, const Viewpoints& vps, double cell_area_m2,
                           double total_area_m2) {
  Strengths s;
  s.orientations = vps.orientations();
  s.width = vps.grid_width;
  s.height = vps.grid_height;
  const size_t plane = static_cast<size_t>(s.width) * s.height;
  s.s.assign(plane * s.orientations, std::numeric_limits<float>::quiet_NaN());
  s.fused.assign(plane, std::numeric_limits<float>::quiet_NaN());
  for (size_t p = 0; p < vps.positions.size(); ++p) {
    const size_t cell = static_cast<size_t>(vps.cell[p]);
    float best = 0;
    for (int o = 0; o < s.orientations; ++o) {
      const int64_t row = static_cast<int64_t>(p) * s.orientations + o;
      const double seen = static_cast<double>(vis.indptr[row + 1] - vis.indptr[row]);
      const float value = static_cast<float>(seen * cell_area_m2 / total_area_m2);
      s.s[o * plane + cell] = value;
      best = std::max(best, value);
    }
    s.fused[cell] = best;
  }
  return s;
}

}  // namespace vantage
