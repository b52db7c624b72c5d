// The dense visibility pipeline: tiles, crops, work lists, the CPU executor and the driver.
#include "vantage/densebake/problem.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <numeric>
#include <sstream>
#include <thread>

#include "executor.h"
#include "parallel_for.h"
#include "vantage/core/error.h"
#include "vantage/core/memory.h"
#include "vantage/densebake/free_space.h"
#include "vantage/densebake/lockstep_walk.h"
#include "vantage/densebake/pair_frusta.h"

namespace vantage::densebake {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

using kernels::boxDistance2;

/// The xy bounding box of the cameras of `positions` (all when null): min_x, min_y, max_x, max_y.
std::array<double, 4> cameraBounds(const Problem& p, const std::vector<int32_t>* positions) {
  std::array<double, 4> b{1e300, 1e300, -1e300, -1e300};
  const size_t n = positions ? positions->size() : p.cameras.size();
  for (size_t i = 0; i < n; ++i) {
    const auto& c = p.cameras[positions ? static_cast<size_t>((*positions)[i]) : i];
    b[0] = std::min<double>(b[0], c[0]);
    b[1] = std::min<double>(b[1], c[1]);
    b[2] = std::max<double>(b[2], c[0]);
    b[3] = std::max<double>(b[3], c[1]);
  }
  return b;
}

/// Brick range [lo, hi) holding every point within `reach` (xy) of the positions' bounding box.
void brickRange(const Problem& p, const std::vector<int32_t>& positions, int32_t lo[3],
                int32_t hi[3]) {
  const kernels::GridGeometry bricks = p.view().bricks();
  const auto [min_x, min_y, max_x, max_y] = cameraBounds(p, &positions);
  const double r = p.reach();
  // One brick of margin on each side: round-off at the crop's faces never matters.
  const double box_lo[2] = {min_x - r, min_y - r}, box_hi[2] = {max_x + r, max_y + r};
  for (int a = 0; a < 2; ++a) {
    lo[a] = std::clamp(bricks.cellOf(a, box_lo[a]) - 1, 0, bricks.size[a]);
    hi[a] = std::clamp(bricks.cellOf(a, box_hi[a]) + 2, 0, bricks.size[a]);
  }
  lo[2] = 0;
  hi[2] = bricks.size[2];
}

int64_t brickCount(const Tile& t) {
  return static_cast<int64_t>(t.brick_hi[0] - t.brick_lo[0]) * (t.brick_hi[1] - t.brick_lo[1]) *
         (t.brick_hi[2] - t.brick_lo[2]);
}

}  // namespace

kernels::OccupancyGridView Problem::view() const {
  kernels::OccupancyGridView v;
  v.grid = grid;
  v.occupied = occupied.data();
  v.unknown = unknown.data();
  v.unknown_occludes = unknown_occludes;
  for (int a = 0; a < 3; ++a) {
    v.block_lo[a] = block_lo[a];
    v.block_size[a] = block_size[a];
  }
  return v;
}

std::string Problem::check() const {
  std::ostringstream why;
  for (int a = 0; a < 3; ++a)
    if (grid.size[a] <= 0 || grid.size[a] % kernels::kBrickVoxels != 0)
      why << "grid size " << grid.size[a] << " on axis " << a << " is not a positive multiple of "
          << kernels::kBrickVoxels << "; ";
  if (!(grid.resolution_m > 0)) why << "resolution must be > 0; ";
  for (int a = 0; a < 3 && why.str().empty(); ++a)
    if (block_lo[a] < 0 || block_size[a] < 0 ||
        block_lo[a] + view().blockSize(a) > grid.size[a] / kernels::kBrickVoxels)
      why << "the brick block on axis " << a << " lies outside the grid; ";
  const int64_t bricks = why.str().empty() ? view().brickCount() : -1;
  if (bricks >= 0 && (static_cast<int64_t>(occupied.size()) != bricks ||
                      static_cast<int64_t>(unknown.size()) != bricks))
    why << "expected " << bricks << " brick words, got " << occupied.size() << " occupied and "
        << unknown.size() << " unknown; ";
  if (axes.empty() || axes.size() > 64)
    why << "1 to 64 orientations are supported, got " << axes.size() << "; ";
  if (targets.size() > static_cast<size_t>(INT32_MAX)) why << "too many targets; ";
  int64_t next = 0;
  for (const auto& b : boxes) {
    if (b.first != next || b.count <= 0) {
      why << "target boxes must cover the targets in order without gaps; ";
      break;
    }
    next += b.count;
  }
  if (next != static_cast<int64_t>(targets.size()))
    why << "target boxes cover " << next << " of " << targets.size() << " targets; ";
  return why.str();
}

