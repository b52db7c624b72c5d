#pragma once
/// @file voxel_map.h
/// A dense, bit-packed copy of an occupancy map: per voxel an occupied and a free bit (neither =
/// unknown) over a grid aligned with OctoMap's key lattice. The form the bake and the map builder
/// work in; converts to and from octomap::OcTree.

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "vantage/kernels/grid_view.h"

namespace octomap {
class OcTree;
}

namespace vantage {

class VoxelMap {
 public:
  VoxelMap() = default;
  /// An all-unknown map over `grid` (whose origin must lie on the OctoMap lattice of its
  /// resolution: a multiple of the resolution on every axis).
  explicit VoxelMap(const kernels::GridGeometry& grid);
  /// Expands every leaf of `tree` over the bounds of its known voxels (plus `margin_voxels`).
  static VoxelMap fromOcTree(const octomap::OcTree& tree, int margin_voxels = 1);

  const kernels::GridGeometry& grid() const { return grid_; }
  /// Occupied wins over free when both bits were set (a voxel hit by one ray, crossed by another).
  bool occupied(int64_t index) const { return get(occ_, index); }
  bool free(int64_t index) const { return get(free_, index) && !get(occ_, index); }
  bool unknown(int64_t index) const { return !occupied(index) && !free(index); }
  /// Thread-safe setters (atomic OR; a read first skips most of them).
  void setOccupied(int64_t index) { set(occ_, index); }
  void setFree(int64_t index) { set(free_, index); }
  enum class State : uint8_t { kUnknown = 0, kOccupied = 1, kFree = 2 };
  State state(int64_t index) const {
    return occupied(index) ? State::kOccupied : (free(index) ? State::kFree : State::kUnknown);
  }
  /// State at a world point (unknown outside the grid).
  State stateAt(double x, double y, double z) const;

  /// The OcTree of this map (clamped log-odds; uniform blocks pruned), built through OctoMap's
  /// binary stream format, so no voxel-level node is ever allocated.
  std::unique_ptr<octomap::OcTree> toOcTree() const;

 private:
  static bool get(const std::vector<uint64_t>& b, int64_t i) {
    return (b[static_cast<size_t>(i >> 6)] >> (i & 63)) & 1;
  }
  static void set(std::vector<uint64_t>& b, int64_t i) {
    std::atomic_ref<uint64_t> w(b[static_cast<size_t>(i >> 6)]);
    const uint64_t mask = uint64_t{1} << (i & 63);
    if (!(w.load(std::memory_order_relaxed) & mask)) w.fetch_or(mask, std::memory_order_relaxed);
  }
  kernels::GridGeometry grid_;
  std::vector<uint64_t> occ_, free_;
};

}  // namespace vantage
