# vantage_ros: the ROS 1 node, on Debian 12's own ROS packages (scripts/install-deps.sh). Two
# ways to build it:
# - Inside vantage's own build (the default): built when roscpp and the message packages are
#   found; no catkin workspace is needed: the messages are generated with gencpp/genpy as catkin
#   would, and the package is assembled in the build tree (build/ros/vantage_ros: package.xml,
#   launch, rviz, test, the node), so ROS_PACKAGE_PATH=build/ros makes `rosrun vantage_ros
#   vantage_node`, roslaunch and rostest find it.
# - As a catkin package: the repository cloned into a workspace's src/, `catkin_make` (or
#   `catkin build`) finds this package.xml and builds this file on its own; it then builds the
#   libraries the node needs from the repository around it (catkin_ws.cmake).
if(NOT TARGET vantage_runtime)
  include(${CMAKE_CURRENT_LIST_DIR}/catkin_ws.cmake)
  return()
endif()
set(pkg vantage_ros)
set(pkg_dir "${CMAKE_CURRENT_BINARY_DIR}/${pkg}")
set(gen_cpp "${CMAKE_CURRENT_BINARY_DIR}/include/${pkg}")
set(gen_py "${CMAKE_CURRENT_BINARY_DIR}/python/${pkg}")
# Debian's genmsg/gencpp/genpy are modules of the system Python, whatever python3 is on PATH.
find_program(VANTAGE_ROS_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)

set(msg_search -I${pkg}:${CMAKE_CURRENT_SOURCE_DIR}/msg)
foreach(dep std_msgs geometry_msgs nav_msgs)
  list(APPEND msg_search -I${dep}:${${dep}_DIR}/../msg)
endforeach()

