<?xml version="1.0"?>
<package format="2">
  <name>vantage_ros</name>
  <version>0.1.0</version>
  <description>
    vantage on a ROS 1 robot: the next best view for object search from a baked bundle, goals to
    move_base (or published only), the explored area from the depth camera's clouds, and
    recognition of the searched object.
  </description>
  <maintainer email="vantage@example.org">vantage</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>actionlib</depend>
  <depend>move_base_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2_ros</depend>
  <depend>message_runtime</depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosbag</test_depend>
</package>
