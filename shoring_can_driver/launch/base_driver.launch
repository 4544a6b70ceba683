<!-- The Forbot base: cmd_vel in, odom and tf odom -> base_link out. On the robot (its own
     bus, thesis 5.6): bus:=socketcan:can1 simulate:=false. -->
<launch>
  <arg name="bus" default="virtual:base" />
  <arg name="simulate" default="true" />
  <arg name="wheel_radius_m" default="0.1" />
  <arg name="track_width_m" default="0.5" />
  <node pkg="shoring_can_driver" type="base_driver" name="base_driver" output="screen">
    <param name="bus" value="$(arg bus)" />
    <param name="simulate" value="$(arg simulate)" />
    <param name="wheel_radius_m" value="$(arg wheel_radius_m)" />
    <param name="track_width_m" value="$(arg track_width_m)" />
  </node>
</launch>
