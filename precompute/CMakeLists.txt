# Offline stages: world and map loading, ray casting, map building (later: the bake).
# The only place that links OctoMap, Embree and assimp.
find_package(embree 3 REQUIRED)
find_package(octomap REQUIRED)
find_package(TBB REQUIRED)
find_package(assimp REQUIRED)
find_package(tinyxml2 QUIET)
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(vantage_precompute STATIC
  bundle.cpp
  containers.cpp
  image.cpp
  potential_map.cpp
  visibility.cpp
  map_builder.cpp
  mesh_loader.cpp
  octomap_io.cpp
  ray_scene.cpp
  scene_yaml.cpp
  sdf_world.cpp
  voxelize.cpp
  voxel_map.cpp
  world.cpp
)
add_library(vantage::precompute ALIAS vantage_precompute)
target_include_directories(vantage_precompute PUBLIC ${PROJECT_SOURCE_DIR}/include
                           PRIVATE ${OCTOMAP_INCLUDE_DIRS})
if(TARGET tinyxml2::tinyxml2)
  set(VANTAGE_TINYXML2 tinyxml2::tinyxml2)
else()
  set(VANTAGE_TINYXML2 tinyxml2)
endif()
target_link_libraries(vantage_precompute
  PUBLIC vantage::runtime vantage::densebake octomap octomath nlohmann_json::nlohmann_json
  PRIVATE embree TBB::tbb PNG::PNG assimp::assimp ${VANTAGE_TINYXML2} yaml-cpp vantage_warnings)
