# vantage::perception — the runtime's perception, its own part (DESIGN.md): the explored mask from
# point clouds (paper §4.3) and PCD files. PCL lives here and nowhere else in the runtime; never
# Embree, OctoMap or CUDA.
find_package(PCL 1.10 REQUIRED COMPONENTS common io)
vantage_library(perception
  observe.cpp
  pcd.cpp
)
target_link_libraries(vantage_perception PUBLIC vantage::runtime
                      PRIVATE ${PCL_LIBRARIES} $<BUILD_INTERFACE:vantage_warnings>)
target_include_directories(vantage_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(vantage_perception PRIVATE ${PCL_DEFINITIONS})
