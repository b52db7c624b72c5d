find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)

add_executable(vantage
  main.cpp
  cmd_bake.cpp
  cmd_info.cpp
  cmd_map.cpp
  cmd_sim.cpp
  sim.cpp
  config.cpp
)
target_link_libraries(vantage PRIVATE vantage::precompute CLI11::CLI11 nlohmann_json::nlohmann_json
                      yaml-cpp vantage_warnings)
target_include_directories(vantage PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(vantage PRIVATE VANTAGE_VERSION="${PROJECT_VERSION}"
                          VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
