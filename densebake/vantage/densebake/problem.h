#pragma once
/// @file problem.h
/// The dense visibility bake shared by the cpu-dda and cuda backends: a self-contained problem
/// (a brick-packed occupancy grid, the camera, the viewpoint positions and the container cells)
/// and the pipeline that turns it into V in CSR form, tile by tile, on the CPU or on a GPU.
/// Plain C++ over the kernels/ headers and core's error and CSR types; nothing else, so that the
/// standalone GPU check (bench/gpu_check) builds with CMake and nvcc alone.
///
/// Pipeline per tile (a rectangle of positions and the part of the grid within the camera's
/// reach of it): work items (position, container box within reach) → one thread per
/// (item, cell): count pass (per-orientation mask of each pair, row counts) → exclusive scan
/// (row pointers) → fill pass (column indices) → sort each row. The CPU and the GPU run the same
/// pass bodies (pair_passes.h).

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "vantage/core/sparse.h"
#include "vantage/kernels/camera.h"
#include "vantage/kernels/grid_view.h"
#include "vantage/kernels/occupancy_view.h"
#include "vantage/kernels/visibility.h"

namespace vantage::densebake {

using kernels::TargetBox;

struct Problem {
  kernels::GridGeometry grid;      ///< size: whole bricks (kernels::kBrickVoxels)
  std::vector<uint64_t> occupied;  ///< brick words (kernels/occupancy_view.h)
  std::vector<uint64_t> unknown;   ///< brick words; padding voxels are unknown
  /// The block of bricks the words hold: all of them, or a tile's crop (the geometry stays the
  /// whole grid's, so that every ray is computed exactly as without tiles).
  int32_t block_lo[3] = {0, 0, 0}, block_size[3] = {0, 0, 0};
  bool unknown_occludes = true;
  kernels::PinholeCamera camera;
  std::vector<kernels::CameraAxes> axes;  ///< per orientation, 1 to 64
  double sin_incidence = 0.0;
  double target_epsilon_m = 1e-3;
  std::vector<std::array<float, 3>> cameras;  ///< camera centre per position (rows p·O + o)
  std::vector<std::array<float, 3>> targets;  ///< top-face centre per container cell (columns)
  std::vector<TargetBox> boxes;               ///< the targets, box by box, in order

