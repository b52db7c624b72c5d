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
  r.visibility_t = packTransposed(r.visibility);
  lap("transpose");
  const double cell = map.grid().resolution_m * map.grid().resolution_m;
  r.strengths = computeStrengths(r.visibility, r.viewpoints, cell, r.containers.total_area_m2);
  lap("strengths");
  report("coverage", 0);
  r.coverage = coverageCeiling(r.containers, r.viewpoints, PackedRows(r.visibility_t), opt,
                               opt.start_positions_m);
  lap("coverage");
  return r;
}

namespace {

/// packTransposed's passes with per-chunk counts and cursors of type Int: 32-bit ones (16-byte
/// slots, 0.073 s against 0.084 s with 64-bit ones on the small house's V) when every byte
/// offset fits.
/// One chunk's state of one column, together in memory: an entry touches one cache line.
template <typename Int>
struct ChunkSlot {
  Int count = 0;
  Int bytes = 0;  ///< pass 1: the gaps' bytes after the first entry; pass 2: the cursor
  int32_t first = -1;
  int32_t last = -1;  ///< pass 1: the last row; pass 2: the row before the next entry
};

/// Pass 1 of packInChunks: per chunk of rows and column, the entries, the first and last row
/// and the gaps' bytes. @throws Error for a column out of range or repeated in a row.
template <typename Int>
std::vector<ChunkSlot<Int>> countChunks(const CsrPattern& a, int chunks,
                                        const std::vector<int64_t>& first) {
  const auto cols = static_cast<size_t>(a.cols);
  std::vector<ChunkSlot<Int>> slots(static_cast<size_t>(chunks) * cols);
  std::atomic<int> bad{0};  // 1: a column out of range, 2: a repeated entry
  tbb::parallel_for(0, chunks, [&](int k) {
    ChunkSlot<Int>* const slot = slots.data() + static_cast<size_t>(k) * cols;
    for (int64_t r = first[k]; r < first[k + 1]; ++r)
      for (int64_t n = a.indptr[r]; n < a.indptr[r + 1]; ++n) {
        const int32_t j = a.indices[n];
        if (j < 0 || j >= a.cols) {
          bad = 1;
          return;
        }
        ChunkSlot<Int>& s = slot[j];
        if (s.last < 0) {
          s.first = static_cast<int32_t>(r);
        } else if (s.last == r) {
          bad = 2;
          return;
        } else {
          s.bytes += varintBytes(static_cast<uint32_t>(r - s.last - 1));
        }
        s.last = static_cast<int32_t>(r);
        ++s.count;
      }
  });
  if (bad == 1) throw Error("sparse matrix: a column index is out of range");
  if (bad == 2) throw Error("sparse matrix: a row holds the same column twice");
  return slots;
}

template <typename Int>
PackedPattern packInChunks(const CsrPattern& a, int chunks, const std::vector<int64_t>& first) {
  const int64_t nnz = a.nnz();
  const auto cols = static_cast<size_t>(a.cols);
  std::vector<ChunkSlot<Int>> slots = countChunks<Int>(a, chunks, first);
  PackedPattern t;
  t.rows = a.cols;
  t.cols = a.rows;
  t.nnz = nnz;
  t.offsets.assign(cols + 1, 0);
  std::vector<int64_t> entries(cols, 0);
  tbb::parallel_for(size_t{0}, cols, [&](size_t j) {
    int64_t n = 0, b = 0;
    for (int k = 0, prev = -1; k < chunks; ++k) {
      const ChunkSlot<Int>& s = slots[static_cast<size_t>(k) * cols + j];
      if (!s.count) continue;
      n += s.count;
      b += varintBytes(static_cast<uint32_t>(s.first - prev - 1)) + s.bytes;
      prev = s.last;
    }
    entries[j] = n;
    t.offsets[j + 1] = varintBytes(static_cast<uint32_t>(n)) + b;
  });
  for (size_t j = 0; j < cols; ++j) t.offsets[j + 1] += t.offsets[j];
  t.bytes.resize(static_cast<size_t>(t.offsets[cols]));
  uint8_t* const out = t.bytes.data();
  tbb::parallel_for(size_t{0}, cols, [&](size_t j) {
    int64_t p = writeVarint(out + t.offsets[j], static_cast<uint32_t>(entries[j])) - out;
    for (int k = 0, prev = -1; k < chunks; ++k) {
      ChunkSlot<Int>& s = slots[static_cast<size_t>(k) * cols + j];
      if (!s.count) continue;
      const int64_t chunk_bytes = varintBytes(static_cast<uint32_t>(s.first - prev - 1)) + s.bytes;
      const int32_t last = s.last;
      s.bytes = static_cast<Int>(p);  // this chunk's cursor in row j
      s.last = prev;
      p += chunk_bytes;
      prev = last;
    }
  });
  tbb::parallel_for(0, chunks, [&](int k) {
    ChunkSlot<Int>* const slot = slots.data() + static_cast<size_t>(k) * cols;
    for (int64_t r = first[k]; r < first[k + 1]; ++r)
      for (int64_t n = a.indptr[r]; n < a.indptr[r + 1]; ++n) {
        ChunkSlot<Int>& s = slot[a.indices[n]];
        s.bytes = static_cast<Int>(
            writeVarint(out + s.bytes, static_cast<uint32_t>(r - s.last - 1)) - out);
        s.last = static_cast<int32_t>(r);
      }
  });
  return t;
}

}  // namespace

PackedPattern packTransposed(const CsrPattern& a, bool wide_offsets) {
  if (a.rows < 0 || a.cols < 0 || static_cast<int64_t>(a.indptr.size()) != a.rows + 1 ||
      a.indptr[0] != 0 || static_cast<int64_t>(a.indices.size()) != a.nnz())
    throw Error("sparse matrix: its row pointers do not match its " + std::to_string(a.rows) +
                " rows");
  if (a.rows > std::numeric_limits<int32_t>::max())
    throw Error("sparse matrix: " + std::to_string(a.rows) +
                " rows do not fit the transpose's 32-bit column indices");
  // Chunks of rows with about equal nnz, one task each. Pass 1: per chunk and column, its
  // entries, the bytes of their gaps after the chunk's first one, and its first and last row.
  // Then per column, where each chunk's bytes start and the row before its first. Pass 2: each
  // chunk writes its gaps there (chunk order = row order, so every row comes out sorted).
  const int64_t nnz = a.nnz();
  const int chunks = static_cast<int>(std::clamp<int64_t>(nnz / 200000, 1, 16));
  std::vector<int64_t> first(chunks + 1, a.rows);
  first[0] = 0;
  for (int64_t r = 0, c = 1; c < chunks; ++c) {
    while (r < a.rows && a.indptr[r] < nnz * c / chunks) ++r;
    first[c] = r;
  }
  // At most 5 bytes a varint: the entries' gaps and each row's count.
  const bool fits32 =
      !wide_offsets && 5 * (nnz + a.cols) < int64_t{std::numeric_limits<uint32_t>::max()};
  return fits32 ? packInChunks<uint32_t>(a, chunks, first)
                : packInChunks<int64_t>(a, chunks, first);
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
