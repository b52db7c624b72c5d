find_package(GTest REQUIRED)
find_package(TBB REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
include(GoogleTest)

# add_vantage_test(NAME SOURCES... LIBS ... [PROPERTIES ...]): one GoogleTest executable, its tests
# discovered (PROPERTIES: test properties for each of them).
function(add_vantage_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main vantage_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${OCTOMAP_INCLUDE_DIRS})
  target_compile_definitions(${name} PRIVATE
    VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VANTAGE_SHARED_DATA="${VANTAGE_SHARED_DATA}"
    VANTAGE_BINARY="$<TARGET_FILE:vantage>"
    VANTAGE_SANITIZED=$<BOOL:${VANTAGE_SANITIZE}>)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ${T_PROPERTIES})
endfunction()

add_vantage_test(test_kernels SOURCES test_dda.cpp test_camera.cpp test_visibility_kernels.cpp LIBS vantage::kernels Eigen3::Eigen)
find_package(PNG REQUIRED)
add_vantage_test(test_core SOURCES test_geometry.cpp test_occupancy_grid.cpp test_bundle_format.cpp test_packed_rows.cpp test_grid2d.cpp
  test_image.cpp
  LIBS vantage::core nlohmann_json::nlohmann_json PNG::PNG)
add_vantage_test(test_runtime SOURCES test_search.cpp test_session.cpp test_expected_time.cpp test_hostile.cpp LIBS vantage::runtime nlohmann_json::nlohmann_json)
add_vantage_test(test_precompute
  SOURCES test_world_yaml.cpp test_mesh.cpp test_sdf.cpp test_sdf_conventions.cpp test_coverage.cpp test_octomap_io.cpp test_map_builder.cpp test_bake.cpp test_lockstep_walk.cpp test_pair_frusta.cpp test_free_space.cpp
  LIBS vantage::precompute TBB::tbb)
# The built-in worlds mapped once, by the command line with its default options, into
# tests/built_in_maps/NAME.bt for test_worlds: its tests bake the worlds, and each used to map them
# again in its own process (ctest runs every test in a process of its own), about 30 mappings of
# 10-30 s in one run of the suite. MapBuilder.BuiltInWorlds checks each map's start poses and
# support surfaces, MapBuilder.CommandLinesMapIsTheLibrarys the office's against the library's own
# map of it, voxel for voxel. The sanitizer build bakes two worlds only
# (meeting_rooms in bake_fixtures.h's agreementWorlds, the office in the sharded bake) and maps
# just those.
set(VANTAGE_TEST_MAPS "${CMAKE_CURRENT_BINARY_DIR}/built_in_maps")
if(VANTAGE_SANITIZE)
  set(test_map_worlds "meeting_rooms office")
else()
  set(test_map_worlds "office meeting_rooms apartment lab library cafeteria")
endif()
add_test(NAME built_in_maps
  COMMAND sh -c "set -e; mkdir -p '${VANTAGE_TEST_MAPS}'; for w in ${test_map_worlds}; do '$<TARGET_FILE:vantage>' map '${PROJECT_SOURCE_DIR}/maps/'$w.yaml -o '${VANTAGE_TEST_MAPS}/'$w.bt -q --force; done")
set_tests_properties(built_in_maps PROPERTIES FIXTURES_SETUP built_in_maps TIMEOUT 900)
add_vantage_test(test_worlds SOURCES test_worlds.cpp test_backends.cpp
  LIBS vantage::precompute TBB::tbb
  PROPERTIES FIXTURES_REQUIRED built_in_maps ENVIRONMENT "VANTAGE_TEST_MAPS=${VANTAGE_TEST_MAPS}")
add_dependencies(test_worlds vantage)
if(VANTAGE_WITH_PCL)
  add_vantage_test(test_perception SOURCES test_perception.cpp
    LIBS vantage::perception vantage::precompute TBB::tbb)
  add_vantage_test(test_recognition SOURCES test_recognition.cpp
    LIBS vantage::training nlohmann_json::nlohmann_json)
  # A build without PCL (-DVANTAGE_WITH_PCL=OFF, one definition of perception per build:
  # runtime/perception/without_pcl.cpp) still configures, its command line links no PCL, and the
  # one source only that build compiles compiles. Cheap (configure, and one object: ~4 s on 2
  # cores); building that configuration whole took 12 minutes of CI's 2 cores.
  add_test(NAME runtime_without_pcl
    COMMAND sh -c "set -e; d=$(mktemp -d); \"${CMAKE_COMMAND}\" -S \"${PROJECT_SOURCE_DIR}\" -B $d/build -G 'Unix Makefiles' -DCMAKE_UNITY_BUILD=OFF -DVANTAGE_WITH_PCL=OFF -DVANTAGE_WITH_CUDA=OFF -DVANTAGE_BUILD_TESTS=OFF -DVANTAGE_BUILD_BENCH=OFF -DVANTAGE_WITH_ROS=OFF -DVANTAGE_WITH_PYTHON=OFF > $d/configure.log || { cat $d/configure.log; exit 1; }; grep -q 'VANTAGE_WITH_PCL:BOOL=OFF' $d/build/CMakeCache.txt; if grep -i 'pcl\\|vtk' $d/build/tools/CMakeFiles/vantage.dir/link.txt; then echo 'the command line of a build without PCL links PCL'; exit 1; fi; make -C $d/build/runtime/perception without_pcl.o > $d/build.log 2>&1 || { cat $d/build.log; exit 1; }; rm -rf $d")
  set_tests_properties(runtime_without_pcl PROPERTIES TIMEOUT 300)
