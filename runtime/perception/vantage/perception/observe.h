#pragma once
/// @file observe.h
/// The explored mask from a real point cloud (paper §4.3): transform the cloud into the map
/// frame, keep the points within a height tolerance of a container cell's top, voxelise at the
/// map resolution and mark those cells explored; the newly explored area is what the view added.
#include <cstdint>
#include <string>
#include <vector>

#include "vantage/core/point_cloud.h"
#include "vantage/runtime/bundle.h"
#include "vantage/runtime/search.h"

namespace vantage {

struct ObserveOptions {
  /// A point counts for a container cell when |z − the cell's top| ≤ this (m); 0: one voxel (the
  /// map resolution), which absorbs the voxel top's rounding up and the Kinect's axial noise to
  /// about 3 m.
  double height_tolerance_m = 0.0;
  int min_points_per_cell = 1;  ///< points a cell needs in one frame to count as seen
  /// Only points within the bake camera's depth range count (that is what V assumes); false:
  /// every finite point counts.
  bool clip_to_depth_range = true;
};

/// What one frame showed, and why points were not used.
struct Observation {
  int64_t points = 0;               ///< in the cloud
  int64_t non_finite = 0;           ///< NaN or inf (no return)
  int64_t out_of_range = 0;         ///< outside the camera's depth range
  int64_t off_map = 0;              ///< outside the map's potential grid
  int64_t off_container = 0;        ///< in the map but not on a container top
  int64_t used = 0;                 ///< on a container top
  std::vector<int32_t> seen_cells;  ///< container cells with min_points_per_cell points
  std::vector<int32_t> new_cells;   ///< of those, the ones not explored before
  double new_area_m2 = 0;
  /// Why the frame cannot be right, when it cannot ("" when it can): empty, all NaN, every point
  /// outside the depth range (wrong units?), none on the map (wrong frame or pose?).
  std::string problem;
  std::vector<std::string> warnings;  ///< e.g. nothing near any container (not wrong in itself)
};

/// Container cells as observe() needs them: a grid at the map resolution and each cell's
/// top-face centre. A column may hold several cells (the boards of a shelf).
struct ContainerCells {
  int32_t width = 0, height = 0;           ///< columns of the grid
  double origin_x_m = 0, origin_y_m = 0;   ///< the grid's lower-left corner
  double resolution_m = 0.05;              ///< the map resolution
  std::vector<std::array<float, 3>> tops;  ///< per cell: x, y, z of its top-face centre
  /// A bundle's cells (targets.npy over its potential map's grid).
  static ContainerCells of(const Bundle& b);
};

/// Observes frames against container cells. Holds a column lookup over their grid; observe() is
/// const and thread-safe.
class CloudObserver {
 public:
  /// @throws Error when the options are out of range or a cell lies outside the grid.
  CloudObserver(ContainerCells cells, const kernels::PinholeCamera& camera,
                const ObserveOptions& options = {});
  /// A bundle's cells and the camera it was baked with.
  explicit CloudObserver(const Bundle& b, const ObserveOptions& options = {});

  /// Observes `cloud`, whose frame is at T_map_cloud in the map (the camera pose for a cloud in
  /// the camera frame; identity for a cloud already registered into the map, whose VIEWPOINT
  /// then gives the sensor pose). `explored` (one flag per container cell, or empty for none)
  /// decides which seen cells are new; it is not changed.
  Observation observe(const PointCloud& cloud, const Eigen::Isometry3d& T_map_cloud,
                      const std::vector<uint8_t>& explored) const;

  /// The container cell of the column holding (x, y) whose top is nearest z, if within the
  /// tolerance; else -1.
  int32_t cellAt(double x_m, double y_m, double z_m) const;

  double toleranceM() const { return tolerance_m_; }
  int64_t cells() const { return static_cast<int64_t>(cells_.tops.size()); }
  double cellArea() const { return cells_.resolution_m * cells_.resolution_m; }

 private:
  ContainerCells cells_;
  kernels::PinholeCamera camera_;
  ObserveOptions options_;
  double tolerance_m_;
  /// The cells of each grid column (CSR: column c holds cells_in_column_[column_start_[c] ..
  /// column_start_[c + 1])), so a point finds its cell in O(cells in its column).
  std::vector<int32_t> column_start_, cells_in_column_;
  /// The cell at (column, z) or -1; kNoColumn when the column is outside the grid.
  static constexpr int32_t kNoColumn = -2;
  int32_t lookup(double x, double y, double z) const;
};

/// Marks an observation's new cells explored in the search state (NewA follows through Vᵀ).
/// @return how many were new.
int64_t applyObservation(const Observation& o, SearchState* state);

}  // namespace vantage
