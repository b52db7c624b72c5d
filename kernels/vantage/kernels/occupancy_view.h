#pragma once
/// @file occupancy_view.h
/// A dense, bit-packed occupancy grid: an occupied and an unknown bit per voxel (neither = free),
/// stored brick by brick. Each 4 × 4 × 4 brick is one 64-bit word, bit (k&3)·16 + (j&3)·4 + (i&3),
/// bricks x fastest; so "is anything in this brick blocking?" is one load, which lets a ray skip
/// empty 4-voxel bricks (kernels/visibility.h). The storage belongs to the caller (host or device
/// memory); the grid's size is a whole number of bricks (padding voxels are unknown). The words may
/// cover only a block of the grid's bricks (a tile's crop): the geometry, and so every ray's
/// arithmetic, stays that of the whole grid, and only voxels inside the block may be looked up.

#include <cstdint>

#include "vantage/kernels/grid_view.h"
#include "vantage/kernels/host_device.h"

namespace vantage::kernels {

constexpr int32_t kBrickVoxels = 4;  ///< brick edge in voxels (4³ = 64 bits)

struct OccupancyGridView {
  GridGeometry grid;                   ///< size: multiples of kBrickVoxels
  const uint64_t* occupied = nullptr;  ///< one word per brick
  const uint64_t* unknown = nullptr;   ///< one word per brick
  bool unknown_occludes = true;        ///< unknown voxels (and leaving the grid) block the view
  int32_t block_lo[3] = {0, 0, 0};     ///< first brick held by the words, per axis
  int32_t block_size[3] = {0, 0, 0};   ///< bricks held per axis (0: the whole grid)

  /// The brick grid: same origin, edge kBrickVoxels · resolution.
  VANTAGE_HOST_DEVICE GridGeometry bricks() const {
    GridGeometry b = grid;
    b.resolution_m = grid.resolution_m * kBrickVoxels;
    for (int a = 0; a < 3; ++a) b.size[a] = grid.size[a] / kBrickVoxels;
    return b;
  }
  /// Bricks held along axis a.
  VANTAGE_HOST_DEVICE int32_t blockSize(int a) const {
    return block_size[a] > 0 ? block_size[a] : grid.size[a] / kBrickVoxels;
  }
  /// Words held.
  VANTAGE_HOST_DEVICE int64_t brickCount() const {
    return static_cast<int64_t>(blockSize(0)) * blockSize(1) * blockSize(2);
  }
  /// The word of voxel (i, j, k), which must lie in the held block.
  VANTAGE_HOST_DEVICE int64_t brickOf(int32_t i, int32_t j, int32_t k) const {
    return (static_cast<int64_t>(k / kBrickVoxels - block_lo[2]) * blockSize(1) +
            (j / kBrickVoxels - block_lo[1])) *
               blockSize(0) +
           (i / kBrickVoxels - block_lo[0]);
  }
  VANTAGE_HOST_DEVICE static uint32_t bitOf(int32_t i, int32_t j, int32_t k) {
    return static_cast<uint32_t>(((k & 3) << 4) | ((j & 3) << 2) | (i & 3));
  }
  /// Blocking bits of brick b: occupied, plus unknown where unknown occludes.
  VANTAGE_HOST_DEVICE uint64_t blockingWord(int64_t b) const {
    return occupied[b] | (unknown_occludes ? unknown[b] : uint64_t{0});
  }
  VANTAGE_HOST_DEVICE bool isOccupied(int32_t i, int32_t j, int32_t k) const {
    return (occupied[brickOf(i, j, k)] >> bitOf(i, j, k)) & 1u;
  }
  VANTAGE_HOST_DEVICE bool isUnknown(int32_t i, int32_t j, int32_t k) const {
    return (unknown[brickOf(i, j, k)] >> bitOf(i, j, k)) & 1u;
  }
  VANTAGE_HOST_DEVICE bool blocked(int32_t i, int32_t j, int32_t k) const {
    return (blockingWord(brickOf(i, j, k)) >> bitOf(i, j, k)) & 1u;
  }
};

}  // namespace vantage::kernels
