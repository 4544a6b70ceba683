<!-- The LWA4P's joints. On the robot: bus:=socketcan:can0. Without hardware (default): six
     simulated joints on an in-process virtual bus. Replay: bus:=replay:/path/to/candump.log. -->
<launch>
  <arg name="bus" default="virtual:arm" />
  <arg name="simulate" default="true" />
  <arg name="bus_config" default="$(find shoring_can_driver)/config/lwa4p_bus.yaml" />
  <arg name="record" default="" />
  <node pkg="shoring_can_driver" type="arm_driver" name="arm_driver" output="screen">
    <param name="bus" value="$(arg bus)" />
    <param name="simulate" value="$(arg simulate)" />
    <param name="bus_config" value="$(arg bus_config)" />
    <param name="record" value="$(arg record)" />
  </node>
</launch>
