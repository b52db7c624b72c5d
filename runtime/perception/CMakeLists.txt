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
find_package(nlohmann_json REQUIRED)
# Built in every variant below: none of them needs PCL.
set(perception_common_sources observe.cpp segment_options.cpp knn_vote.cpp recognize_in_map.cpp
    model_store_manifest.cpp)
vantage_library(perception ${perception_common_sources} ${perception_pcl_sources})
target_link_libraries(vantage_perception PUBLIC vantage::runtime
                      PRIVATE $<BUILD_INTERFACE:vantage_warnings>
                      $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
if(VANTAGE_WITH_PCL)
  find_package(PCL 1.10 REQUIRED COMPONENTS common io search kdtree filters sample_consensus
               segmentation surface)
  # FLANN (PCL's own k-NN library) for the model store's index; its serialisation uses LZ4.
  find_library(FLANN_CPP_LIBRARY flann_cpp REQUIRED)
  find_library(LZ4_LIBRARY lz4 REQUIRED)
  target_link_libraries(vantage_perception PRIVATE ${PCL_LIBRARIES} ${FLANN_CPP_LIBRARY}
                        ${LZ4_LIBRARY})
  target_include_directories(vantage_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(vantage_perception PRIVATE ${PCL_DEFINITIONS})

  # The command line's perception (pcl_plugin.h): the PCL half as the plugin libvantage_pcl.so,
  # loaded on first use, so commands without clouds do not load PCL and VTK at start-up. The
  # plugin is vantage_perception itself behind one exported table (every other symbol local);
  # it lands beside the vantage executable, and installs to LIBDIR/vantage.
  add_library(vantage_pcl MODULE pcl_plugin_entry.cpp)
  target_link_libraries(vantage_pcl PRIVATE vantage_perception vantage_warnings)
  target_compile_definitions(vantage_pcl PRIVATE VANTAGE_VERSION="${PROJECT_VERSION}")
  set_target_properties(vantage_pcl PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY
                        ${PROJECT_BINARY_DIR}/tools)
  target_link_options(vantage_pcl PRIVATE
                      "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/pcl_plugin.map")
  set_property(TARGET vantage_pcl APPEND PROPERTY LINK_DEPENDS
               ${CMAKE_CURRENT_SOURCE_DIR}/pcl_plugin.map)
  install(TARGETS vantage_pcl LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/vantage)

  add_library(vantage_perception_client STATIC ${perception_common_sources}
              pcl_plugin_client.cpp)
  target_include_directories(vantage_perception_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_features(vantage_perception_client PUBLIC cxx_std_20)
  file(RELATIVE_PATH pcl_plugin_reldir ${CMAKE_INSTALL_FULL_BINDIR}
       ${CMAKE_INSTALL_FULL_LIBDIR}/vantage)
  target_compile_definitions(vantage_perception_client PRIVATE
                             VANTAGE_VERSION="${PROJECT_VERSION}"
                             VANTAGE_PCL_PLUGIN_RELDIR="${pcl_plugin_reldir}")
  target_link_libraries(vantage_perception_client PUBLIC vantage::runtime PRIVATE ${CMAKE_DL_LIBS}
                        nlohmann_json::nlohmann_json vantage_warnings)
endif()

# The same library as a build without PCL makes it (observe() on clouds the caller brings, PCD
# files and segmentation saying PCL is missing), for tools/'s vantage_without_pcl: the test
# runtime_without_pcl runs that binary instead of building the whole project again.
if(VANTAGE_WITH_PCL AND VANTAGE_BUILD_TESTS)
  add_library(vantage_perception_without_pcl STATIC ${perception_common_sources} without_pcl.cpp)
  target_include_directories(vantage_perception_without_pcl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_features(vantage_perception_without_pcl PUBLIC cxx_std_20)
  target_link_libraries(vantage_perception_without_pcl PUBLIC vantage::runtime
                        PRIVATE nlohmann_json::nlohmann_json vantage_warnings)
endif()
