cmake_minimum_required(VERSION 3.22)
project(vantage VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VANTAGE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VANTAGE_BUILD_BENCH "Build the benchmarks under bench/" ON)
set(VANTAGE_SHARED_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Third-party data used by the larger tests and benchmarks (tests skip without it)")

# One place for warnings, as a target rather than directory flags.
add_library(vantage_warnings INTERFACE)
target_compile_options(vantage_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)

add_subdirectory(kernels)
add_subdirectory(runtime)
add_subdirectory(precompute)
add_subdirectory(tools)

if(VANTAGE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VANTAGE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