set(cpp_headers)
set(py_files)
file(GLOB msgs RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} msg/*.msg)
file(GLOB srvs RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} srv/*.srv)
foreach(f ${msgs} ${srvs})
  get_filename_component(name ${f} NAME_WE)
  get_filename_component(kind ${f} EXT)
  string(SUBSTRING ${kind} 1 -1 kind)  # msg or srv
  set(headers ${gen_cpp}/${name}.h)
  set(py_gen /usr/lib/genpy/genmsg_py.py)
  if(kind STREQUAL "srv")
    list(APPEND headers ${gen_cpp}/${name}Request.h ${gen_cpp}/${name}Response.h)
    set(py_gen /usr/lib/genpy/gensrv_py.py)
  endif()
  add_custom_command(
    OUTPUT ${headers} ${gen_py}/${kind}/_${name}.py
    COMMAND ${VANTAGE_ROS_PYTHON} /usr/lib/gencpp/gen_cpp.py ${CMAKE_CURRENT_SOURCE_DIR}/${f}
            -p ${pkg} ${msg_search} -o ${gen_cpp} -e /usr/share/gencpp
    COMMAND ${VANTAGE_ROS_PYTHON} ${py_gen} ${CMAKE_CURRENT_SOURCE_DIR}/${f} -p ${pkg}
            ${msg_search} -o ${gen_py}/${kind}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${msgs} ${srvs}
    COMMENT "vantage_ros: generating ${f}")
  list(APPEND cpp_headers ${headers})
  list(APPEND py_files ${gen_py}/${kind}/_${name}.py)
endforeach()
add_custom_command(
  OUTPUT ${gen_py}/__init__.py ${gen_py}/msg/__init__.py ${gen_py}/srv/__init__.py
  COMMAND ${CMAKE_COMMAND} -E touch ${gen_py}/__init__.py
  COMMAND ${VANTAGE_ROS_PYTHON} /usr/lib/genpy/genmsg_py.py --initpy -p ${pkg} -o ${gen_py}/msg
  COMMAND ${VANTAGE_ROS_PYTHON} /usr/lib/genpy/gensrv_py.py --initpy -p ${pkg} -o ${gen_py}/srv
  DEPENDS ${py_files})
add_custom_target(vantage_ros_messages DEPENDS ${cpp_headers} ${gen_py}/__init__.py)

find_package(nlohmann_json REQUIRED)
add_executable(vantage_node src/main.cpp src/node.cpp src/node_search.cpp src/node_publish.cpp
               src/node_state.cpp src/node_util.cpp)
add_dependencies(vantage_node vantage_ros_messages)
target_include_directories(vantage_node SYSTEM PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include
                           ${VANTAGE_ROS_INCLUDE_DIRS})
target_link_libraries(vantage_node PRIVATE vantage::runtime vantage::perception
                      ${VANTAGE_ROS_LIBRARIES} nlohmann_json::nlohmann_json vantage_warnings)
# ROS 1 message headers use std::allocator<void>::rebind, which C++20 removed.
set_target_properties(vantage_node PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${pkg_dir})
# ROS 1's message headers use std::allocator<void>::rebind, which C++20 removed: the node is
# C++17. The libraries ask for C++20 in their interface; a source's own options come after the
# target's on the command line, and the public headers the node includes are C++17.
set_source_files_properties(src/main.cpp src/node.cpp src/node_search.cpp src/node_publish.cpp
                            src/node_state.cpp src/node_util.cpp PROPERTIES COMPILE_OPTIONS -std=c++17)

# The package as ROS tools look for it.
foreach(f package.xml launch/vantage.launch rviz/vantage.rviz)
  configure_file(${f} ${pkg_dir}/${f} COPYONLY)
endforeach()
file(GLOB test_files LIST_DIRECTORIES false RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} test/*)
foreach(f ${test_files})
  configure_file(${f} ${pkg_dir}/${f} COPYONLY)
  file(CHMOD ${pkg_dir}/${f} PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ
       GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
endforeach()

install(TARGETS vantage_node RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/${pkg} COMPONENT ros)
install(FILES package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/${pkg} COMPONENT ros)
install(DIRECTORY launch rviz msg srv DESTINATION ${CMAKE_INSTALL_DATADIR}/${pkg} COMPONENT ros)
install(DIRECTORY ${gen_cpp} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT ros)

# rostest with a real roscore (rostest starts one), then the bag of that run replayed offline
# against `vantage plan`. The camera renders with the Python module, so both need it.
if(VANTAGE_BUILD_TESTS AND VANTAGE_HAVE_PYTHON)
  set(office "${PROJECT_BINARY_DIR}/tests/office")
  set(ros_out "${CMAKE_CURRENT_BINARY_DIR}/test_run")
  set(ros_env
    "ROS_PACKAGE_PATH=${CMAKE_CURRENT_BINARY_DIR}:/usr/share"
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python:${CMAKE_CURRENT_BINARY_DIR}/python"
    "ROS_HOME=${CMAKE_CURRENT_BINARY_DIR}/ros_home" "ROS_HOSTNAME=localhost"
    "ROSCONSOLE_FORMAT=[\${severity}] [\${node}] \${message}")
  add_test(NAME ros_prepare
    COMMAND ${pkg_dir}/test/prepare.sh ${ros_out} $<TARGET_FILE:vantage> ${PROJECT_SOURCE_DIR})
  set_tests_properties(ros_prepare PROPERTIES FIXTURES_SETUP ros_data FIXTURES_REQUIRED office
                       TIMEOUT 900)
  add_test(NAME ros_node_search
    COMMAND rostest vantage_ros node.test bundle:=${office}/office_bundle
            models:=${ros_out}/models object:=cube world:=${ros_out}/office_with_cube.yaml
            "start:=[1.0, 1.0, 0.0]" bag:=${ros_out}/search.bag
            results:=${ros_out}/search_results.json save_clusters:=${ros_out}/clusters)
  set_tests_properties(ros_node_search PROPERTIES ENVIRONMENT "${ros_env}" TIMEOUT 400
                       FIXTURES_REQUIRED "office;ros_data" FIXTURES_SETUP ros_bag
                       RESOURCE_LOCK roscore)
  add_test(NAME ros_node_publish_only
    COMMAND rostest vantage_ros publish_only.test bundle:=${office}/office_bundle
            world:=${PROJECT_SOURCE_DIR}/maps/office.yaml)
  set_tests_properties(ros_node_publish_only PROPERTIES ENVIRONMENT "${ros_env}" TIMEOUT 300
                       FIXTURES_REQUIRED office RESOURCE_LOCK roscore)
  # Faults in one search: a stalled goal, the node killed and restarted (it resumes from its
  # state file), tf withheld for 10 s, move_base killed and restarted; then its bag replayed.
  add_test(NAME ros_node_faults
    COMMAND sh -c "rm -f '${ros_out}/faults_state.json'; exec rostest vantage_ros faults.test bundle:='${office}/office_bundle' world:='${PROJECT_SOURCE_DIR}/maps/office.yaml' state_file:='${ros_out}/faults_state.json' bag:='${ros_out}/faults.bag' results:='${ros_out}/faults_results.json'")
  set_tests_properties(ros_node_faults PROPERTIES ENVIRONMENT "${ros_env}" TIMEOUT 400
                       FIXTURES_REQUIRED "office;ros_data" FIXTURES_SETUP ros_faults_bag
                       RESOURCE_LOCK roscore)
  add_test(NAME ros_replay_faults
    COMMAND ${VANTAGE_ROS_PYTHON} ${pkg_dir}/test/test_replay.py ${ros_out}/faults.bag
            ${office}/office_bundle $<TARGET_FILE:vantage>)
  set_tests_properties(ros_replay_faults PROPERTIES ENVIRONMENT "${ros_env}" TIMEOUT 300
                       FIXTURES_REQUIRED "office;ros_faults_bag")
  # A 30 Hz flood of Kinect-sized clouds for 5 minutes (VANTAGE_ROS_FLOOD_S): the newest kept,
  # none older than ~max_cloud_age used, recognition off the callback thread, memory flat.
  set(VANTAGE_ROS_FLOOD_S 300 CACHE STRING "How long the ROS cloud-flood test floods (s)")
  add_test(NAME ros_node_flood
    COMMAND rostest vantage_ros flood.test bundle:=${office}/office_bundle
            world:=${ros_out}/office_with_cube.yaml models:=${ros_out}/models
            state_file:=${ros_out}/flood_state.json results:=${ros_out}/flood_results.json
            duration_s:=${VANTAGE_ROS_FLOOD_S})
  set_tests_properties(ros_node_flood PROPERTIES ENVIRONMENT "${ros_env}"
                       TIMEOUT 900 FIXTURES_REQUIRED "office;ros_data" RESOURCE_LOCK roscore)
  # Installed as ROS users install packages: a catkin workspace holding a copy of this
  # repository, catkin_make and catkin_make install, then roslaunch from devel/ and install/.
  if(EXISTS /usr/bin/catkin_make)
    add_test(NAME ros_catkin_workspace
      COMMAND ${pkg_dir}/test/catkin_ws.sh ${PROJECT_SOURCE_DIR}
              ${CMAKE_CURRENT_BINARY_DIR}/test_catkin ${office}/office_bundle)
    set_tests_properties(ros_catkin_workspace PROPERTIES TIMEOUT 1200 FIXTURES_REQUIRED office)
  else()
    message(STATUS "vantage: no /usr/bin/catkin_make (Debian's catkin): the catkin workspace "
                   "test is left out")
  endif()
  add_test(NAME ros_replay_matches_plan
    COMMAND ${VANTAGE_ROS_PYTHON} ${pkg_dir}/test/test_replay.py ${ros_out}/search.bag
            ${office}/office_bundle $<TARGET_FILE:vantage>)
  set_tests_properties(ros_replay_matches_plan PROPERTIES ENVIRONMENT "${ros_env}" TIMEOUT 300
                       FIXTURES_REQUIRED "office;ros_bag")

  # A real Kinect stream (TUM RGB-D fr1/rpy, every 2nd of the shared frames) as a bag, played
  # on sim time into the node in publish_only mode on a bundle of freiburg1_360.bt: its explored
  # cells against `vantage replay`'s. The bag (about 450 MB) is removed afterwards.
  set(tum_dir "${VANTAGE_SHARED_DATA}/tum_fr1_rpy")
  if(EXISTS "${tum_dir}/depth.txt")
    set(fr1 "${CMAKE_CURRENT_BINARY_DIR}/test_tum")
    add_test(NAME ros_prepare_tum
      COMMAND sh -c "set -e; mkdir -p '${fr1}'; '$<TARGET_FILE:vantage>' bake '${VANTAGE_SHARED_DATA}/octomap/freiburg1_360.bt' --semantics '${PROJECT_SOURCE_DIR}/maps/semantics.yaml' -o '${fr1}/bundle' -q --force > /dev/null; rm -f '${fr1}/tum.bag'; exec ${VANTAGE_ROS_PYTHON} '${pkg_dir}/test/tum_to_bag.py' '${tum_dir}' '${fr1}/bundle' '$<TARGET_FILE:vantage>' '${fr1}/tum.bag' 2")
    set_tests_properties(ros_prepare_tum PROPERTIES ENVIRONMENT "${ros_env}" FIXTURES_SETUP ros_tum
                         TIMEOUT 600)
    add_test(NAME ros_node_tum_replay
      COMMAND rostest vantage_ros tum_replay.test bundle:=${fr1}/bundle bag:=${fr1}/tum.bag
              state_file:=${fr1}/state.json results:=${fr1}/tum_results.json)
    set_tests_properties(ros_node_tum_replay PROPERTIES ENVIRONMENT "${ros_env}" TIMEOUT 400
                         FIXTURES_REQUIRED ros_tum RESOURCE_LOCK roscore)
    add_test(NAME ros_cleanup_tum COMMAND ${CMAKE_COMMAND} -E rm -f ${fr1}/tum.bag)
    set_tests_properties(ros_cleanup_tum PROPERTIES FIXTURES_CLEANUP ros_tum)
  else()
    message(STATUS "vantage: ${tum_dir} not found: the ROS test on a real Kinect stream is left "
                   "out (-DVANTAGE_SHARED_DATA=...)")
  endif()

  # The same on the shared AWS small house, a whole exploration without recognition (with the
  # two-class test store, its decor is now and then taken for a cube), where the decision
  # latency is measured; skipped without the shared data.
  set(house_world "${VANTAGE_SHARED_DATA}/env_small_house/worlds/small_house.world")
  if(EXISTS "${house_world}")
    set(house "${CMAKE_CURRENT_BINARY_DIR}/test_small_house")
    add_test(NAME ros_prepare_small_house
      COMMAND sh -c "set -e; mkdir -p '${house}'; '$<TARGET_FILE:vantage>' map '${house_world}' -o '${house}/small_house.bt' -q --force > /dev/null; '$<TARGET_FILE:vantage>' bake '${house}/small_house.bt' --semantics '${PROJECT_SOURCE_DIR}/maps/semantics.yaml' -o '${house}/bundle' -q --force > /dev/null")
    set_tests_properties(ros_prepare_small_house PROPERTIES FIXTURES_SETUP ros_house TIMEOUT 600)
    add_test(NAME ros_node_small_house
      COMMAND rostest vantage_ros node.test bundle:=${house}/bundle world:=${house_world}
              bag:=${house}/search.bag results:=${house}/search_results.json time_limit:=500)
    set_tests_properties(ros_node_small_house PROPERTIES ENVIRONMENT "${ros_env}" TIMEOUT 600
                         FIXTURES_REQUIRED "ros_house" FIXTURES_SETUP ros_house_bag
                         RESOURCE_LOCK roscore)
    add_test(NAME ros_replay_small_house
      COMMAND ${VANTAGE_ROS_PYTHON} ${pkg_dir}/test/test_replay.py ${house}/search.bag
              ${house}/bundle $<TARGET_FILE:vantage> 4)
    set_tests_properties(ros_replay_small_house PROPERTIES ENVIRONMENT "${ros_env}" TIMEOUT 600
                         FIXTURES_REQUIRED "ros_house;ros_house_bag")
  else()
    message(STATUS "vantage: ${house_world} not found: the ROS test on the small house is left "
                   "out (-DVANTAGE_SHARED_DATA=...)")
  endif()
endif()
