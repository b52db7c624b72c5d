# vantage::perception — the runtime's perception, its own part (DESIGN.md): the explored mask from
# point clouds (paper §4.3), PCD files, tabletop segmentation and VFH + FLANN recognition (§5). PCL lives here and
# nowhere else in the runtime; never Embree, OctoMap or CUDA. With VANTAGE_WITH_PCL=OFF the
# library still builds (observe() on clouds the caller brings), and reading PCD files or
# segmenting says that PCL is missing and how to get it.
if(VANTAGE_WITH_PCL)
  set(perception_pcl_sources pcd.cpp segment.cpp recognize.cpp model_store.cpp)
else()
  set(perception_pcl_sources without_pcl.cpp)
endif()
vantage_library(perception observe.cpp segment_options.cpp knn_vote.cpp ${perception_pcl_sources})
target_link_libraries(vantage_perception PUBLIC vantage::runtime
                      PRIVATE $<BUILD_INTERFACE:vantage_warnings>)
if(VANTAGE_WITH_PCL)
  find_package(PCL 1.10 REQUIRED COMPONENTS common io search kdtree filters sample_consensus
               segmentation surface)
  # FLANN (PCL's own k-NN library) for the model store's index; its serialisation uses LZ4.
  find_package(nlohmann_json REQUIRED)
  find_library(FLANN_CPP_LIBRARY flann_cpp REQUIRED)
  find_library(LZ4_LIBRARY lz4 REQUIRED)
  target_link_libraries(vantage_perception PRIVATE ${PCL_LIBRARIES} ${FLANN_CPP_LIBRARY}
                        ${LZ4_LIBRARY} nlohmann_json::nlohmann_json)
  target_include_directories(vantage_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(vantage_perception PRIVATE ${PCL_DEFINITIONS})
endif()

# The same library as a build without PCL makes it (observe() on clouds the caller brings, PCD
# files and segmentation saying PCL is missing), for tools/'s vantage_without_pcl: the test
# runtime_without_pcl runs that binary instead of building the whole project again.
if(VANTAGE_WITH_PCL AND VANTAGE_BUILD_TESTS)
  add_library(vantage_perception_without_pcl STATIC observe.cpp
              segment_options.cpp knn_vote.cpp without_pcl.cpp)
  target_include_directories(vantage_perception_without_pcl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_features(vantage_perception_without_pcl PUBLIC cxx_std_20)
  target_link_libraries(vantage_perception_without_pcl PUBLIC vantage::runtime
                        PRIVATE vantage_warnings)
endif()
