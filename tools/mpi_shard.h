#pragma once
/// @file mpi_shard.h
/// `vantage bake --mpi`: the bake shared out over the ranks of an MPI job (precompute/shard.h).
/// Built with OpenMPI when CMake finds it (VANTAGE_WITH_MPI); without it, --mpi is refused.
#include <memory>

#include "vantage/precompute/shard.h"

namespace vantage::cli {

/// MPI for the life of one command: MPI_Init when made, MPI_Finalize when destroyed.
class MpiSession {
 public:
  /// @throws Error when this vantage was built without MPI.
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  /// The shard of this rank: its share of the positions, and rows sent to rank 0 to be merged.
  BakeShard shard() const;
  /// Ends every rank of the job (after a rank's error: the others would wait for it forever).
  [[noreturn]] void abort(int code) const;

 private:
  int rank_ = 0, ranks_ = 1;
};

}  // namespace vantage::cli
