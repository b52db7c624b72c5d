#pragma once
/// @file viewpoints.h
/// Viewpoints (DESIGN: every navigable cell of the viewpoint grid × K yaws × tilts).

#include <array>
#include <cstdint>
#include <vector>

#include "vantage/precompute/bake_options.h"
#include "vantage/precompute/potential_map.h"

namespace vantage {

/// Viewpoint positions on the navigable viewpoint grid and their orientations. Viewpoint v is
/// position v / orientations(), orientation v % orientations() (the rows of V).
struct Viewpoints {
  int grid_width = 0, grid_height = 0;  ///< viewpoint grid (stride viewpoint_stride_m)
  double stride_m = 0.1, origin_x_m = 0, origin_y_m = 0;
  std::vector<std::array<float, 2>> positions;  ///< x, y (m) of each navigable grid cell
  std::vector<int32_t> cell;                    ///< its grid index (row-major)
  std::vector<double> yaw_rad, tilt_rad;        ///< per orientation o (yaw-major over tilts)
  int orientations() const { return static_cast<int>(yaw_rad.size()); }
  int64_t count() const { return static_cast<int64_t>(positions.size()) * orientations(); }
};

/// @throws Error when viewpoint_stride_m is not a whole multiple of the map resolution, or no
///         cell is navigable.
Viewpoints makeViewpoints(const PotentialMap& potential, const BakeOptions& options);

}  // namespace vantage
