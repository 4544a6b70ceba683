<!-- The navigation stack on the kinematic simulator in a map_server world. -->
<launch>
  <arg name="map" default="$(find shoring_nav)/test/data/willow-full.yaml"/>
  <arg name="x" default="10.0"/>
  <arg name="y" default="10.0"/>
  <arg name="yaw" default="0.0"/>
  <node pkg="shoring_nav" type="diff_drive_sim" name="diff_drive_sim">
    <param name="world" value="$(arg map)"/>
    <param name="x" value="$(arg x)"/>
    <param name="y" value="$(arg y)"/>
    <param name="yaw" value="$(arg yaw)"/>
    <rosparam param="footprint">[[0.35, 0.25], [-0.35, 0.25], [-0.35, -0.25], [0.35, -0.25]]</rosparam>
  </node>
  <include file="$(find shoring_nav)/launch/navigation.launch">
    <arg name="map" value="$(arg map)"/>
    <arg name="initial_x" value="$(arg x)"/>
    <arg name="initial_y" value="$(arg y)"/>
    <arg name="initial_yaw" value="$(arg yaw)"/>
  </include>
</launch>
