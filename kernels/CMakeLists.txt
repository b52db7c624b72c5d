# vantage::kernels — header-only, allocation-free functions compiled for the host and by nvcc for
# CUDA devices: camera and frustum math, voxel keys, the 3D DDA, the pair test. Depends on nothing.
add_library(vantage_kernels INTERFACE)
add_library(vantage::kernels ALIAS vantage_kernels)
set_target_properties(vantage_kernels PROPERTIES EXPORT_NAME kernels)
target_include_directories(vantage_kernels INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(vantage_kernels INTERFACE cxx_std_20)
vantage_install_headers(vantage)
