# vantage::perception — the runtime's perception, its own part (DESIGN.md): the explored mask from
# point clouds (paper §4.3), PCD files and tabletop segmentation (paper §5). PCL lives here and nowhere else in the runtime; never
# Embree, OctoMap or CUDA.
find_package(PCL 1.10 REQUIRED COMPONENTS common io search kdtree filters sample_consensus
             segmentation surface)
vantage_library(perception
  observe.cpp
  pcd.cpp
  segment.cpp
)
target_link_libraries(vantage_perception PUBLIC vantage::runtime
                      PRIVATE ${PCL_LIBRARIES} $<BUILD_INTERFACE:vantage_warnings>)
target_include_directories(vantage_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(vantage_perception PRIVATE ${PCL_DEFINITIONS})
