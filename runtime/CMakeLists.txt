# vantage::runtime — what runs on the robot: the bundle reader, the search state, travel times,
# the policies and the robot profiles (perception is its own part: perception/, target
# vantage::perception). Core only: never Embree, OctoMap or CUDA, so a robot-side build stays
# small.
vantage_library(runtime
  bundle.cpp
  expected_time.cpp
  latency.cpp
  plan.cpp
  prior.cpp
  robot_profile.cpp
  search.cpp
  session.cpp
)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)
target_link_libraries(vantage_runtime PUBLIC vantage::core nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp $<BUILD_INTERFACE:vantage_warnings>)
# The built-in robot profiles are read from the source tree's maps/robots.
target_compile_definitions(vantage_runtime PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_subdirectory(perception)
