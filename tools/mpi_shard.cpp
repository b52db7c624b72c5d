// `vantage bake --mpi` over OpenMPI (mpi_shard.h): rank r > 0 sends its rows of V to rank 0 in
// chunks (MPI counts are int); rank 0 merges them after its own, in rank order.
#include "mpi_shard.h"

#include <cstdlib>

#include "vantage/core/error.h"

#ifdef VANTAGE_WITH_MPI
#include <mpi.h>

#include <algorithm>
#include <string>
#endif

namespace vantage::cli {

#ifdef VANTAGE_WITH_MPI

namespace {

constexpr int kTagHeader = 1, kTagIndptr = 2, kTagIndices = 3;
constexpr int64_t kChunk = int64_t{1} << 26;

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw Error(std::string("MPI: ") + what + " failed");
}

template <typename T>
void sendChunks(const std::vector<T>& v, MPI_Datatype type, int tag) {
  for (int64_t at = 0; at < static_cast<int64_t>(v.size()); at += kChunk) {
    const int n = static_cast<int>(std::min<int64_t>(kChunk, static_cast<int64_t>(v.size()) - at));
    check(MPI_Send(v.data() + at, n, type, 0, tag, MPI_COMM_WORLD), "sending rows to rank 0");
  }
}

template <typename T>
void receiveChunks(std::vector<T>* v, MPI_Datatype type, int from, int tag) {
  for (int64_t at = 0; at < static_cast<int64_t>(v->size()); at += kChunk) {
    const int n = static_cast<int>(std::min<int64_t>(kChunk, static_cast<int64_t>(v->size()) - at));
    check(MPI_Recv(v->data() + at, n, type, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "receiving a rank's rows");
  }
}

}  // namespace

MpiSession::MpiSession() {
  int ready = 0;
  MPI_Initialized(&ready);
  if (!ready) check(MPI_Init(nullptr, nullptr), "MPI_Init");
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks_);
}

MpiSession::~MpiSession() {
  int done = 0;
  MPI_Finalized(&done);
  if (!done) MPI_Finalize();
}

void MpiSession::abort(int code) const {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

BakeShard MpiSession::shard() const {
  BakeShard s;
  s.rank = rank_;
  s.ranks = ranks_;
  const int rank = rank_, ranks = ranks_;
  s.combine = [rank, ranks](const ShardRows& mine, const ShardPlan& plan, int64_t rows,
                            int64_t cols) -> std::optional<CsrPattern> {
    if (rank != 0) {
      const int64_t header[3] = {plan.chunks(), mine.rowCount(),
                                 static_cast<int64_t>(mine.indices.size())};
      check(MPI_Send(header, 3, MPI_INT64_T, 0, kTagHeader, MPI_COMM_WORLD), "sending to rank 0");
      sendChunks(mine.indptr, MPI_INT64_T, kTagIndptr);
      sendChunks(mine.indices, MPI_INT32_T, kTagIndices);
      return std::nullopt;
    }
    std::vector<ShardRows> parts(static_cast<size_t>(ranks));
    parts[0] = mine;
    for (int r = 1; r < ranks; ++r) {
      int64_t header[3] = {0, 0, 0};
      check(MPI_Recv(header, 3, MPI_INT64_T, r, kTagHeader, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
            "receiving a rank's rows");
      // A rank's sizes are checked before anything is allocated for them.
      if (header[0] != plan.chunks() || header[1] < 0 || header[1] > rows || header[2] < 0 ||
          header[2] > rows * cols)
        throw Error("merging a sharded bake: rank " + std::to_string(r) +
                    " announced an impossible share (" + std::to_string(header[1]) + " rows, " +
                    std::to_string(header[2]) + " entries)");
      ShardRows& p = parts[static_cast<size_t>(r)];
      p.indptr.resize(static_cast<size_t>(header[1]) + 1);
      p.indices.resize(static_cast<size_t>(header[2]));
      receiveChunks(&p.indptr, MPI_INT64_T, r, kTagIndptr);
      receiveChunks(&p.indices, MPI_INT32_T, r, kTagIndices);
    }
    return mergeShards(parts, plan, rows, cols);
  };
  return s;
}

#else

MpiSession::MpiSession() {
  throw Error(
      "--mpi: this vantage was built without MPI; install OpenMPI (apt-get install "
      "libopenmpi-dev openmpi-bin) and rebuild, or bake without --mpi");
}
MpiSession::~MpiSession() = default;
BakeShard MpiSession::shard() const { return {}; }
void MpiSession::abort(int code) const { std::_Exit(code); }

#endif

}  // namespace vantage::cli
