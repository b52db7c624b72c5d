# vantage::runtime — what runs on the robot: the bundle reader, the search state, travel times
# and the policies (perception is its own part: perception/, target vantage::perception). Core only: never Embree, OctoMap or
# CUDA, so a robot-side build stays small.
vantage_library(runtime
  bundle.cpp
  plan.cpp
  search.cpp
  session.cpp
)
find_package(nlohmann_json REQUIRED)
target_link_libraries(vantage_runtime PUBLIC vantage::core nlohmann_json::nlohmann_json PRIVATE $<BUILD_INTERFACE:vantage_warnings>)
add_subdirectory(perception)
