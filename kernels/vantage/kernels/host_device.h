#pragma once
/// @file host_device.h
/// Marks functions that compile for both host and CUDA device code. Keyed on __CUDACC__ so that
/// plain .cpp files never need cuda_runtime.h.
#ifdef __CUDACC__
#define VANTAGE_HOST_DEVICE __host__ __device__
#else
#define VANTAGE_HOST_DEVICE
#endif

#include <cstdint>

namespace vantage::kernels {
/// The index of the lowest set bit of m (m != 0).
VANTAGE_HOST_DEVICE inline int lowestBit(uint64_t m) {
#if defined(__CUDA_ARCH__)
  return __ffsll(static_cast<long long>(m)) - 1;
#else
  return __builtin_ctzll(m);
#endif
}
}  // namespace vantage::kernels
