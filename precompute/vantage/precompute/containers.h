#pragma once
/// @file containers.h
/// Container surfaces from a 3D map (paper §3) and the floor their heights are measured from.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "vantage/kernels/visibility.h"
#include "vantage/precompute/bake_options.h"
#include "vantage/precompute/semantics.h"
#include "vantage/precompute/voxel_map.h"

namespace vantage {

/// The floor: the height with the most columns whose lowest seen surface (the top of the lowest
/// occupied run, with free space right above) is there. @return its top-face height (m, map frame).
/// @throws Error when the map has no such surface.
double detectFloorHeight(const VoxelMap& map);

/// One container: a connected set of surface cells of one class.
struct Container {
  int id = 0;  ///< 1-based; 0 in the label image means none
  std::string cls, name;
  bool hand_given = false;
  double area_m2 = 0, height_m = 0;            ///< cell count · r², median top height
  std::vector<std::array<double, 2>> outline;  ///< convex hull of its cells, CCW
  int64_t first_target = 0, target_count = 0;  ///< its cells in Targets
};

/// Container cells: the top-face centre of each surface voxel, grouped by container.
struct Targets {
  std::vector<std::array<float, 3>> points;  ///< x, y, z (m)
  std::vector<int32_t> container;            ///< container id per point
  std::vector<int64_t> voxel;                ///< VoxelMap index of the surface voxel
};

/// The targets container by container, with each one's xy box (the reach test's input).
std::vector<kernels::TargetBox> targetBoxes(const Targets& targets);

/// A horizontal surface found in the map but rejected (for the "no container found" message).
struct SurfaceCandidate {
  double height_m = 0, area_m2 = 0;
  std::string rejected_because;
};

struct ContainerResult {
  std::vector<Container> containers;
  Targets targets;
  std::vector<SurfaceCandidate> rejected;
  double total_area_m2 = 0;
};

/// Paper §3: occupied voxels whose top lies in a class's height band, with clearance_m of free
/// space above (objects up to max_object_height_m tall may stand on them), grouped into
/// 8-connected containers of one height (±1 voxel), filtered by the class's area range.
/// @throws Error listing what was rejected (heights, areas, rule) when nothing is found.
ContainerResult extractContainers(const VoxelMap& map, const Semantics& semantics,
                                  const BakeOptions& options);

}  // namespace vantage
