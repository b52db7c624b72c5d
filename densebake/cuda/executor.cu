// The CUDA executor of one tile: the inputs in device memory, the count pass, an exclusive scan
// of the row counts (CUB), the fill pass and a segmented sort of the rows (CUB), then V's rows
// back to the host. The pass bodies are the CPU's (pair_passes.h).
#include <cuda_runtime.h>

#include <climits>
#include <cub/device/device_scan.cuh>
#include <cub/device/device_segmented_sort.cuh>
#include <string>
#include <vector>

#include "../executor.h"
#include "vantage/core/error.h"

namespace vantage::densebake {

namespace {

void check(cudaError_t e, const char* what) {
  if (e != cudaSuccess)
    throw Error(std::string("CUDA ") + what + " failed: " + cudaGetErrorString(e));
}

/// Device memory owned for one tile; freed on every exit path.
template <typename T>
class DeviceBuffer {
 public:
  explicit DeviceBuffer(size_t count) : count_(count) {
    if (count_)
      check(cudaMalloc(reinterpret_cast<void**>(&ptr_), count_ * sizeof(T)), "cudaMalloc");
  }
  explicit DeviceBuffer(const std::vector<T>& host) : DeviceBuffer(host.size()) {
    if (count_)
      check(cudaMemcpy(ptr_, host.data(), count_ * sizeof(T), cudaMemcpyHostToDevice), "upload");
  }
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;
  ~DeviceBuffer() {
    if (ptr_) cudaFree(ptr_);
  }
  T* get() const { return ptr_; }

 private:
  T* ptr_ = nullptr;
  size_t count_ = 0;
};

/// A CUDA event, destroyed on every exit path.
class Event {
 public:
  Event() { check(cudaEventCreate(&e_), "cudaEventCreate"); }
  Event(const Event&) = delete;
  Event& operator=(const Event&) = delete;
  ~Event() { cudaEventDestroy(e_); }
  void record() { check(cudaEventRecord(e_), "cudaEventRecord"); }
  /// Milliseconds from `start` to this event, after waiting for it (`what` names the wait).
  float since(const Event& start, const char* what) {
    check(cudaEventSynchronize(e_), what);
    float ms = 0;
    check(cudaEventElapsedTime(&ms, start.e_, e_), "cudaEventElapsedTime");
    return ms;
  }

 private:
  cudaEvent_t e_{};
};

/// A tile's inputs in device memory and the passes' view over them.
struct DeviceTile {
  DeviceBuffer<uint64_t> occupied, unknown;
  DeviceBuffer<kernels::CameraAxes> axes;
  DeviceBuffer<std::array<float, 3>> cameras, targets;
  DeviceBuffer<int32_t> item_position;
  DeviceBuffer<int64_t> item_first, item_offset;
  TileView view;

