# vantage::kernels — header-only, allocation-free functions compiled for the host and by nvcc for
# CUDA devices: camera and frustum math, voxel keys, the 3D DDA, the pair test. Depends on nothing.
vantage_library(kernels INTERFACE)
