#pragma once
/// @file grid_view.h
/// A dense, axis-aligned voxel grid described by plain numbers: origin (the min corner of voxel
/// (0,0,0), metres), edge length (metres) and size in voxels. No allocation: the storage belongs
/// to the caller. Voxel (i, j, k) covers [origin + i*res, origin + (i+1)*res) on each axis, the
/// same half-open convention as OctoMap keys, so a grid whose origin lies on OctoMap's lattice
/// maps voxel indices to OcTree keys by a constant offset.

#include <cmath>
#include <cstdint>

#include "vantage/kernels/host_device.h"

namespace vantage::kernels {

struct GridGeometry {
  double origin_m[3] = {0.0, 0.0, 0.0};  ///< min corner of voxel (0, 0, 0)
  double resolution_m = 0.05;            ///< voxel edge length
  int32_t size[3] = {0, 0, 0};           ///< voxels along x, y, z

  VANTAGE_HOST_DEVICE int64_t voxelCount() const {
    return static_cast<int64_t>(size[0]) * size[1] * size[2];
  }
  /// Linear index, x fastest. The caller guarantees that (i, j, k) is inside.
  VANTAGE_HOST_DEVICE int64_t index(int32_t i, int32_t j, int32_t k) const {
    return (static_cast<int64_t>(k) * size[1] + j) * size[0] + i;
  }
  VANTAGE_HOST_DEVICE bool contains(int32_t i, int32_t j, int32_t k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < size[0] && j < size[1] && k < size[2];
  }
  /// Index of the voxel holding coordinate c along axis a (may lie outside the grid).
  VANTAGE_HOST_DEVICE int32_t cellOf(int a, double c) const {
    return static_cast<int32_t>(floor((c - origin_m[a]) / resolution_m));
  }
  /// Centre of voxel index v along axis a.
  VANTAGE_HOST_DEVICE double centreOf(int a, int32_t v) const {
    return origin_m[a] + (static_cast<double>(v) + 0.5) * resolution_m;
  }
  /// OctoMap key (depth 16) of voxel index v along axis a; the origin lies on the key lattice.
  VANTAGE_HOST_DEVICE uint16_t keyOf(int a, int32_t v) const {
    return static_cast<uint16_t>(v + static_cast<int32_t>(floor(origin_m[a] / resolution_m + 0.5)) +
                                 kOctomapKeyOffset);
  }
  /// Voxel index along axis a of an OctoMap key (may lie outside the grid).
  VANTAGE_HOST_DEVICE int32_t cellOfKey(int a, uint16_t key) const {
    return static_cast<int32_t>(key) - kOctomapKeyOffset -
           static_cast<int32_t>(floor(origin_m[a] / resolution_m + 0.5));
  }
  /// OctoMap's key offset for a tree of depth 16 (tree_max_val): key = floor(c / r) + 32768.
  static constexpr int32_t kOctomapKeyOffset = 32768;
};

/// The OctoMap key (depth 16) of coordinate c at resolution r, as OcTree::coordToKey computes it.
VANTAGE_HOST_DEVICE inline uint16_t octomapKey(double c, double resolution_m) {
  return static_cast<uint16_t>(static_cast<int32_t>(floor(c / resolution_m)) +
                               GridGeometry::kOctomapKeyOffset);
}

}  // namespace vantage::kernels