namespace detail {
size_t bytesFor(int64_t bricks, size_t positions, size_t targets, size_t boxes, int orientations,
                int64_t items, int64_t threads) {
  const int64_t rows = static_cast<int64_t>(positions) * orientations;
  return static_cast<size_t>(bricks) * 16 + positions * 12 + targets * 12 +
         boxes * sizeof(TargetBox) + orientations * sizeof(kernels::CameraAxes) +
         static_cast<size_t>(items) * 20 + static_cast<size_t>(threads) * maskBytes(orientations) +
         static_cast<size_t>(rows) * 24 + 64;
}
}  // namespace detail

size_t tileBytes(const Problem& p, const Tile& t, int64_t threads, int64_t items) {
  return detail::bytesFor(brickCount(t), t.positions.size(), p.targets.size(), p.boxes.size(),
                          p.orientations(), items, threads);
}

WorkList makeWorkList(const Problem& p) {
  WorkList w;
  w.offset.push_back(0);
  const double r2 = p.reach() * p.reach();
  for (size_t q = 0; q < p.cameras.size(); ++q)
    for (const auto& b : p.boxes) {
      if (boxDistance2(b, p.cameras[q][0], p.cameras[q][1]) > r2) continue;
      w.position.push_back(static_cast<int32_t>(q));
      w.first_target.push_back(b.first);
      w.offset.push_back(w.offset.back() + b.count);
    }
  return w;
}

std::vector<Tile> planTiles(const Problem& p, size_t budget_bytes) {
  const int64_t P = static_cast<int64_t>(p.cameras.size());
  std::vector<Tile> tiles;
  if (P == 0) return tiles;
  std::vector<int32_t> all(P);
  std::iota(all.begin(), all.end(), 0);
  // Per position: its work items and threads (cells of boxes within reach).
  std::vector<int64_t> items(P, 0), threads(P, 0);
  const double r2 = p.reach() * p.reach();
  for (int64_t q = 0; q < P; ++q)
    for (const auto& b : p.boxes)
      if (boxDistance2(b, p.cameras[q][0], p.cameras[q][1]) <= r2) {
        ++items[q];
        threads[q] += b.count;
      }
  auto finish = [&](Tile& t) {
    brickRange(p, t.positions, t.brick_lo, t.brick_hi);
    int64_t th = 0, it = 0;
    for (int32_t q : t.positions) {
      th += threads[q];
      it += items[q];
    }
    return tileBytes(p, t, th, it);
  };
  const auto [min_x, min_y, max_x, max_y] = cameraBounds(p, nullptr);
  for (double side = std::max(max_x - min_x, max_y - min_y) + 1.0;; side /= 2) {
    std::map<std::pair<int64_t, int64_t>, Tile> by_cell;
    for (int32_t q : all) {
      const auto key =
          std::make_pair(static_cast<int64_t>(std::floor((p.cameras[q][1] - min_y) / side)),
                         static_cast<int64_t>(std::floor((p.cameras[q][0] - min_x) / side)));
      by_cell[key].positions.push_back(q);
    }
    tiles.clear();
    size_t worst = 0;
    for (auto& [key, t] : by_cell) {
      worst = std::max(worst, finish(t));
      tiles.push_back(std::move(t));
    }
    if (budget_bytes == 0 || worst <= budget_bytes) return tiles;
    if (side < p.grid.resolution_m) {
      std::ostringstream m;
      m << "one viewpoint position needs " << bytesText(static_cast<double>(worst))
        << ", more than the " << bytesText(static_cast<double>(budget_bytes))
        << " memory budget; raise device_memory_mb";
      throw Error(m.str(), {"device_memory_mb"});
    }
  }
}

