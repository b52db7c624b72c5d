<!-- vantage on a robot: the node, reading clouds from `cloud` and sending goals to move_base.
     roslaunch vantage_ros vantage.launch bundle:=/path/to/bundle [robot:=turtlebot2_kinect]
       [object:=mug models:=/path/to/models] [mode:=publish_only]
       [cloud:=/camera/depth_registered/points] [rviz:=true] [reset:=true] -->
<launch>
  <arg name="bundle"/>
  <arg name="robot" default=""/>  <!-- a robot profile: maps/robots NAME, or a file -->
  <arg name="policy" default="viewpoint_time"/>
  <arg name="object" default=""/>
  <arg name="models" default=""/>
  <arg name="mode" default="move_base"/>
  <arg name="return_home" default="false"/>
  <arg name="map_frame" default="map"/>
  <arg name="robot_frame" default="base_link"/>
  <arg name="cloud" default="/camera/depth_registered/points"/>
  <arg name="rviz" default="false"/>
  <arg name="state_file" default="~"/>  <!-- ~: $ROS_HOME/vantage/vantage.state.json; "": none -->
  <arg name="reset" default="false"/>  <!-- true: a new search, whatever state_file holds -->

  <node pkg="vantage_ros" type="vantage_node" name="vantage" output="screen">
    <param name="bundle" value="$(arg bundle)"/>
    <param name="robot" value="$(arg robot)"/>
    <param name="policy" value="$(arg policy)"/>
    <param name="object" value="$(arg object)"/>
    <param name="models" value="$(arg models)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="return_home" value="$(arg return_home)"/>
    <param name="map_frame" value="$(arg map_frame)"/>
    <param name="robot_frame" value="$(arg robot_frame)"/>
    <param name="state_file" value="$(arg state_file)"/>
    <param name="reset" value="$(arg reset)"/>
    <remap from="cloud" to="$(arg cloud)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find vantage_ros)/rviz/vantage.rviz"/>
</launch>
