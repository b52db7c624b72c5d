# The robot-side library: formats, geometry, and (later) the next-best-view runtime.
# Never links Embree, OctoMap or CUDA.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(nlohmann_json REQUIRED)
# SuiteSparse 5 (Debian 12) ships no CMake config: find CHOLMOD directly.
find_path(CHOLMOD_INCLUDE_DIR suitesparse/cholmod.h REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)

add_library(vantage_runtime STATIC
  atomic_file.cpp
  bundle.cpp
  search.cpp
  geometry.cpp
  hash.cpp
  npy.cpp
  sparse.cpp
  occupancy_grid.cpp
)
add_library(vantage::runtime ALIAS vantage_runtime)
target_include_directories(vantage_runtime PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(vantage_runtime
  PUBLIC Eigen3::Eigen vantage::kernels
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json OpenSSL::Crypto ${CHOLMOD_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY} vantage_warnings)
set_target_properties(vantage_runtime PROPERTIES POSITION_INDEPENDENT_CODE ON)
