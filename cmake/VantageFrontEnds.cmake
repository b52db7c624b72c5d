# Finds what the ROS node and the Python module need and adds ros/ and python/ when it is there
# (AUTO), or fails with what to install (ON).

# Python: nanobind from the interpreter (scripts/install-deps.sh installs it into .venv).
if(NOT VANTAGE_WITH_PYTHON STREQUAL "OFF")
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
  set(nb_dir "")
  if(Python_FOUND)
    execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                    OUTPUT_VARIABLE nb_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
  if(nb_dir)
    set(nanobind_DIR "${nb_dir}")
    set(VANTAGE_HAVE_PYTHON ON)
    message(STATUS "vantage: building the Python module for ${Python_EXECUTABLE}")
    add_subdirectory(python)
  elseif(VANTAGE_WITH_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "VANTAGE_WITH_PYTHON=ON but ${Python_EXECUTABLE} has no nanobind "
                        "(scripts/install-deps.sh puts it in .venv; or pip install nanobind)")
  else()
    message(STATUS "vantage: no Python module (no nanobind for '${Python_EXECUTABLE}'); "
                   "scripts/install-deps.sh installs it into .venv")
    set(VANTAGE_HAVE_PYTHON OFF)
  endif()
endif()

# ROS 1 from Debian 12's own archive: roscpp's CMake config, and the other libraries and message
# headers found directly. (The catkin configs of actionlib and tf2_ros would pull catkin into
# this build, with its own testing and GTest set-up.)
if(NOT VANTAGE_WITH_ROS STREQUAL "OFF")
  set(ros_missing)
  find_package(roscpp QUIET)
  if(NOT roscpp_FOUND)
    list(APPEND ros_missing "roscpp (ros-core-dev)")
  endif()
  foreach(lib actionlib tf2_ros tf2)
    find_library(VANTAGE_ROS_${lib}_LIBRARY ${lib})
    if(NOT VANTAGE_ROS_${lib}_LIBRARY)
      list(APPEND ros_missing "lib${lib}")
    endif()
  endforeach()
  foreach(header actionlib/client/simple_action_client.h move_base_msgs/MoveBaseAction.h
                 nav_msgs/OccupancyGrid.h sensor_msgs/PointCloud2.h std_srvs/Trigger.h
                 visualization_msgs/MarkerArray.h tf2_ros/transform_listener.h)
    string(MAKE_C_IDENTIFIER ${header} var)
    find_path(VANTAGE_ROS_${var} ${header})
    if(NOT VANTAGE_ROS_${var})
      list(APPEND ros_missing ${header})
    endif()
  endforeach()
  foreach(tool /usr/lib/gencpp/gen_cpp.py /usr/lib/genpy/genmsg_py.py)
    if(NOT EXISTS ${tool})
      list(APPEND ros_missing ${tool})
    endif()
  endforeach()
  if(ros_missing)
    if(VANTAGE_WITH_ROS STREQUAL "ON")
      message(FATAL_ERROR "VANTAGE_WITH_ROS=ON but missing: ${ros_missing}; run "
                          "scripts/install-deps.sh (Debian's ROS 1 packages)")
    endif()
    message(STATUS "vantage: no ROS node (missing: ${ros_missing}); scripts/install-deps.sh "
                   "installs Debian's ROS 1 packages")
    set(VANTAGE_HAVE_ROS OFF)
  else()
    set(VANTAGE_HAVE_ROS ON)
    set(std_msgs_DIR /usr/share/std_msgs/cmake)
    set(geometry_msgs_DIR /usr/share/geometry_msgs/cmake)
    set(nav_msgs_DIR /usr/share/nav_msgs/cmake)
    set(VANTAGE_ROS_INCLUDE_DIRS ${roscpp_INCLUDE_DIRS})
    set(VANTAGE_ROS_LIBRARIES ${VANTAGE_ROS_actionlib_LIBRARY} ${VANTAGE_ROS_tf2_ros_LIBRARY}
                              ${VANTAGE_ROS_tf2_LIBRARY} ${roscpp_LIBRARIES})
    message(STATUS "vantage: building the ROS 1 node (ros/)")
    add_subdirectory(ros)
  endif()
endif()
