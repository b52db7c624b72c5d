#pragma once
/// @file visibility.h
/// Which container cells each viewpoint sees (paper §4.1): the sparse boolean matrix V (rows =
/// viewpoints, position-major and orientation-minor; columns = container cells), computed by one
/// of the backends (BakeOptions::backend; precompute/visibility/ holds one file per backend).

#include <cstdint>
#include <string>
#include <vector>

#include "vantage/core/progress.h"
#include "vantage/core/sparse.h"
#include "vantage/densebake/problem.h"
#include "vantage/precompute/bake_options.h"
#include "vantage/precompute/containers.h"
#include "vantage/precompute/ray_scene.h"
#include "vantage/precompute/viewpoints.h"
#include "vantage/precompute/voxel_map.h"

namespace vantage {

struct VisibilityStats {
  int64_t rays = 0;            ///< occlusion or pixel rays cast
  int64_t rays_skipped = 0;    ///< cpu-dda: segments not walked, known clear (FreeSpace)
  int64_t pairs_tested = 0;    ///< (position, target) pairs within range
  double seconds = 0;          ///< the whole call, wall clock
  double seconds_setup = 0;    ///< building the Embree scene, the OcTree or the bit grid
  double ray_seconds = 0;      ///< time inside ray casting calls, summed over threads
                               ///< (cpu-dda, cuda: the count and fill passes, wall clock)
  int tiles = 0;               ///< cpu-dda, cuda: tiles the map was split into
  int64_t occluder_faces = 0;  ///< embree backends: the merged voxel faces in the scene
  std::string device;          ///< where the rays ran
};

/// What to compute, beyond the options: a sample of positions, or the frustum stage alone.
struct VisibilityRequest {
  /// When set, only these positions' rows are computed (the others stay empty), for sampled
  /// comparisons and benchmarks.
  const std::vector<int64_t>* only_positions = nullptr;
  /// false skips occlusion (every frustum-visible pair counts): the floor of the
  /// target-centric stage's cost without rays, for the benchmark (embree and reference).
  bool cast_rays = true;
  ProgressFn progress;

  VisibilityRequest() = default;
  /// Only the rows of `positions` (e.g. computeVisibility(..., &stats, {&sample})).
  VisibilityRequest(const std::vector<int64_t>* positions) : only_positions(positions) {}  // NOLINT
};

/// Computes V with options.backend. Columns of each row are sorted; cols = target count.
/// @throws Error on invalid options or an unavailable backend (cuda without a device).
CsrPattern computeVisibility(const VoxelMap& map, const Targets& targets, const Viewpoints& vps,
                             const BakeOptions& options, VisibilityStats* stats = nullptr,
                             const VisibilityRequest& request = {});

/// The camera axes of each orientation of `vps` (its yaw, the options' pitch plus its tilt).
std::vector<kernels::CameraAxes> orientationAxes(const Viewpoints& vps, const BakeOptions& options);
/// The bake's pair test over `axes` (which must outlive it): camera, incidence limit, reach.
kernels::PairTest pairTest(const BakeOptions& options,
                           const std::vector<kernels::CameraAxes>& axes);

/// The cpu-dda / cuda bake input: the map as brick-packed occupied/unknown bits, the camera,
/// the camera centres of `positions` (all when empty) and the container cells.
densebake::Problem denseProblem(const VoxelMap& map, const Targets& targets, const Viewpoints& vps,
                                const BakeOptions& options,
                                const std::vector<int64_t>& positions = {});

/// A box of voxels of the map's grid: indices lo[a] <= i < hi[a].
struct VoxelBox {
  int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
};

/// The faces between blocking voxels (occupied, and unknown when it occludes; outside the map
/// counts as unknown) and the rest, coplanar neighbours merged greedily into rectangles. With
/// `regions`, only the faces of blocking voxels inside one of them (clamped to the grid): a
/// segment that stays a voxel inside the regions meets exactly the faces it meets in the whole
/// map.
QuadMesh exposedFaces(const VoxelMap& map, bool unknown_occludes,
                      const std::vector<VoxelBox>& regions = {});

}  // namespace vantage
