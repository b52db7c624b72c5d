# vantage::runtime — what runs on the robot: the bundle reader, the search state, travel times
# and the policies (perception will be its own part here). Core only: never Embree, OctoMap or
# CUDA, so a robot-side build stays small.
add_library(vantage_runtime STATIC
  bundle.cpp
  search.cpp
)
add_library(vantage::runtime ALIAS vantage_runtime)
set_target_properties(vantage_runtime PROPERTIES EXPORT_NAME runtime POSITION_INDEPENDENT_CODE ON)
target_include_directories(vantage_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vantage_runtime PUBLIC vantage::core PRIVATE $<BUILD_INTERFACE:vantage_warnings>)
vantage_install_headers(vantage)
