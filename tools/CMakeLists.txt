# The vantage command line: option registration and printing over the libraries (config, sim,
# training, precompute, runtime, perception) and the experiment runner.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

find_package(TBB REQUIRED)
# The command line (none of its files includes PCL: perception's headers are PCL-free; it links
# vantage::perception, and with it PCL).
add_executable(vantage
  main.cpp
  cli_support.cpp
  mpi_shard.cpp
  cmd_train.cpp
  cmd_bake.cpp
  cmd_info.cpp
  cmd_map.cpp
  cmd_perception.cpp
  cmd_sim.cpp
)
target_link_libraries(vantage PRIVATE vantage::config vantage::sim vantage::training vantage::precompute
                      vantage::runtime vantage::perception CLI11::CLI11
                      nlohmann_json::nlohmann_json TBB::tbb vantage_warnings)
target_include_directories(vantage PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(vantage PRIVATE VANTAGE_VERSION="${PROJECT_VERSION}"
                          VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# vantage bake --mpi (mpi_shard.cpp): OpenMPI when found (AUTO) or asked for (ON).
if(NOT VANTAGE_WITH_MPI STREQUAL "OFF")
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only: no deprecated C++ bindings (libmpi_cxx)
  if(VANTAGE_WITH_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI QUIET COMPONENTS CXX)
  endif()
  if(MPI_CXX_FOUND)
    target_compile_definitions(vantage PRIVATE VANTAGE_WITH_MPI)
    target_link_libraries(vantage PRIVATE MPI::MPI_CXX)
    message(STATUS "vantage: bake --mpi with ${MPI_CXX_LIBRARIES}")
  else()
    message(STATUS "vantage: no MPI found; bake --mpi is refused (apt-get install libopenmpi-dev)")
  endif()
endif()
set(VANTAGE_HAS_MPI ${MPI_CXX_FOUND} PARENT_SCOPE)

if(SKBUILD)
  # pip install .: only the Python module (which uses the libraries, never tools/) is wanted.
  set_target_properties(vantage PROPERTIES EXCLUDE_FROM_ALL ON)
endif()
