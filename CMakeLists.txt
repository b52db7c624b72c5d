cmake_minimum_required(VERSION 3.22)
# C as well: PCL 1.13's config pulls VTK, whose VTK::mpi target needs MPI::MPI_C
# (PLATFORM-NOTES.md).
project(vantage VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VANTAGE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VANTAGE_BUILD_BENCH "Build the benchmarks under bench/" ON)
option(VANTAGE_WITH_CUDA "Build the cuda bake backend (needs nvcc; runs where a GPU is)" OFF)
option(VANTAGE_WITH_PCL "PCD files and segmentation in vantage::perception (libpcl-dev)" ON)
set(VANTAGE_WITH_ROS AUTO CACHE STRING
    "The ROS 1 node in ros/ (ON, OFF, AUTO: when Debian's ROS packages are installed)")
set(VANTAGE_WITH_MPI AUTO CACHE STRING
    "vantage bake --mpi, the bake sharded over MPI ranks (ON, OFF, AUTO: when OpenMPI is found)")
set(VANTAGE_WITH_PYTHON AUTO CACHE STRING
    "The Python module in python/ (ON, OFF, AUTO: when nanobind is importable by Python)")
if(SKBUILD)
  # pip install . (scikit-build-core): the module and the libraries beneath it, nothing else.
  set(VANTAGE_WITH_PYTHON ON)
  set(VANTAGE_WITH_ROS OFF)
  set(VANTAGE_WITH_MPI OFF)
  set(VANTAGE_BUILD_TESTS OFF)
  set(VANTAGE_BUILD_BENCH OFF)
endif()
set(VANTAGE_SHARED_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Third-party data used by the larger tests and benchmarks (tests skip without it)")

# The static libraries are linked into the Python module (a shared object) too.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)
include(cmake/VantageLayers.cmake)

# One place for warnings, as a target rather than directory flags (build-only: not exported).
add_library(vantage_warnings INTERFACE)
target_compile_options(vantage_warnings INTERFACE
  "$<$<COMPILE_LANGUAGE:CXX>:-Wall;-Wextra;-Wpedantic;-Wno-unused-parameter>")

if(VANTAGE_WITH_CUDA)
  find_package(CUDAToolkit REQUIRED)
  if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
    # No GPU is needed to build: Ampere (sm_80 code + PTX, which also runs on Jetson Orin's sm_87)
    # and Hopper (sm_90).
    set(CMAKE_CUDA_ARCHITECTURES 80 90)
  endif()
  enable_language(CUDA)
  set(CMAKE_CUDA_STANDARD 17)  # CMake 3.25 knows no CUDA 20 for nvcc; the .cu needs only 17
  set(CMAKE_CUDA_STANDARD_REQUIRED ON)
endif()

# ASan + UBSan on every target, with libFuzzer's coverage hooks (tests/fuzz; scripts/sanitize.sh).
option(VANTAGE_SANITIZE "ASan, UBSan and libFuzzer targets (clang only; tests/fuzz)" OFF)
if(VANTAGE_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "VANTAGE_SANITIZE=ON needs clang (libFuzzer): configure with "
            "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ (scripts/sanitize.sh does)")
  endif()
  # No -fno-sanitize=vptr: UBSan's vptr check gave no false positive across the gcc-built
  # libraries (PCL, boost, OctoMap, assimp, yaml-cpp) in the fuzzers and the test suite.
  add_compile_options("$<$<COMPILE_LANGUAGE:C,CXX>:-fsanitize=address,undefined;-fno-sanitize-recover=all;-fno-omit-frame-pointer;-fsanitize=fuzzer-no-link>")
  add_link_options(-fsanitize=address,undefined)
endif()

# The layers, bottom up (README "Layout"): each may use only those listed before it.
add_subdirectory(kernels)
add_subdirectory(core)
add_subdirectory(densebake)
add_subdirectory(runtime)
add_subdirectory(precompute)
add_subdirectory(config)
add_subdirectory(training)
add_subdirectory(sim)
add_subdirectory(tools)
vantage_check_layers()

# The front ends on top of the runtime: the ROS 1 node and the Python module (DESIGN.md); their
# tests are registered with theirs.
if(VANTAGE_BUILD_TESTS)
  enable_testing()
endif()
include(cmake/VantageFrontEnds.cmake)

# A catkin workspace that holds this repository must not find the package assembled in the
# build tree (build/ros/vantage_ros) as a second vantage_ros.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/CATKIN_IGNORE "")

if(PROJECT_IS_TOP_LEVEL)  # not when vantage_ros's catkin build builds the libraries
# The installed package: find_package(vantage) gives vantage::core, vantage::runtime,
# vantage::perception, vantage::precompute, vantage::config, vantage::training, vantage::sim (and
# vantage::kernels, vantage::densebake beneath them).
include(CMakePackageConfigHelpers)
install(TARGETS vantage_kernels vantage_core vantage_densebake vantage_runtime vantage_perception
                vantage_precompute vantage_config vantage_training vantage_sim
        EXPORT vantageTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS vantage RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT vantageTargets NAMESPACE vantage:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
configure_package_config_file(cmake/vantageConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/vantageConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vantageConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vantageConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/vantageConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
endif()

if(VANTAGE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VANTAGE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
