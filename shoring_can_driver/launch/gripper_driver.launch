<!-- The WSG gripper (thesis 5.3.3: 60 N, open 110 mm, closed 50 mm). On the robot:
     bus:=socketcan:can0 simulate:=false. -->
<launch>
  <arg name="bus" default="virtual:gripper" />
  <arg name="simulate" default="true" />
  <node pkg="shoring_can_driver" type="gripper_driver" name="gripper_driver" output="screen">
    <param name="bus" value="$(arg bus)" />
    <param name="simulate" value="$(arg simulate)" />
    <param name="max_force_n" value="60.0" />
    <param name="open_width_mm" value="110.0" />
    <param name="closed_width_mm" value="50.0" />
  </node>
</launch>