  DeviceTile(const Problem& tile, const WorkList& work)
      : occupied(tile.occupied),
        unknown(tile.unknown),
        axes(tile.axes),
        cameras(tile.cameras),
        targets(tile.targets),
        item_position(work.position),
        item_first(work.first_target),
        item_offset(work.offset),
        view(detail::hostView(tile, work)) {
    view.grid.occupied = occupied.get();
    view.grid.unknown = unknown.get();
    view.test.axes = axes.get();
    view.cameras = reinterpret_cast<const float*>(cameras.get());
    view.targets = reinterpret_cast<const float*>(targets.get());
    view.item_position = item_position.get();
    view.item_first_target = item_first.get();
    view.item_offset = item_offset.get();
  }
};

constexpr int kBlock = 256;

int blocksFor(int64_t threads) {
  const int64_t b = (threads + kBlock - 1) / kBlock;
  return static_cast<int>(b < 1 ? 1 : (b > (1 << 20) ? (1 << 20) : b));  // grid-stride beyond
}

template <typename Mask>
__global__ void countKernel(TileView v, Mask* masks, unsigned long long* counts,
                            unsigned long long* rays) {
  __shared__ unsigned long long block_rays;
  if (threadIdx.x == 0) block_rays = 0;
  __syncthreads();
  unsigned long long mine = 0;
  for (int64_t n = blockIdx.x * static_cast<int64_t>(blockDim.x) + threadIdx.x; n < v.threads;
       n += static_cast<int64_t>(blockDim.x) * gridDim.x)
    mine += countPair(v, n, itemOf(v, n), masks, counts) ? 1 : 0;
  atomicAdd(&block_rays, mine);
  __syncthreads();
  if (threadIdx.x == 0) atomicAdd(rays, block_rays);
}

template <typename Mask>
__global__ void fillKernel(TileView v, const Mask* masks, unsigned long long* cursor,
                           int32_t* indices) {
  for (int64_t n = blockIdx.x * static_cast<int64_t>(blockDim.x) + threadIdx.x; n < v.threads;
       n += static_cast<int64_t>(blockDim.x) * gridDim.x)
    fillPair(v, n, itemOf(v, n), masks, cursor, indices);
}

}  // namespace

bool cudaAvailable(std::string* why) {
  int count = 0;
  const cudaError_t e = cudaGetDeviceCount(&count);
  if (e == cudaSuccess && count > 0) return true;
  if (why)
    *why = std::string("no CUDA device here (cudaGetDeviceCount: ") +
           (e == cudaSuccess ? "0 devices" : cudaGetErrorString(e)) +
           "); set backend to embree (fastest on the CPU) or cpu-dda (the same kernels on the CPU)";
  return false;
}

namespace detail {

size_t cudaFreeBytes(std::string* device_name) {
  std::string why;
  if (!cudaAvailable(&why)) throw Error(why, {"backend"});
  int device = 0;
  check(cudaGetDevice(&device), "cudaGetDevice");
  cudaDeviceProp prop{};
  check(cudaGetDeviceProperties(&prop, device), "cudaGetDeviceProperties");
  size_t free = 0, total = 0;
  check(cudaMemGetInfo(&free, &total), "cudaMemGetInfo");
  if (device_name) *device_name = prop.name;
  return free;
}

CsrPattern runTileCuda(const Problem& tile, const WorkList& work, size_t budget, RunStats* stats) {
  const int O = tile.orientations();
  const int64_t rows = static_cast<int64_t>(tile.cameras.size()) * O;
  return withMask(O, [&](auto zero) {
    using Mask = decltype(zero);
    const DeviceTile dev(tile, work);  // the same vectors as on the CPU, in device memory
    const TileView& v = dev.view;
    DeviceBuffer<Mask> masks(static_cast<size_t>(v.threads));
    DeviceBuffer<unsigned long long> counts(static_cast<size_t>(rows)),
        indptr(static_cast<size_t>(rows) + 1), cursor(static_cast<size_t>(rows)), rays(1);
    check(cudaMemset(counts.get(), 0, rows * sizeof(unsigned long long)), "cudaMemset");
    check(cudaMemset(indptr.get(), 0, sizeof(unsigned long long)), "cudaMemset");
    check(cudaMemset(rays.get(), 0, sizeof(unsigned long long)), "cudaMemset");

    // Count pass, then indptr[1..rows] = inclusive scan of the counts.
    Event start, stop;
    start.record();
    if (v.threads > 0) {
      countKernel<Mask><<<blocksFor(v.threads), kBlock>>>(v, masks.get(), counts.get(), rays.get());
      check(cudaGetLastError(), "count pass launch");
    }
    size_t scan_bytes = 0;
    check(cub::DeviceScan::InclusiveSum(nullptr, scan_bytes, counts.get(), indptr.get() + 1, rows),
          "scan size");
    {
      DeviceBuffer<unsigned char> scan_tmp(scan_bytes);
      check(cub::DeviceScan::InclusiveSum(scan_tmp.get(), scan_bytes, counts.get(),
                                          indptr.get() + 1, rows),
            "scan");
    }
    stop.record();
    const float count_ms = stop.since(start, "count pass");
    unsigned long long nnz = 0, cast = 0;
    check(cudaMemcpy(&nnz, indptr.get() + rows, sizeof nnz, cudaMemcpyDeviceToHost),
          "download nnz");
    check(cudaMemcpy(&cast, rays.get(), sizeof cast, cudaMemcpyDeviceToHost), "download rays");

    // Column indices (two buffers for the sort) and the sort's scratch must fit the budget.
    size_t sort_bytes = 0;
    cub::DoubleBuffer<int32_t> probe(nullptr, nullptr);
    check(
        cub::DeviceSegmentedSort::SortKeys(nullptr, sort_bytes, probe, static_cast<int>(nnz),
                                           static_cast<int>(rows), indptr.get(), indptr.get() + 1),
        "sort size");
    const size_t needed = bytesFor(static_cast<int64_t>(tile.occupied.size()), tile.cameras.size(),
                                   tile.targets.size(), tile.boxes.size(), O, v.items, v.threads) +
                          static_cast<size_t>(nnz) * 8 + sort_bytes + scan_bytes;
    if (nnz > static_cast<unsigned long long>(INT_MAX) || rows > INT_MAX ||
        (budget && needed > budget))
      throw TileTooLarge{needed};

    // Fill pass at the rows' cursors, then sort each row.
    DeviceBuffer<int32_t> keys_a(static_cast<size_t>(nnz)), keys_b(static_cast<size_t>(nnz));
    check(cudaMemcpy(cursor.get(), indptr.get(), rows * sizeof(unsigned long long),
                     cudaMemcpyDeviceToDevice),
          "cursor copy");
    start.record();
    if (v.threads > 0) {
      fillKernel<Mask>
          <<<blocksFor(v.threads), kBlock>>>(v, masks.get(), cursor.get(), keys_a.get());
      check(cudaGetLastError(), "fill pass launch");
    }
    cub::DoubleBuffer<int32_t> keys(keys_a.get(), keys_b.get());
    float fill_ms = 0;
    {
      DeviceBuffer<unsigned char> sort_tmp(sort_bytes);
      check(cub::DeviceSegmentedSort::SortKeys(sort_tmp.get(), sort_bytes, keys,
                                               static_cast<int>(nnz), static_cast<int>(rows),
                                               indptr.get(), indptr.get() + 1),
            "segmented sort");
      stop.record();
      fill_ms = stop.since(start, "fill pass and sort");
    }

    CsrPattern out;
    out.rows = rows;
    out.cols = static_cast<int64_t>(tile.targets.size());
    out.indptr.resize(static_cast<size_t>(rows) + 1);
    static_assert(sizeof(int64_t) == sizeof(unsigned long long));
    check(cudaMemcpy(out.indptr.data(), indptr.get(), (rows + 1) * sizeof(int64_t),
                     cudaMemcpyDeviceToHost),
          "download indptr");
    out.indices.resize(static_cast<size_t>(nnz));
    if (nnz)
      check(cudaMemcpy(out.indices.data(), keys.Current(), nnz * sizeof(int32_t),
                       cudaMemcpyDeviceToHost),
            "download indices");
    if (stats) {
      stats->rays += static_cast<int64_t>(cast);
      stats->pairs += v.threads;
      stats->kernel_seconds += (count_ms + fill_ms) * 1e-3;
      stats->peak_tile_bytes = std::max(stats->peak_tile_bytes, needed);
    }
    return out;
  });
}

}  // namespace detail

}  // namespace vantage::densebake
