# vantage::perception — the runtime's perception, its own part (DESIGN.md): the explored mask from
# point clouds (paper §4.3), PCD files and tabletop segmentation (paper §5). PCL lives here and
# nowhere else in the runtime; never Embree, OctoMap or CUDA. With VANTAGE_WITH_PCL=OFF the
# library still builds (observe() on clouds the caller brings), and reading PCD files or
# segmenting says that PCL is missing and how to get it.
vantage_library(perception
  observe.cpp
  segment_options.cpp
  $<IF:$<BOOL:${VANTAGE_WITH_PCL}>,pcd.cpp,without_pcl.cpp>
  $<$<BOOL:${VANTAGE_WITH_PCL}>:segment.cpp>
)
target_link_libraries(vantage_perception PUBLIC vantage::runtime
                      PRIVATE $<BUILD_INTERFACE:vantage_warnings>)
if(VANTAGE_WITH_PCL)
  find_package(PCL 1.10 REQUIRED COMPONENTS common io search kdtree filters sample_consensus
               segmentation surface)
  target_link_libraries(vantage_perception PRIVATE ${PCL_LIBRARIES})
  target_include_directories(vantage_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(vantage_perception PRIVATE ${PCL_DEFINITIONS})
endif()
