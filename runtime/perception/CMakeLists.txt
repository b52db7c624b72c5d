# vantage::perception — the runtime's perception, its own part (DESIGN.md): the explored mask from
# point clouds (paper §4.3), PCD files, tabletop segmentation and VFH + FLANN recognition (§5). PCL
# lives here and nowhere else in the runtime; never Embree, OctoMap or CUDA. One definition per
# build: with VANTAGE_WITH_PCL=ON (default) the PCL sources, and everything links them (the
# command line, the ROS node, Python, the tests); with VANTAGE_WITH_PCL=OFF without_pcl.cpp
# instead: observe() works on clouds the caller brings, and reading PCD files or segmenting says
# that PCL is missing and how to get it.
if(VANTAGE_WITH_PCL)
  set(perception_pcl_sources pcd.cpp segment.cpp recognize.cpp model_store.cpp)
else()
  set(perception_pcl_sources without_pcl.cpp)
endif()
find_package(nlohmann_json REQUIRED)
vantage_library(perception observe.cpp depth_image.cpp replay.cpp segment_options.cpp knn_vote.cpp model_store_manifest.cpp
                recognize_in_map.cpp ${perception_pcl_sources})
target_link_libraries(vantage_perception PUBLIC vantage::runtime
                      PRIVATE $<BUILD_INTERFACE:vantage_warnings>
                      $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
if(VANTAGE_WITH_PCL)
  # The components whose configs do not pull VTK in (PLATFORM-NOTES.md); the installed package
  # asks for the same ones (cmake/vantageConfig.cmake.in).
  set(VANTAGE_PCL_COMPONENTS common io search kdtree filters sample_consensus segmentation surface
      CACHE INTERNAL "PCL components vantage::perception links")
  find_package(PCL 1.10 REQUIRED COMPONENTS ${VANTAGE_PCL_COMPONENTS})
  # FLANN (PCL's own k-NN library) for the model store's index; its serialisation uses LZ4.
  find_library(FLANN_CPP_LIBRARY flann_cpp REQUIRED)
  find_library(LZ4_LIBRARY lz4 REQUIRED)
  target_link_libraries(vantage_perception PRIVATE ${PCL_LIBRARIES} ${FLANN_CPP_LIBRARY}
                        ${LZ4_LIBRARY})
  target_include_directories(vantage_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(vantage_perception PRIVATE ${PCL_DEFINITIONS})
endif()
