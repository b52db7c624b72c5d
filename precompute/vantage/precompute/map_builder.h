#pragma once
/// @file map_builder.h
/// World → OctoMap the way a robot would have mapped it: simulated 3D scans (Embree ray casting
/// against the world's triangles) from sensor positions sampled over the navigable floor; voxels a
/// ray ends in are occupied, voxels it passes are free, everything never seen stays unknown
/// (inside furniture, behind walls, outside the building).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/core/geometry.h"
#include "vantage/core/progress.h"
#include "vantage/kernels/grid_view.h"
#include "vantage/precompute/world.h"

namespace octomap {
class OcTree;
}

namespace vantage {

struct MapOptions {
  double resolution_m = 0.05;  ///< OctoMap voxel edge
  double scan_stride_m = 1.0;  ///< spacing of scan positions over the navigable floor
  std::vector<double> sensor_heights_m{0.4, 1.0, 1.6};  ///< sensor heights above the floor
  double angular_step_deg = 1.0;                        ///< elevation step of the spherical scan
  double max_range_m = 10.0;         ///< longer returns only clear space up to this range
  double robot_radius_m = 0.20;      ///< footprint of the mapping robot
  double floor_max_height_m = 0.35;  ///< a column's floor is its highest surface below this
  double body_min_height_m = 0.10;   ///< surfaces lower than this above the floor (thresholds,
                                     ///< carpets) do not block the robot
  double margin_m = 0.10;            ///< grid extends this far beyond the world's triangles
  /// "dense": carve free space with a 3D DDA into a dense grid, then build the OcTree (fast);
  /// "octomap": OcTree::insertPointCloud per scan (the standard way; slow; a baseline).
  std::string insertion = "dense";
  uint64_t seed = 1;               ///< rotates each scan's ray pattern reproducibly
  std::vector<Pose2> extra_seeds;  ///< scan here too and keep their navigable regions

  /// @param[out] error what is wrong, when invalid.
  /// @return whether every option is in range.
  bool isValid(std::string* error) const;
};

struct MapBuildStats {
  int64_t navigable_cells = 0;  ///< 2D cells the mapping robot can stand on (kept region)
  int64_t scan_positions = 0;
  int64_t scans = 0;  ///< positions × sensor heights
  int64_t rays = 0;
  int64_t ray_hits = 0;                 ///< rays that returned within max range
  int64_t surface_voxels = 0;           ///< voxels the world's triangles touch
  int64_t observed_surface_voxels = 0;  ///< of those, the ones a ray ended in
  double seconds_voxelize = 0, seconds_navigable = 0, seconds_scan = 0, seconds_octree = 0;
  kernels::GridGeometry grid;  ///< the dense grid the scans were carved in
};

struct MapResult {
  std::unique_ptr<octomap::OcTree> tree;
  MapBuildStats stats;
  MapResult();
  MapResult(MapResult&&) noexcept;
  ~MapResult();
};

/// Builds the map. Deterministic for given inputs and options (independent of thread count).
/// @throws Error when the options are invalid, the world is empty, a start pose is not navigable
///         or no navigable floor exists.
MapResult buildMap(const World& world, const MapOptions& options, const ProgressFn& progress = {});

/// The dense grid covering a world at a resolution, aligned to OctoMap's voxel lattice.
kernels::GridGeometry gridForWorld(const World& world, double resolution_m, double margin_m);

/// Conservative surface voxelisation: 1 for every voxel a triangle (or plane) touches.
/// Exact triangle/box overlap (separating axis test).
std::vector<uint8_t> voxelizeSurfaces(const World& world, const kernels::GridGeometry& grid);

}  // namespace vantage
