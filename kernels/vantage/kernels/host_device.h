#pragma once
/// @file host_device.h
/// Marks functions that compile for both host and CUDA device code. Keyed on __CUDACC__ so that
/// plain .cpp files never need cuda_runtime.h.
#ifdef __CUDACC__
#define VANTAGE_HOST_DEVICE __host__ __device__
#else
#define VANTAGE_HOST_DEVICE
#endif
