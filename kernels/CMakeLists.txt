# Header-only, allocation-free functions usable from host code and (later) CUDA device code.
add_library(vantage_kernels INTERFACE)
add_library(vantage::kernels ALIAS vantage_kernels)
target_include_directories(vantage_kernels INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(vantage_kernels INTERFACE cxx_std_20)