Problem cropToTile(const Problem& p, const Tile& t, std::vector<int32_t>* target_ids) {
  Problem c;
  c.unknown_occludes = p.unknown_occludes;
  c.camera = p.camera;
  c.axes = p.axes;
  c.sin_incidence = p.sin_incidence;
  c.target_epsilon_m = p.target_epsilon_m;
  if (p.block_size[0] || p.block_size[1] || p.block_size[2])
    throw Error("internal: a tile of a tile cannot be cropped");
  const kernels::GridGeometry bricks = p.view().bricks();
  c.grid = p.grid;
  for (int a = 0; a < 3; ++a) {
    c.block_lo[a] = t.brick_lo[a];
    c.block_size[a] = t.brick_hi[a] - t.brick_lo[a];
  }
  const int64_t bx = t.brick_hi[0] - t.brick_lo[0];
  c.occupied.reserve(static_cast<size_t>(brickCount(t)));
  c.unknown.reserve(static_cast<size_t>(brickCount(t)));
  for (int32_t k = t.brick_lo[2]; k < t.brick_hi[2]; ++k)
    for (int32_t j = t.brick_lo[1]; j < t.brick_hi[1]; ++j) {
      const int64_t from = bricks.index(t.brick_lo[0], j, k);
      c.occupied.insert(c.occupied.end(), p.occupied.begin() + from,
                        p.occupied.begin() + from + bx);
      c.unknown.insert(c.unknown.end(), p.unknown.begin() + from, p.unknown.begin() + from + bx);
    }
  for (int32_t q : t.positions) c.cameras.push_back(p.cameras[q]);
  // Boxes within reach of any tile position (the xy box of the positions).
  const auto [min_x, min_y, max_x, max_y] = cameraBounds(p, &t.positions);
  const double r = p.reach();
  target_ids->clear();
  for (const auto& b : p.boxes) {
    if (b.max_x < min_x - r || b.min_x > max_x + r || b.max_y < min_y - r || b.min_y > max_y + r)
      continue;
    TargetBox nb = b;
    nb.first = static_cast<int64_t>(c.targets.size());
    c.boxes.push_back(nb);
    for (int64_t n = b.first; n < b.first + b.count; ++n) {
      c.targets.push_back(p.targets[n]);
      target_ids->push_back(static_cast<int32_t>(n));
    }
  }
  return c;
}

