#pragma once
// The two executors of one tile (private to densebake): the CPU thread pool (problem.cpp) and
// the CUDA one (cuda/executor.cu, or cuda_unavailable.cpp in a build without CUDA).
#include <cstddef>
#include <string>

#include "vantage/densebake/pair_passes.h"
#include "vantage/densebake/problem.h"

namespace vantage::densebake::detail {

/// Thrown by an executor when the tile's column indices would overrun the budget: the driver
/// splits the tile and tries again.
struct TileTooLarge {
  size_t needed_bytes;
};

/// The tile's passes view over its host vectors (pointers into `tile` and `work`).
TileView hostView(const Problem& tile, const WorkList& work);

/// Bytes of mask per thread for O orientations (1, 2, 4 or 8).
inline size_t maskBytes(int orientations) {
  return orientations <= 8 ? 1 : orientations <= 16 ? 2 : orientations <= 32 ? 4 : 8;
}

/// Bytes of a tile's buffers without the column indices (what tileBytes() counts).
size_t bytesFor(int64_t bricks, size_t positions, size_t targets, size_t boxes, int orientations,
                int64_t items, int64_t threads);

/// Calls f(Mask{}) with the narrowest unsigned type holding O bits.
template <typename F>
auto withMask(int orientations, F&& f) {
  if (orientations <= 8) return f(uint8_t{});
  if (orientations <= 16) return f(uint16_t{});
  if (orientations <= 32) return f(uint32_t{});
  return f(uint64_t{});
}

/// `lanes`: the batched pass's walk lanes (RunOptions::walk_lanes); skip_free_space:
/// RunOptions::skip_free_space.
CsrPattern runTileCpu(const Problem& tile, const WorkList& work, int threads, size_t budget,
                      CpuPass pass, int lanes, bool skip_free_space, RunStats* stats);
CsrPattern runTileCuda(const Problem& tile, const WorkList& work, size_t budget, RunStats* stats);
/// Free device memory (bytes) and the device's name; throws Error when there is no device.
size_t cudaFreeBytes(std::string* device_name);

}  // namespace vantage::densebake::detail
