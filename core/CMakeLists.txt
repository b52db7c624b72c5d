# vantage::core — what every stage shares: errors, .npy and map_server PGM/YAML I/O, strict YAML
# sections (yaml_section.h: configs, semantics, robot profiles), PNG images,
# hashes, atomic writes, the one sparse CSR type (SuiteSparse), 2D grids, poses and boxes, and the
# bake bundle's format, the camera mount and point clouds. No Embree, OctoMap, PCL or CUDA; of the
# project only the header-only kernels (the camera model) below it.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(PNG REQUIRED)
find_package(nlohmann_json REQUIRED)
# SuiteSparse 5 (Debian 12) ships no CMake config: find CHOLMOD directly.
find_path(CHOLMOD_INCLUDE_DIR suitesparse/cholmod.h REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)

vantage_library(core
  atomic_write.cpp
  bundle_format.cpp
  file_check.cpp
  geometry.cpp
  grid2d.cpp
  hash.cpp
  image.cpp
  isolate.cpp
  map_server.cpp
  memory.cpp
  npy.cpp
  point_cloud.cpp
  sensor_mount.cpp
  sparse.cpp
  yaml_section.cpp
)
target_link_libraries(vantage_core
  PUBLIC Eigen3::Eigen vantage::kernels nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp OpenSSL::Crypto PNG::PNG ${CHOLMOD_LIBRARY}
          ${SUITESPARSE_CONFIG_LIBRARY} $<BUILD_INTERFACE:vantage_warnings>)
