find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)

# Config and semantics parsing (YAML lives in tools/), shared by the CLI and the benchmarks.
add_library(vantage_cli_config STATIC config.cpp)
target_include_directories(vantage_cli_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vantage_cli_config PUBLIC vantage::precompute vantage::runtime CLI11::CLI11
                      nlohmann_json::nlohmann_json PRIVATE yaml-cpp vantage_warnings)
# Built-in robot profiles are read from maps/robots.
target_compile_definitions(vantage_cli_config PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Training and testing of the recognition (renderer + perception), shared by the CLI and bench/.
find_package(TBB REQUIRED)
# Compiled once as objects: vantage_training links them with vantage::perception, and the test
# binary vantage_without_pcl (below) with the perception a build without PCL has.
add_library(vantage_training_objects OBJECT train.cpp)
target_link_libraries(vantage_training_objects PRIVATE vantage::precompute vantage::perception
                      TBB::tbb vantage_warnings)
add_library(vantage_training STATIC $<TARGET_OBJECTS:vantage_training_objects>)
target_include_directories(vantage_training PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vantage_training PUBLIC vantage::precompute vantage::perception
                      PRIVATE TBB::tbb)

# The command line's objects (none of them includes PCL: perception's headers are PCL-free).
add_library(vantage_cli_objects OBJECT
  main.cpp
  mpi_shard.cpp
  cmd_train.cpp
  find_search.cpp
  cmd_bake.cpp
  cmd_info.cpp
  cmd_map.cpp
  cmd_perception.cpp
  cmd_sim.cpp
  rendered_sensor.cpp
  sim.cpp
)
target_link_libraries(vantage_cli_objects PRIVATE vantage_cli_config vantage::precompute
                      vantage::runtime vantage::perception CLI11::CLI11
                      nlohmann_json::nlohmann_json yaml-cpp TBB::tbb vantage_warnings)
target_include_directories(vantage_cli_objects PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(vantage_cli_objects PRIVATE VANTAGE_VERSION="${PROJECT_VERSION}"
                          VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# vantage bake --mpi (mpi_shard.cpp): OpenMPI when found (AUTO) or asked for (ON).
set(vantage_mpi_libs)
if(NOT VANTAGE_WITH_MPI STREQUAL "OFF")
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only: no deprecated C++ bindings (libmpi_cxx)
  if(VANTAGE_WITH_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI QUIET COMPONENTS CXX)
  endif()
  if(MPI_CXX_FOUND)
    target_compile_definitions(vantage_cli_objects PRIVATE VANTAGE_WITH_MPI)
    target_link_libraries(vantage_cli_objects PRIVATE MPI::MPI_CXX)
    set(vantage_mpi_libs MPI::MPI_CXX)
    message(STATUS "vantage: bake --mpi with ${MPI_CXX_LIBRARIES}")
  else()
    message(STATUS "vantage: no MPI found; bake --mpi is refused (apt-get install libopenmpi-dev)")
  endif()
endif()
set(VANTAGE_HAS_MPI ${MPI_CXX_FOUND} PARENT_SCOPE)

# With PCL, the command line's perception loads its PCL half as a plugin on first use
# (runtime/perception/pcl_plugin.h): the executable itself links no PCL.
if(TARGET vantage_perception_client)
  add_library(vantage_training_client STATIC $<TARGET_OBJECTS:vantage_training_objects>)
  target_link_libraries(vantage_training_client PUBLIC vantage::precompute
                        vantage_perception_client PRIVATE TBB::tbb)
  set(vantage_cli_perception vantage_training_client vantage_perception_client)
else()
  set(vantage_cli_perception vantage_training vantage::perception)
endif()
add_executable(vantage $<TARGET_OBJECTS:vantage_cli_objects>)
target_link_libraries(vantage PRIVATE vantage_cli_config ${vantage_cli_perception}
                      vantage::precompute vantage::runtime CLI11::CLI11 yaml-cpp
                      ${vantage_mpi_libs})
if(TARGET vantage_pcl)
  add_dependencies(vantage vantage_pcl)
  # The baseline of bench/bench_startup.py: the same command line with PCL linked in, as it was
  # before the plugin.
  if(VANTAGE_BUILD_BENCH)
    add_executable(vantage_pcl_linked $<TARGET_OBJECTS:vantage_cli_objects>)
    target_link_libraries(vantage_pcl_linked PRIVATE vantage_cli_config vantage_training
                          vantage::precompute vantage::runtime vantage::perception CLI11::CLI11
                          yaml-cpp ${vantage_mpi_libs})
  endif()
endif()

# The same objects with the perception of a build without PCL (runtime/perception), for the
# test runtime_without_pcl: that the command line and the runtime need no PCL, and say so.
if(TARGET vantage_perception_without_pcl)
  add_library(vantage_training_without_pcl STATIC $<TARGET_OBJECTS:vantage_training_objects>)
  target_link_libraries(vantage_training_without_pcl PUBLIC vantage::precompute
                        vantage_perception_without_pcl PRIVATE TBB::tbb)
  add_executable(vantage_without_pcl $<TARGET_OBJECTS:vantage_cli_objects>)
  target_link_libraries(vantage_without_pcl PRIVATE vantage_cli_config
                        vantage_training_without_pcl vantage::precompute vantage::runtime
                        vantage_perception_without_pcl CLI11::CLI11 yaml-cpp ${vantage_mpi_libs})
endif()

if(SKBUILD)
  # pip install .: only the Python module (which uses vantage_cli_config) is wanted.
  set_target_properties(vantage vantage_training vantage_training_objects vantage_cli_objects
                        PROPERTIES EXCLUDE_FROM_ALL ON)
  if(TARGET vantage_pcl)
    set_target_properties(vantage_pcl vantage_training_client vantage_perception_client
                          PROPERTIES EXCLUDE_FROM_ALL ON)
  endif()
endif()
