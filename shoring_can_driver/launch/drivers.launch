<!-- All three drivers. simulate:=false with the robot's buses for the real hardware. -->
<launch>
  <arg name="simulate" default="true" />
  <arg name="arm_bus" default="virtual:arm" />
  <arg name="gripper_bus" default="virtual:gripper" />
  <arg name="base_bus" default="virtual:base" />
  <include file="$(find shoring_can_driver)/launch/arm_driver.launch">
    <arg name="bus" value="$(arg arm_bus)" />
    <arg name="simulate" value="$(arg simulate)" />
  </include>
  <include file="$(find shoring_can_driver)/launch/gripper_driver.launch">
    <arg name="bus" value="$(arg gripper_bus)" />
    <arg name="simulate" value="$(arg simulate)" />
  </include>
  <include file="$(find shoring_can_driver)/launch/base_driver.launch">
    <arg name="bus" value="$(arg base_bus)" />
    <arg name="simulate" value="$(arg simulate)" />
  </include>
</launch>