namespace detail {

TileView hostView(const Problem& tile, const WorkList& work) {
  TileView v;
  v.grid = tile.view();
  v.test.camera = tile.camera;
  v.test.axes = tile.axes.data();
  v.test.orientations = tile.orientations();
  v.test.sin_incidence = tile.sin_incidence;
  v.test.target_epsilon_m = tile.target_epsilon_m;
  v.test.reach_m = tile.reach();
  v.cameras = tile.cameras.empty() ? nullptr : tile.cameras[0].data();
  v.targets = tile.targets.empty() ? nullptr : tile.targets[0].data();
  v.item_position = work.position.data();
  v.item_first_target = work.first_target.data();
  v.item_offset = work.offset.data();
  v.items = work.items();
  v.threads = work.threads();
  return v;
}

namespace {

/// The voxels [lo, hi) of a tile's free-space table: its block, from its lowest cell to its
/// highest camera. @return the table's cells.
int64_t tileTableBox(const Problem& tile, const kernels::OccupancyGridView& view, int lo[3],
                     int hi[3]) {
  if (tile.targets.empty() || tile.cameras.empty()) return 0;
  float zlo = tile.targets[0][2], zhi = tile.cameras[0][2];
  for (const auto& t : tile.targets) zlo = std::min(zlo, t[2]);
  for (const auto& c : tile.cameras) zhi = std::max(zhi, c[2]);
  for (int a = 0; a < 3; ++a) {
    lo[a] = tile.block_lo[a] * kernels::kBrickVoxels;
    hi[a] = lo[a] + view.blockSize(a) * kernels::kBrickVoxels;
  }
  lo[2] = std::clamp(view.grid.cellOf(2, zlo) - 1, lo[2], hi[2]);
  hi[2] = std::clamp(view.grid.cellOf(2, zhi) + 2, lo[2], hi[2]);
  int64_t cells = 1;
  for (int a = 0; a < 3; ++a) cells *= hi[a] - lo[a] + 1;
  return cells;
}

FreeSpace tileFreeSpace(const kernels::OccupancyGridView& view, const int lo[3], const int hi[3]) {
  return FreeSpace(view.grid, lo, hi, [&](int j, int k, int i0, int n, uint8_t* out) {
    // A brick's word at a time: its row (j, k) is 4 bits of it.
    const uint32_t row_bit = kernels::OccupancyGridView::bitOf(0, j, k);
    for (int i = i0; i < i0 + n;) {
      const uint64_t word = view.blockingWord(view.brickOf(i, j, k)) >> row_bit;
      for (int end = std::min(i0 + n, (i | 3) + 1); i < end; ++i) *out++ = (word >> (i & 3)) & 1u;
    }
  });
}

/// Which of FreeSpace's tests the batched count pass runs on a tile. A test costs about as
/// much as a short walk, so a test that rarely answers "clear" costs more than it saves (on a
/// cluttered, half-unknown map such as fr_079.bt hardly any run's box is clear).
struct SkipPlan {
  bool runs = false;      ///< each run's box (FreeSpace::runBlocking) before its segments
  bool segments = false;  ///< each segment's own box where its run's box holds blocking voxels
};

/// Decides the SkipPlan from a sample taken before the pass (the same every time, so the counts
/// of walks are too), and builds the table in *free when it is to be used (on a tile with at
/// least twice as many pairs as the table has cells): up to 256 work items
/// spread over the list, their first 8 runs some frustum may hold, and the first 8 cells of each
/// run that one does. When fewer than 3 in 10 of those segments are clear (walked, the DDA's
/// own answer), no table is built: the tests could skip no more. Else runs are tested when at
/// least 1 in 200 of their boxes is clear (a clear run saves up to 32 walks), and segments when
/// at least 1 in 10 of the others' boxes is (a test costs a fraction of a walk).
SkipPlan planSkipping(const Problem& tile, const TileView& v,
                      const std::vector<kernels::TargetRun>& runs,
                      const std::vector<int32_t>& run_of, FreeSpace* free) {
  int lo[3], hi[3];
  // Building the table costs about what walking as many segments as it has cells would
  // (many small tiles, each with the grid around it: a finely tiled bake).
  if (tileTableBox(tile, v.grid, lo, hi) * 2 > v.threads) return {};
  constexpr int64_t kItems = 256, kRuns = 8, kSegments = 8;
  struct Sampled {
    double c[3];
    const kernels::TargetRun* run;
    std::vector<std::array<double, 3>> ends;  // its cells' segments some frustum holds
  };
  std::vector<Sampled> sample;
  uint64_t mask[kSegments];
  kernels::PairRay ray[kSegments];
  int64_t segments = 0, walked_clear = 0;
  const int64_t items = std::min(kItems, v.items);
  for (int64_t s = 0; s < items; ++s) {
    const int64_t item = v.items * s / items;
    double c[3];
    for (int a = 0; a < 3; ++a) c[a] = v.cameras[3 * v.item_position[item] + a];
    const int64_t last = v.item_first_target[item] + v.item_offset[item + 1] - v.item_offset[item];
    for (int64_t t = v.item_first_target[item], r = 0; r < kRuns && t < last;) {
      const kernels::TargetRun& run = runs[run_of[t]];
      t = run.first + run.count;
      const uint64_t candidates = kernels::runCandidates(v.test, c, run);
      if (!candidates) continue;
      ++r;
      Sampled& x = sample.emplace_back();
      std::copy_n(c, 3, x.c);
      x.run = &run;
      const int64_t n = std::min(run.count, kSegments);
      pairFrusta(v.test, c, v.targets + 3 * run.first, n, candidates, mask, ray);
      for (int64_t q = 0; q < n; ++q) {
        if (!mask[q]) continue;
        std::array<double, 3> end;
        kernels::occlusionSegmentEnd(v.test, c, ray[q], end.data());
        x.ends.push_back(end);
        ++segments;
        walked_clear += kernels::segmentClear(v.grid, c, end.data());
      }
    }
  }
  if (walked_clear * 10 < segments * 3 || walked_clear == 0) return {};
  *free = tileFreeSpace(v.grid, lo, hi);
  if (free->empty()) return {};
  int64_t runs_clear = 0, others = 0, others_clear = 0;
  for (const Sampled& x : sample) {
    if (free->runBlocking(v.test, x.c, *x.run) == 0) {
      ++runs_clear;
      continue;
    }
    for (const auto& end : x.ends) {
      ++others;
      others_clear += free->segmentClear(x.c, end.data());
    }
  }
  SkipPlan plan;
  plan.runs = runs_clear > 0 && runs_clear * 200 >= static_cast<int64_t>(sample.size());
  plan.segments = others_clear > 0 && others_clear * 10 >= others;
  return plan;
}

/// The count pass over threads [b, e) on the CPU: each run of cells (targetRuns) culled as a
/// whole for the pair's camera (kernels::runCandidates, as the embree backend does;
/// conservative, so the masks are countPair's), the frustum test of the other pairs (pairFrusta,
/// a run's pairs of one item at a time: four at once on an AVX2 CPU), then the
/// segments of the pairs some frustum holds, walked together (segmentsClear in `lanes` lanes,
/// lockstepLanes()). The segments the `free` table finds clear, as `plan` says, are not walked:
/// all of a run's when its box is clear (FreeSpace::runBlocking), else each one whose own box
/// is. `run_of` is each target's run. @return the walks cast; *skipped counts the others.
template <typename Mask>
int64_t countChunk(const TileView& v, const std::vector<kernels::TargetRun>& runs,
                   const std::vector<int32_t>& run_of, const BlockingBits& bits, int lanes,
                   const FreeSpace& free, SkipPlan plan, int64_t b, int64_t e, Mask* masks,
                   unsigned long long* row_counts, int64_t* skipped) {
  std::vector<WalkSegment> segs;
  std::vector<int64_t> owner;
  std::vector<uint64_t> frustum;
  std::vector<int32_t> position;
  segs.reserve(static_cast<size_t>(e - b));
  uint64_t frustum_mask[kernels::kTargetRunCells];
  kernels::PairRay frustum_ray[kernels::kTargetRunCells];
  for (int64_t n = b, item = itemOf(v, b); n < e;) {
    while (v.item_offset[item + 1] <= n) ++item;
    int32_t p, t;
    pairOf(v, n, item, &p, &t);
    const kernels::TargetRun& run = runs[run_of[t]];
    // A span: the pairs from n on of this item whose targets lie in this run (consecutive; a
    // run holds at most kTargetRunCells).
    const int64_t span = std::min({e - n, v.item_offset[item + 1] - n,
                                   run.first + run.count - int64_t{t}, kernels::kTargetRunCells});
    std::fill_n(masks + n, span, Mask{0});
    WalkSegment s;
    for (int a = 0; a < 3; ++a) s.a[a] = v.cameras[3 * p + a];  // pairFrusta reads the targets
    const uint64_t candidates = kernels::runCandidates(v.test, s.a, run);
    if (candidates) {
      pairFrusta(v.test, s.a, v.targets + 3 * int64_t{t}, span, candidates, frustum_mask,
                 frustum_ray);
      const int64_t run_blocking = plan.runs ? free.runBlocking(v.test, s.a, run) : -1;
      const bool each = plan.segments && run_blocking != 0;
      for (int64_t i = 0; i < span; ++i) {
        if (!frustum_mask[i]) continue;
        kernels::occlusionSegmentEnd(v.test, s.a, frustum_ray[i], s.b);
        if (run_blocking == 0 || (each && free.segmentClear(s.a, s.b))) {
          masks[n + i] = static_cast<Mask>(frustum_mask[i]);
          countRows(v, p, frustum_mask[i], row_counts);
          ++*skipped;
          continue;
        }
        segs.push_back(s);
        owner.push_back(n + i);
        frustum.push_back(frustum_mask[i]);
        position.push_back(p);
      }
    }
    n += span;
  }
  std::vector<uint8_t> clear(segs.size());
  segmentsClear(v.grid, bits, segs.data(), static_cast<int64_t>(segs.size()), clear.data(), lanes);
  for (size_t i = 0; i < segs.size(); ++i) {
    if (!clear[i]) continue;
    masks[owner[i]] = static_cast<Mask>(frustum[i]);
    countRows(v, position[i], frustum[i], row_counts);
  }
  return static_cast<int64_t>(segs.size());
}

}  // namespace

CsrPattern runTileCpu(const Problem& tile, const WorkList& work, int threads, size_t budget,
                      CpuPass pass, int walk_lanes, bool skip_free_space, RunStats* stats) {
  const TileView v = hostView(tile, work);
  const int O = tile.orientations();
  const int64_t rows = static_cast<int64_t>(tile.cameras.size()) * O;
  return detail::withMask(O, [&](auto zero) {
    using Mask = decltype(zero);
    const auto t0 = Clock::now();
    std::vector<Mask> masks(static_cast<size_t>(v.threads));
    std::vector<unsigned long long> counts(static_cast<size_t>(rows), 0);
    std::atomic<int64_t> rays{0}, skipped{0};
    const bool batched = pass == CpuPass::kBatched;
    const int lanes = !batched ? 0 : (walk_lanes < 0 ? lockstepLanes() : walk_lanes);
    const BlockingBits bits = lanes > 0 ? BlockingBits::of(v.grid) : BlockingBits{};
    std::vector<size_t> box_runs;
    std::vector<kernels::TargetRun> runs;
    std::vector<int32_t> run_of;  // per tile target
    FreeSpace free;
    SkipPlan plan;
    if (batched) {
      runs = targetRuns(tile.targets, tile.boxes, &box_runs);
      run_of.resize(tile.targets.size());
      for (size_t r = 0; r < runs.size(); ++r)
        std::fill_n(run_of.begin() + runs[r].first, runs[r].count, static_cast<int32_t>(r));
      if (skip_free_space) plan = planSkipping(tile, v, runs, run_of, &free);
    }
    // A chunk of consecutive threads: one binary search for its first item, then step along.
    parallelFor(v.threads, threads, 4096, [&](int64_t b, int64_t e) {
      if (batched) {
        int64_t skip = 0;
        rays += countChunk(v, runs, run_of, bits, lanes, free, plan, b, e, masks.data(),
                           counts.data(), &skip);
        skipped += skip;
        return;
      }
      int64_t cast = 0;
      for (int64_t n = b, item = itemOf(v, b); n < e; ++n) {
        while (v.item_offset[item + 1] <= n) ++item;
        cast += countPair(v, n, item, masks.data(), counts.data());
      }
      rays += cast;
    });
    CsrPattern out;
    out.rows = rows;
    out.cols = static_cast<int64_t>(tile.targets.size());
    out.indptr.assign(static_cast<size_t>(rows) + 1, 0);
    std::inclusive_scan(counts.begin(), counts.end(), out.indptr.begin() + 1, std::plus<>(),
                        int64_t{0});
    const size_t base =
        detail::bytesFor(static_cast<int64_t>(tile.occupied.size()), tile.cameras.size(),
                         tile.targets.size(), tile.boxes.size(), O, v.items, v.threads);
    // On the CPU the budget bounds the passes' buffers only: V itself has to fit in host memory
    // whatever the tiling, and re-running a count pass to split the tile would only lose time.
    const size_t needed = base + static_cast<size_t>(out.nnz()) * 4;
    (void)budget;
    std::vector<unsigned long long> cursor(out.indptr.begin(), out.indptr.end() - 1);
    out.indices.resize(static_cast<size_t>(out.nnz()));
    parallelFor(v.threads, threads, 4096, [&](int64_t b, int64_t e) {
      for (int64_t n = b, item = itemOf(v, b); n < e; ++n) {
        while (v.item_offset[item + 1] <= n) ++item;
        fillPair(v, n, item, masks.data(), cursor.data(), out.indices.data());
      }
    });
    parallelFor(rows, threads, 256, [&](int64_t b, int64_t e) {
      for (int64_t r = b; r < e; ++r)
        std::sort(out.indices.begin() + out.indptr[r], out.indices.begin() + out.indptr[r + 1]);
    });
    if (stats) {
      stats->rays += rays;
      stats->skipped += skipped;
      stats->pairs += v.threads;
      stats->kernel_seconds += since(t0);
      stats->peak_tile_bytes = std::max(stats->peak_tile_bytes, needed);
    }
    return out;
  });
}

}  // namespace detail

