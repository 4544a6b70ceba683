<!-- The Bullet world of a scenario with the robot of shoring_description's URDF behind the
     drivers' interfaces (cmd_vel, odom, scan, joint_states, arm_driver/..., gripper_driver/...),
     and robot_state_publisher for the links' tf. shoring_bringup's sim.launch includes it. -->
<launch>
  <arg name="scenario" default="$(find shoring_sim)/scenarios/test_room.yaml" />
  <arg name="real_time_factor" default="1.0" />
  <!-- direct: the simulator offers the arm and gripper interfaces itself. can: shoring_can_driver's
       arm_driver and gripper_driver offer them, on their buses with simulated CiA 402 drives and
       a simulated WSG (~simulate), and the Bullet arm and fingers follow their joint_states; a
       block between the fingers is reported to the gripper (gripper_driver/sim/insert_part).
       The drivers run on wall-clock time: use real_time_factor 1 with drivers:=can. -->
  <arg name="drivers" default="direct" />
  <arg name="use_sim_time" default="true" />
  <arg name="publish_map_odom" default="false" />
  <!-- /clock messages per simulated second (at most one per physics step, 200 Hz); empty: the
       node's default, 40 Hz, and every step with drivers:=can (their timers run on ROS time) -->
  <arg name="clock_rate_hz" default="" />
  <!-- odom (with its tf and ground truth) per simulated second; empty: the node's default,
       50 Hz as base_driver -->
  <arg name="odom_rate_hz" default="" />
  <!-- joint_states per simulated second; empty: the node's default, 50 Hz as base_driver -->
  <arg name="joint_states_rate_hz" default="" />
  <!-- robot_state_publisher's tf of the arm, finger and wheel links per simulated second (at
       most one per joint_states message) -->
  <arg name="link_tf_rate_hz" default="50.0" />
  <param name="/use_sim_time" value="$(arg use_sim_time)" />
  <param name="robot_description" textfile="$(find shoring_description)/urdf/shoring_robot.urdf" />
  <!-- can: the laser goes through the real driver as well. The simulator's ray-cast scan is
       published on sim/laser_scan, lms100_simulator serves it as CoLa-A telegrams on loopback
       (one telegram per scan) and shoring_lms100's lms100 driver publishes it on scan. -->
  <arg name="laser_port" default="0" doc="can: the simulated LMS100's TCP port on 127.0.0.1 (0: a free one, so that simulations side by side never collide)" />
  <group if="$(eval drivers == 'can')">
    <node pkg="shoring_lms100" type="lms100_simulator" name="lms100_simulator" output="screen" required="true">
      <param name="source" value="topic" />
      <param name="port" value="$(arg laser_port)" />
      <remap from="scan_in" to="sim/laser_scan" />
    </node>
    <node pkg="shoring_lms100" type="lms100" name="lms100" output="screen">
      <param name="host" value="127.0.0.1" />
      <!-- the port the simulator bound, read before every connect -->
      <param name="port_param" value="/lms100_simulator/bound_port" />
      <param name="frame_id" value="laser_link" />
      <!-- the Bullet world needs a while to load before its first scan -->
      <param name="scan_timeout_s" value="5.0" />
    </node>
  </group>
  <remap if="$(eval drivers == 'can')" from="scan" to="sim/laser_scan" />
  <node pkg="shoring_sim" type="sim_node" name="shoring_sim" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)" />
    <param name="real_time_factor" value="$(arg real_time_factor)" />
    <param name="drivers" value="$(arg drivers)" />
    <param name="publish_map_odom" value="$(arg publish_map_odom)" />
    <param if="$(eval clock_rate_hz != '')" name="clock_rate_hz" value="$(arg clock_rate_hz)" />
    <param if="$(eval odom_rate_hz != '')" name="odom_rate_hz" value="$(arg odom_rate_hz)" />
    <param if="$(eval joint_states_rate_hz != '')" name="joint_states_rate_hz" value="$(arg joint_states_rate_hz)" />
  </node>
  <group if="$(eval drivers == 'can')">
    <node pkg="shoring_can_driver" type="arm_driver" name="arm_driver" output="screen">
      <param name="bus" value="virtual:arm" />
      <param name="simulate" value="true" />
      <param name="sim_speed_factor" value="1.5" />
    </node>
    <node pkg="shoring_can_driver" type="gripper_driver" name="gripper_driver" output="screen">
      <param name="bus" value="virtual:gripper" />
      <param name="simulate" value="true" />
      <param name="max_force_n" value="60.0" />
      <param name="open_width_mm" value="110.0" />
      <param name="closed_width_mm" value="50.0" />
      <param name="publish_rate_hz" value="50.0" />
      <param name="sim_part_width_mm" value="100.0" />
    </node>
  </group>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <param name="publish_frequency" value="$(arg link_tf_rate_hz)" />
  </node>
</launch>
