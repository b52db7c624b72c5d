find_package(GTest REQUIRED)
find_package(TBB REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
include(GoogleTest)

# add_vantage_test(NAME SOURCES... LIBS ...): one GoogleTest executable, its tests discovered.
function(add_vantage_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main vantage_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${OCTOMAP_INCLUDE_DIRS})
  target_compile_definitions(${name} PRIVATE
    VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VANTAGE_SHARED_DATA="${VANTAGE_SHARED_DATA}"
    VANTAGE_BINARY="$<TARGET_FILE:vantage>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

add_vantage_test(test_kernels SOURCES test_dda.cpp test_camera.cpp test_visibility_kernels.cpp LIBS vantage::kernels Eigen3::Eigen)
add_vantage_test(test_runtime SOURCES test_geometry.cpp test_occupancy_grid.cpp test_search.cpp
  LIBS vantage::runtime nlohmann_json::nlohmann_json)
add_vantage_test(test_precompute
  SOURCES test_world_yaml.cpp test_mesh.cpp test_sdf.cpp test_octomap_io.cpp test_map_builder.cpp test_bake.cpp test_backends.cpp
  LIBS vantage::precompute TBB::tbb)
add_vantage_test(test_cli SOURCES test_cli.cpp LIBS vantage::precompute vantage_densebake_io nlohmann_json::nlohmann_json)
add_dependencies(test_cli vantage)
