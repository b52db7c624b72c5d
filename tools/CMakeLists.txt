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
add_library(vantage_training STATIC train.cpp)
target_include_directories(vantage_training PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vantage_training PUBLIC vantage::precompute vantage::perception
                      PRIVATE TBB::tbb vantage_warnings)

add_executable(vantage
  main.cpp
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
target_link_libraries(vantage PRIVATE vantage_cli_config vantage_training vantage::precompute vantage::runtime vantage::perception CLI11::CLI11 nlohmann_json::nlohmann_json
                      yaml-cpp vantage_warnings)
target_include_directories(vantage PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(vantage PRIVATE VANTAGE_VERSION="${PROJECT_VERSION}"
                          VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(SKBUILD)
  # pip install .: only the Python module (which uses vantage_cli_config) is wanted.
  set_target_properties(vantage vantage_training PROPERTIES EXCLUDE_FROM_ALL ON)
endif()
