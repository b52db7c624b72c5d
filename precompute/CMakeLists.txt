# vantage::precompute — the offline stages, one folder each: world import (world/), map building
# (map/), ray casting with Embree (raycast/), containers and the potential location map
# (surfaces/), viewpoints (viewpoints/), visibility with one file per backend (visibility/), the
# bake driver and strengths (bake/), the bundle writer (bundle/) and the depth camera
# simulation with tabletop objects (sensor/); at the base, beneath the stages, the bake's
# options that every stage reads (bake_options.cpp: validation, backend names, the record). The
# only library that links OctoMap, Embree and assimp; it never includes runtime headers.
find_package(embree 3 REQUIRED)
find_package(octomap REQUIRED)
find_package(TBB REQUIRED)
find_package(assimp REQUIRED)
find_package(tinyxml2 QUIET)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)

vantage_library(precompute
  bake_options.cpp
  world/mesh.cpp
  world/mesh_loader.cpp
  world/scene_yaml.cpp
  world/sdf_world.cpp
  world/world.cpp
  map/map_builder.cpp
  map/octomap_io.cpp
  map/voxel_map.cpp
  map/voxelize.cpp
  raycast/ray_scene.cpp
  sensor/depth_render.cpp
  sensor/noise.cpp
  sensor/render_view.cpp
  sensor/scene_objects.cpp
  surfaces/containers.cpp
  surfaces/potential_map.cpp
  surfaces/semantics.cpp
  viewpoints/viewpoints.cpp
  visibility/visibility.cpp
  visibility/dense.cpp
  visibility/embree.cpp
  visibility/embree_pixel.cpp
  visibility/exposed_faces.cpp
  visibility/reference.cpp
  bake/bake.cpp
  bake/shard.cpp
  bake/coverage.cpp
  bundle/bundle_writer.cpp
  bundle/heatmaps.cpp
)
target_compile_definitions(vantage_precompute PRIVATE VANTAGE_VERSION="${PROJECT_VERSION}")
target_include_directories(vantage_precompute PUBLIC $<BUILD_INTERFACE:${OCTOMAP_INCLUDE_DIRS}>)
if(TARGET tinyxml2::tinyxml2)
  set(VANTAGE_TINYXML2 tinyxml2::tinyxml2)
else()
  set(VANTAGE_TINYXML2 tinyxml2)
endif()
target_link_libraries(vantage_precompute
  PUBLIC vantage::core vantage::kernels vantage::densebake octomap octomath
  PRIVATE embree TBB::tbb assimp::assimp ${VANTAGE_TINYXML2} yaml-cpp nlohmann_json::nlohmann_json
          $<BUILD_INTERFACE:vantage_warnings>)
