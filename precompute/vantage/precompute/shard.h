#pragma once
/// @file shard.h
/// A bake split over ranks (processes, MPI): every rank makes the same containers and viewpoints,
/// computes V's rows for its share of the positions, and rank 0 merges the rows into the V a
/// single process computes, byte for byte (each row depends on its position alone).
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "vantage/core/sparse.h"
#include "vantage/precompute/containers.h"
#include "vantage/precompute/viewpoints.h"

namespace vantage {

/// How the positions are shared: contiguous chunks of the viewpoint order (row-major over the
/// grid), cut where the estimated cost — the container cells within reach of each position — is
/// equal, dealt round-robin (chunk c to rank c mod ranks). Several chunks a rank even out what
/// the estimate misses (walls, the frustum's shape), and keep each rank's tiles of the map few.
struct ShardPlan {
  int ranks = 1;
  int orientations = 1;
  std::vector<int64_t> bounds;  ///< chunk c is positions [bounds[c], bounds[c+1])
  int chunks() const { return static_cast<int>(bounds.size()) - 1; }
  int owner(int chunk) const { return chunk % ranks; }
  /// The positions of `rank`'s chunks, in order.
  std::vector<int64_t> positions(int rank) const;
};

/// The plan for `ranks` ranks, `chunks_per_rank` chunks each (fewer when there are fewer
/// positions).
ShardPlan planShards(const Viewpoints& viewpoints, const Targets& targets, double reach_m,
                     int ranks, int chunks_per_rank = 8);

/// One rank's rows of V, its chunks' rows one after the other, row pointers from 0.
struct ShardRows {
  std::vector<int64_t> indptr{0};
  std::vector<int32_t> indices;
  int64_t rowCount() const { return static_cast<int64_t>(indptr.size()) - 1; }
};

/// `rank`'s rows of `v` (a V computed for plan.positions(rank); the other rows are empty).
ShardRows shardRows(const CsrPattern& v, const ShardPlan& plan, int rank);

/// V (rows × cols) from every rank's rows: chunk by chunk, each from its owner's next rows,
/// concatenated with shifted row pointers.
/// @throws Error when a part's row count is not its chunks', or a row or index is corrupt.
CsrPattern mergeShards(const std::vector<ShardRows>& parts, const ShardPlan& plan, int64_t rows,
                       int64_t cols);

/// How a bake is shared out, and how its parts come together (vantage bake --mpi sets it).
struct BakeShard {
  int rank = 0, ranks = 1;
  /// Given this rank's rows, returns the merged V (rows × cols) on rank 0 and nothing elsewhere.
  /// Collective: every rank calls it once, with the same plan.
  std::function<std::optional<CsrPattern>(const ShardRows& mine, const ShardPlan& plan,
                                          int64_t rows, int64_t cols)>
      combine;
};

}  // namespace vantage
