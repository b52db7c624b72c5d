#pragma once
/// @file bake.h
/// The offline bake (paper §3–4), stage by stage: containers (containers.h) → potential location
/// map (potential_map.h) → viewpoints (viewpoints.h) → visibility V (visibility.h) and Vᵀ →
/// strengths (strengths.h). The bundle writer is bundle_writer.h.

#include <map>
#include <string>

#include "vantage/core/progress.h"
#include "vantage/core/sparse.h"
#include "vantage/kernels/grid_view.h"
#include "vantage/precompute/bake_options.h"
#include "vantage/precompute/containers.h"
#include "vantage/precompute/coverage.h"
#include "vantage/precompute/potential_map.h"
#include "vantage/precompute/semantics.h"
#include "vantage/precompute/shard.h"
#include "vantage/precompute/strengths.h"
#include "vantage/precompute/viewpoints.h"
#include "vantage/precompute/visibility.h"
#include "vantage/precompute/voxel_map.h"

namespace vantage {

/// Every stage's output, and what each took.
struct BakeResult {
  kernels::GridGeometry map_grid;  ///< the dense grid of the baked map
  ContainerResult containers;
  PotentialMap potential;
  Viewpoints viewpoints;
  CsrPattern visibility;  ///< V: viewpoints × container cells
  /// Vᵀ packed as the bundle stores it: per container cell, the viewpoints that see it
  /// (packTransposed; the plain transpose is never held: 620 MB on the tiled 60 × 64 m world).
  PackedPattern visibility_t;
  Strengths strengths;
  CoverageReport coverage;  ///< the share of the container area a search can ever see, and why
  VisibilityStats visibility_stats;
  std::map<std::string, double> seconds;  ///< per phase
  double floor_height_m = 0;              ///< the floor the heights were measured from
  /// false on the ranks of a sharded bake other than 0: they computed their rows of V and sent
  /// them; only the stages before V are filled in.
  bool complete = true;
};

/// The transpose of a CSR pattern, packed (PackedPattern) as it is made, in row chunks on every
/// core: byte for byte packPattern of the matrix transposePattern (CHOLMOD, one thread) gives,
/// as the tests check, without the plain transpose in memory. @throws Error when a column index
/// is out of range or a row repeats one. wide_offsets: 64-bit counts and cursors even where
/// 32-bit ones fit (for the tests; otherwise only a V of over 850 M entries takes that path).
PackedPattern packTransposed(const CsrPattern& a, bool wide_offsets = false);

/// Runs the stages in order. The floor is detected when options.floor_height_m is NaN.
/// With a `shard` of more than one rank, V's rows are computed for this rank's positions only
/// (shardBounds) and combined; rank 0 goes on with the merged V, the others return incomplete.
/// @throws Error from any stage (no container, no navigable viewpoint, bad options, ...).
BakeResult bake(const VoxelMap& map, const Semantics& semantics, const BakeOptions& options,
                const ProgressFn& progress = {}, const BakeShard* shard = nullptr);

}  // namespace vantage