namespace {

/// A tile's positions and its rows of V (position q's orientation o at row q · O + o).
struct TileResult {
  std::vector<int32_t> positions;
  CsrPattern csr;
};

/// The bytes a tile may take: the budget asked for, at most 80% of a GPU's free memory, 1 GiB
/// on the CPU by default; names the device in `st`.
size_t memoryBudget(const RunOptions& options, RunStats* st) {
  size_t budget = options.memory_budget_bytes;
  if (options.device == Device::kCuda) {
    std::string no;
    if (!cudaAvailable(&no)) throw Error(no, {"backend"});
    const size_t free = detail::cudaFreeBytes(&st->device_name);
    if (budget == 0 || budget > free) budget = free / 10 * 8;
  } else {
    st->device_name = "cpu (" +
                      std::to_string(options.threads > 0
                                         ? options.threads
                                         : static_cast<int>(std::thread::hardware_concurrency())) +
                      " threads)";
    if (budget == 0) budget = size_t{1} << 30;  // 1 GiB a tile keeps big maps in RAM on the CPU
  }
  return budget;
}

/// The global CSR: tile rows go to rows position · O + o.
CsrPattern assemble(const Problem& p, const std::vector<TileResult>& done) {
  const int O = p.orientations();
  const int64_t rows = static_cast<int64_t>(p.cameras.size()) * O;
  CsrPattern out;
  out.rows = rows;
  out.cols = static_cast<int64_t>(p.targets.size());
  out.indptr.assign(static_cast<size_t>(rows) + 1, 0);
  for (const auto& d : done)
    for (size_t q = 0; q < d.positions.size(); ++q)
      for (int o = 0; o < O; ++o) {
        const int64_t r = static_cast<int64_t>(q) * O + o;
        out.indptr[static_cast<size_t>(d.positions[q]) * O + o + 1] =
            d.csr.indptr[r + 1] - d.csr.indptr[r];
      }
  std::partial_sum(out.indptr.begin(), out.indptr.end(), out.indptr.begin());
  out.indices.resize(static_cast<size_t>(out.nnz()));
  for (const auto& d : done)
    for (size_t q = 0; q < d.positions.size(); ++q)
      for (int o = 0; o < O; ++o) {
        const int64_t r = static_cast<int64_t>(q) * O + o;
        std::copy(d.csr.indices.begin() + d.csr.indptr[r],
                  d.csr.indices.begin() + d.csr.indptr[r + 1],
                  out.indices.begin() + out.indptr[static_cast<size_t>(d.positions[q]) * O + o]);
      }
  return out;
}

}  // namespace