  int orientations() const { return static_cast<int>(axes.size()); }
  double reach() const { return kernels::maxSeeingDistance(camera); }
  kernels::OccupancyGridView view() const;
  /// @return an empty string when consistent, else what is wrong.
  std::string check() const;
};

/// A block of positions and the brick range [lo, hi) of the grid their cameras can see.
struct Tile {
  std::vector<int32_t> positions;  ///< indices into Problem::cameras, ascending
  int32_t brick_lo[3] = {0, 0, 0}, brick_hi[3] = {0, 0, 0};
};

/// Work items of one tile: (position, box) pairs within reach, and the thread numbering over
/// their cells (item n owns threads [offset[n], offset[n+1])).
struct WorkList {
  std::vector<int32_t> position;      ///< tile-local position index
  std::vector<int64_t> first_target;  ///< the box's first cell (tile-local target index)
  std::vector<int64_t> offset;        ///< items + 1, exclusive prefix sum of box sizes
  int64_t threads() const { return offset.empty() ? 0 : offset.back(); }
  int64_t items() const { return static_cast<int64_t>(position.size()); }
};

enum class Device { kCpu, kCuda };

/// How the CPU runs the count pass; both give the same V.
enum class CpuPass {
  /// Per chunk of pairs: runs of 32 cells culled by the frustum planes, then the chunk's walks
  /// eight at a time in AVX-512 lanes (lockstep_walk.h), or one by one without AVX-512.
  kBatched,
  /// One pair after the other, each walked alone, as a GPU thread runs it (countPair): the CPU
  /// pass before the batched one, kept as the benchmarks' baseline.
  kPerPair,
};

struct RunOptions {
  Device device = Device::kCpu;
  CpuPass cpu_pass = CpuPass::kBatched;
  /// Lanes of the batched pass's lock-step walk (segmentsClear): −1 lockstepLanes() (what this
  /// CPU and VANTAGE_DDA_LOCKSTEP allow), 0 the scalar walk, 4 (AVX2) or 8 (AVX-512).
  int walk_lanes = -1;
  /// Empty-space skipping in the batched pass (free_space.h): the segments a summed-volume
  /// table of the blocking voxels finds clear are not walked. The same V either way.
  bool skip_free_space = true;
  /// Memory one tile may use (bytes); 0: no limit on the CPU, 80% of the free device memory on a
  /// GPU. Maps that do not fit are split into tiles.
  size_t memory_budget_bytes = 0;
  int threads = 0;  ///< CPU threads; 0: all cores
  /// Called after each tile with the fraction done.
  std::function<void(double)> progress;
};

struct RunStats {
  int64_t pairs = 0;           ///< (position, cell) pairs tested (cells of boxes within reach)
  int64_t rays = 0;            ///< occlusion walks (pairs inside some frustum)
  int64_t skipped = 0;         ///< pairs inside some frustum not walked: FreeSpace found them clear
  int tiles = 0;               ///< tiles run (after any split)
  double seconds = 0;          ///< the whole call
  double kernel_seconds = 0;   ///< count + fill passes (device time on a GPU)
  size_t peak_tile_bytes = 0;  ///< the largest tile's buffers
  std::string device_name;
};

/// Bytes a tile needs for its inputs and passes (without the column indices, known after the
/// count pass).
size_t tileBytes(const Problem& p, const Tile& t, int64_t threads, int64_t items);

/// Splits the positions into square xy tiles, halving the side until every tile's
/// tileBytes() fits `budget_bytes` (0: one tile). Every position is in exactly one tile.
std::vector<Tile> planTiles(const Problem& p, size_t budget_bytes);

/// The tile's own problem: its positions' cameras, the bricks [lo, hi) of the grid, and the boxes
/// within reach of the tile (their targets renumbered; `target_ids` maps tile-local target indices
/// back to p's).
Problem cropToTile(const Problem& p, const Tile& t, std::vector<int32_t>* target_ids);

/// The boxes' cells cut into runs of at most kernels::kTargetRunCells (a box's first run starts
/// at its first cell), with their bounds: box n's runs are [(*box_runs)[n], (*box_runs)[n + 1]),
/// and (*box_bounds)[n], when asked for, bounds all its cells. The frustum stages cull a run as
/// a whole (kernels::runCandidates) before they test its cells.
inline std::vector<kernels::TargetRun> targetRuns(
    const std::vector<std::array<float, 3>>& targets, const std::vector<TargetBox>& boxes,
    std::vector<size_t>* box_runs, std::vector<kernels::TargetRun>* box_bounds = nullptr) {
  std::vector<kernels::TargetRun> runs;
  box_runs->clear();
  auto grow = [](kernels::TargetRun& r, const std::array<float, 3>& p) {
    for (int a = 0; a < 3; ++a) {
      r.lo[a] = r.count ? std::min(r.lo[a], static_cast<double>(p[a])) : p[a];
      r.hi[a] = r.count ? std::max(r.hi[a], static_cast<double>(p[a])) : p[a];
    }
    ++r.count;
  };
  for (const TargetBox& b : boxes) {
    box_runs->push_back(runs.size());
    kernels::TargetRun all;
    all.first = b.first;
    for (int64_t t = b.first; t < b.first + b.count; ++t) {
      if ((t - b.first) % kernels::kTargetRunCells == 0) {
        runs.emplace_back();
        runs.back().first = t;
      }
      grow(runs.back(), targets[static_cast<size_t>(t)]);
      grow(all, targets[static_cast<size_t>(t)]);
    }
    if (box_bounds) box_bounds->push_back(all);
  }
  box_runs->push_back(runs.size());
  return runs;
}

/// The (position, box) pairs within reach, in position order.
WorkList makeWorkList(const Problem& p);

/// Runs the pipeline on the whole problem. @throws vantage::Error on inconsistent input, an
/// unavailable device, or a tile that cannot fit the memory budget.
/// @return V (rows = positions × orientations, position-major; cols = targets), rows sorted.
CsrPattern computeVisibility(const Problem& p, const RunOptions& options,
                             RunStats* stats = nullptr);

/// Whether the CUDA backend can run here. @param[out] why when not: what to do instead.
bool cudaAvailable(std::string* why);

}  // namespace vantage::densebake
