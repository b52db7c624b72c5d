#pragma once
/// @file potential_map.h
/// The potential location map (paper Fig. 3): the 2D grid of unknown / free / occupied /
/// container cells at the map resolution, and where the robot can stand.

#include <cstdint>
#include <vector>

#include "vantage/precompute/bake_options.h"
#include "vantage/precompute/containers.h"
#include "vantage/precompute/voxel_map.h"

namespace vantage {

struct PotentialMap {
  enum class Cell : uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2, kContainer = 3 };
  int width = 0, height = 0;
  double resolution_m = 0.05, origin_x_m = 0, origin_y_m = 0;
  std::vector<Cell> cells;         ///< row-major, row 0 at y = origin
  std::vector<int32_t> labels;     ///< container id per cell (0 = none)
  std::vector<uint8_t> navigable;  ///< free after inflating obstacles and unknown by the radius
  size_t at(int ix, int iy) const { return static_cast<size_t>(iy) * width + ix; }
};

/// Occupied: anything in the obstacle band; free: no obstacle and most of the band seen free;
/// container cells from `containers`; navigable: free with no other cell within robot_radius_m.
PotentialMap buildPotentialMap(const VoxelMap& map, const ContainerResult& containers,
                               const BakeOptions& options);

}  // namespace vantage