CsrPattern computeVisibility(const Problem& p, const RunOptions& options, RunStats* stats) {
  const auto t0 = Clock::now();
  const std::string why = p.check();
  if (!why.empty()) throw Error("dense bake problem is inconsistent: " + why);
  RunStats st;
  const size_t budget = memoryBudget(options, &st);
  std::deque<Tile> queue;
  for (auto& t : planTiles(p, budget)) queue.push_back(std::move(t));
  std::vector<TileResult> done;
  size_t positions_done = 0;
  while (!queue.empty()) {
    Tile t = std::move(queue.front());
    queue.pop_front();
    std::vector<int32_t> ids;
    const Problem crop = cropToTile(p, t, &ids);
    const WorkList work = makeWorkList(crop);
    CsrPattern csr;
    try {
      csr = options.device == Device::kCuda
                ? detail::runTileCuda(crop, work, budget, &st)
                : detail::runTileCpu(crop, work, options.threads, budget, options.cpu_pass,
                                     options.walk_lanes, options.skip_free_space, &st);
    } catch (const detail::TileTooLarge& big) {
      if (t.positions.size() < 2) {
        std::ostringstream m;
        m << "one viewpoint position needs " << (big.needed_bytes >> 20) << " MiB, more than the "
          << (budget >> 20) << " MiB memory budget; raise device_memory_mb";
        throw Error(m.str(), {"device_memory_mb"});
      }
      Tile a, b;
      const size_t half = t.positions.size() / 2;
      a.positions.assign(t.positions.begin(), t.positions.begin() + half);
      b.positions.assign(t.positions.begin() + half, t.positions.end());
      brickRange(p, a.positions, a.brick_lo, a.brick_hi);
      brickRange(p, b.positions, b.brick_lo, b.brick_hi);
      queue.push_front(std::move(b));
      queue.push_front(std::move(a));
      continue;
    }
    for (auto& col : csr.indices)
      col = ids[static_cast<size_t>(col)];  // ascending map: rows stay sorted
    ++st.tiles;
    positions_done += t.positions.size();
    done.push_back({std::move(t.positions), std::move(csr)});
    if (options.progress) options.progress(static_cast<double>(positions_done) / p.cameras.size());
  }
  CsrPattern out = assemble(p, done);
  st.seconds = since(t0);
  if (stats) *stats = st;
  return out;
}

}  // namespace vantage::densebake