endif()
add_vantage_test(test_cli SOURCES test_cli.cpp LIBS vantage::precompute vantage::runtime nlohmann_json::nlohmann_json)
add_dependencies(test_cli vantage)
target_compile_definitions(test_cli PRIVATE VANTAGE_HAVE_PCL=$<BOOL:${VANTAGE_WITH_PCL}>)

# The layers' includes point down only (cmake/check_includes.cmake names the rules).
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
         -P ${PROJECT_SOURCE_DIR}/cmake/check_includes.cmake)

# The installed package works for a consumer: install into a temporary prefix, then configure,
# build and run tests/consumer (find_package(vantage), one program per library).
# With PCL, the installed command line renders and recognises (PCL linked in).
set(installed_pcl_check "")
if(VANTAGE_WITH_PCL)
  set(installed_pcl_check "$d/build/tabletop; $d/prefix/bin/vantage render \"${PROJECT_SOURCE_DIR}/tests/data/room.yaml\" --pose 2.5,1.5,0 -o $d/frame.pcd > /dev/null; $d/prefix/bin/vantage recognize $d/frame.pcd > /dev/null; ")
endif()
add_test(NAME install_consumer
  COMMAND sh -c "set -e; d=$(mktemp -d); \"${CMAKE_COMMAND}\" --install \"${PROJECT_BINARY_DIR}\" --prefix $d/prefix > $d/install.log; \"${CMAKE_COMMAND}\" -S \"${CMAKE_CURRENT_SOURCE_DIR}/consumer\" -B $d/build -DCMAKE_PREFIX_PATH=$d/prefix -DCMAKE_BUILD_TYPE=Release > $d/configure.log || { cat $d/configure.log; exit 1; }; \"${CMAKE_COMMAND}\" --build $d/build -j2 > $d/build.log || { tail -40 $d/build.log; exit 1; }; $d/build/consumer \"${PROJECT_SOURCE_DIR}/tests/data/room.yaml\"; $d/build/next_view \"${PROJECT_BINARY_DIR}/tests/office/office_bundle\" 1.0 1.0 0.0 > $d/next_view.txt; \"$<TARGET_FILE:vantage>\" plan \"${PROJECT_BINARY_DIR}/tests/office/office_bundle\" --pose 1.0,1.0,0.0 > $d/plan.txt; head -n \"$(wc -l < $d/plan.txt)\" $d/next_view.txt | cmp - $d/plan.txt; ${installed_pcl_check}rm -rf $d")
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED office)
# The README shows tests/consumer/next_view.cpp as it is.
add_test(NAME readme_example_in_sync
  COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md
          -DEXAMPLE=${CMAKE_CURRENT_SOURCE_DIR}/consumer/next_view.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_example.cmake)

# The default world mapped and baked once, for the Python and ROS tests (tests/office/).
set(VANTAGE_TEST_OFFICE "${CMAKE_CURRENT_BINARY_DIR}/office")
add_test(NAME office_bundle
  COMMAND sh -c "set -e; mkdir -p '${VANTAGE_TEST_OFFICE}'; '$<TARGET_FILE:vantage>' map '${PROJECT_SOURCE_DIR}/maps/office.yaml' -o '${VANTAGE_TEST_OFFICE}/office.bt' -q --force; '$<TARGET_FILE:vantage>' bake '${VANTAGE_TEST_OFFICE}/office.bt' --semantics '${PROJECT_SOURCE_DIR}/maps/semantics.yaml' -o '${VANTAGE_TEST_OFFICE}/office_bundle' -q --force > /dev/null")
set_tests_properties(office_bundle PROPERTIES FIXTURES_SETUP office TIMEOUT 600)
# bake --mpi on 2 ranks against the single process (tools/mpi_shard.cpp; OpenMPI, when built).
if(VANTAGE_HAS_MPI AND MPIEXEC_EXECUTABLE)
  add_test(NAME mpi_bake_two_ranks
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/mpi_bake.sh" "${MPIEXEC_EXECUTABLE}" "$<TARGET_FILE:vantage>"
            "${VANTAGE_TEST_OFFICE}/office.bt" "${PROJECT_SOURCE_DIR}/maps/semantics.yaml"
            "${VANTAGE_SHARED_DATA}/env_small_house/worlds/small_house.world"
            "${VANTAGE_SHARED_DATA}/octomap/freiburg1_360.bt"
            "${VANTAGE_SHARED_DATA}/octomap/fr_079.bt")
  set_tests_properties(mpi_bake_two_ranks PROPERTIES FIXTURES_REQUIRED office TIMEOUT 300)
endif()
add_subdirectory(fuzz)
