# vantage_ros as a catkin package (ros/CMakeLists.txt includes this when it is not part of
# vantage's own build): catkin generates the messages, the libraries beneath the node are built
# from the repository this package sits in (only those the node links), and `catkin_make install`
# installs the node, its messages and its launch and RViz files as any ROS package.
cmake_minimum_required(VERSION 3.22)
project(vantage_ros LANGUAGES C CXX)

find_package(catkin REQUIRED COMPONENTS roscpp actionlib tf2_ros tf2 message_generation
             std_msgs geometry_msgs nav_msgs sensor_msgs move_base_msgs visualization_msgs
             std_srvs rosgraph_msgs)
add_message_files(DIRECTORY msg FILES Detection.msg DetectionArray.msg Status.msg)
add_service_files(DIRECTORY srv FILES Blacklist.srv PlanOnce.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs nav_msgs)
catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs nav_msgs)

# The libraries, from the repository around this package: none of its front ends, tests or
# tools (EXCLUDE_FROM_ALL: only what the node links is built).
set(VANTAGE_WITH_ROS OFF CACHE STRING "" FORCE)
set(VANTAGE_WITH_PYTHON OFF CACHE STRING "" FORCE)
set(VANTAGE_WITH_MPI OFF CACHE STRING "" FORCE)
set(VANTAGE_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(VANTAGE_BUILD_BENCH OFF CACHE BOOL "" FORCE)
add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/.. ${CMAKE_CURRENT_BINARY_DIR}/vantage EXCLUDE_FROM_ALL)

find_package(nlohmann_json REQUIRED)
set(node_sources src/main.cpp src/node.cpp src/node_search.cpp src/node_publish.cpp
                 src/node_state.cpp src/node_util.cpp)
add_executable(vantage_node ${node_sources})
add_dependencies(vantage_node ${PROJECT_NAME}_generate_messages_cpp)
target_include_directories(vantage_node SYSTEM PRIVATE ${CATKIN_DEVEL_PREFIX}/include
                           ${catkin_INCLUDE_DIRS})
target_link_libraries(vantage_node PRIVATE vantage::runtime vantage::perception
                      ${catkin_LIBRARIES} nlohmann_json::nlohmann_json)
# ROS 1's message headers use std::allocator<void>::rebind, which C++20 removed (as in-tree).
set_source_files_properties(${node_sources} PROPERTIES COMPILE_OPTIONS -std=c++17)

install(TARGETS vantage_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
