#pragma once
/// @file bundle.h
/// The bake bundle as the robot reads it: validated (format version, file hashes, optionally the
/// map it was baked for), with the big arrays memory-mapped rather than copied.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "vantage/core/bundle_format.h"
#include "vantage/core/geometry.h"
#include "vantage/core/map_server.h"
#include "vantage/core/npy.h"
#include "vantage/core/sparse.h"

namespace vantage {

struct BundleLoadOptions {
  bool verify_hashes = true;           ///< check every file against manifest.json
  std::filesystem::path expected_map;  ///< when set, the bundle must have been baked from it
};

class Bundle {
 public:
  /// @throws Error with the fix ("re-run vantage bake ...") when the folder is not a bundle, its
  ///         version is not bundle::kFormatVersion, a file is missing or modified, or it was baked
  ///         for another map.
  static Bundle load(const std::filesystem::path& dir, const BundleLoadOptions& options = {});
  /// A writer's read-back of the bundle it staged (writeBundle's read_back): load() with every
  /// check, the hashes included, the Bundle itself dropped.
  /// @throws Error as load() does.
  static void readBack(const std::filesystem::path& staged);

  // Viewpoint grid (the travel-time grid): cell (u, v) centre = origin + (u + 0.5, v + 0.5)·stride.
  int grid_width = 0, grid_height = 0;
  double stride_m = 0.1, origin_x_m = 0, origin_y_m = 0;
  double resolution_m = 0.05;  ///< of the map (area of a container cell = resolution²)
  double total_area_m2 = 0;
  int orientations = 0;
  std::vector<double> yaw_rad;                  ///< per orientation
  std::vector<double> tilt_rad;                 ///< per orientation, added to the camera's pitch
  std::vector<std::array<float, 2>> positions;  ///< per position (row p·orientations + o of V)
  std::vector<int32_t> position_of_cell;        ///< grid cell → position index, or -1
  std::vector<int32_t> cell_of_position;
  MappedNpy targets;              ///< M×4 float32: x, y, z, container id
  MappedNpy v_offsets, v_rows;    ///< V: viewpoints × cells, packed (sparse.h's PackedPattern)
  MappedNpy vt_offsets, vt_rows;  ///< Vᵀ: cells × viewpoints, packed
  OccupancyGrid2D potential;      ///< for plots
  std::vector<std::string> container_class;  ///< per container id − 1 (containers.json)
  bundle::Manifest manifest;                 ///< manifest.json, validated
  std::filesystem::path dir;

  int64_t viewpoints() const { return static_cast<int64_t>(positions.size()) * orientations; }
  int64_t cells() const { return targets.shape().empty() ? 0 : targets.shape()[0]; }
  /// V's rows, decoded where they lie in the mapped files (checked by load()).
  PackedRows visibility() const {
    return {viewpoints(), cells(), v_offsets.as<int64_t>(), v_rows.as<uint8_t>()};
  }
  /// Vᵀ's rows: the viewpoints that see each container cell.
  PackedRows visibilityT() const {
    return {cells(), viewpoints(), vt_offsets.as<int64_t>(), vt_rows.as<uint8_t>()};
  }
  double cellArea() const { return resolution_m * resolution_m; }
  /// The container (id from 1) that container cell `cell` lies on (targets' 4th column).
  int32_t containerOf(int64_t cell) const {
    return static_cast<int32_t>(targets.as<float>()[4 * cell + 3]);
  }
  /// The grid cell holding (x, y), or -1 outside the grid.
  int32_t cellAt(double x, double y) const;
  // Viewpoints: row v of V is position v / orientations seen at orientation v % orientations.
  int64_t positionOf(int64_t viewpoint) const { return viewpoint / orientations; }
  int orientationOf(int64_t viewpoint) const { return static_cast<int>(viewpoint % orientations); }
  int64_t viewIndex(int64_t position, int orientation) const {
    return position * orientations + orientation;
  }
  /// Where viewpoint v puts the robot: its position (float32 in the bundle) and yaw.
  Pose2 viewPose(int64_t viewpoint) const {
    const auto& xy = positions[static_cast<size_t>(positionOf(viewpoint))];
    return {xy[0], xy[1], yaw_rad[static_cast<size_t>(orientationOf(viewpoint))]};
  }
  /// The camera's tilt at viewpoint v, beyond the mount's pitch (0 for bundles without tilts).
  double viewTilt(int64_t viewpoint) const {
    return tilt_rad[static_cast<size_t>(orientationOf(viewpoint))];
  }
  /// The centre of viewpoint-grid cell `cell` (x, y in metres).
  std::array<double, 2> gridCellCentre(int32_t cell) const {
    return {origin_x_m + (cell % grid_width + 0.5) * stride_m,
            origin_y_m + (cell / grid_width + 0.5) * stride_m};
  }
  /// @throws Error naming the range when `viewpoint` is not a row of V.
  void checkViewpoint(int64_t viewpoint) const;
  /// Where viewpoint v puts the camera: T_map_camera (optical frame) from the bake's mount.
  Eigen::Isometry3d cameraPose(int64_t viewpoint) const;
  /// The bake's coverage ceiling: the share of the container area some viewpoint reachable from
  /// the start sees (manifest "coverage"); NaN for bundles baked before it was recorded.
  double coverageCeiling() const { return coverage_ceiling_; }
  /// Bytes of the mapped arrays (what memory the bundle takes when touched).
  size_t mappedBytes() const;

 private:
  double coverage_ceiling_ = 0;  ///< read from the manifest once, by load()
};

}  // namespace vantage
