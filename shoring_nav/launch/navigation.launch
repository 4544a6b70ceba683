<!-- Map server, localization and move_base for the real robot or a simulator that publishes
     scan, odom and tf odom -> base_link. -->
<launch>
  <arg name="map" default="$(find shoring_nav)/test/data/willow-full.yaml"/>
  <arg name="initial_x" default="10.0"/>
  <arg name="initial_y" default="10.0"/>
  <arg name="initial_yaw" default="0.0"/>
  <node pkg="shoring_nav" type="map_server" name="map_server" args="$(arg map)"/>
  <node pkg="shoring_nav" type="localization" name="localization">
    <rosparam file="$(find shoring_nav)/config/localization_params.yaml" command="load"/>
    <param name="initial_pose_x" value="$(arg initial_x)"/>
    <param name="initial_pose_y" value="$(arg initial_y)"/>
    <param name="initial_pose_a" value="$(arg initial_yaw)"/>
  </node>
  <node pkg="shoring_nav" type="move_base" name="move_base">
    <rosparam file="$(find shoring_nav)/config/move_base_params.yaml" command="load"/>
  </node>
</launch>
