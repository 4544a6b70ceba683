<?xml version="1.0"?>
<!--
  The shoring robot: a Roboterwerk Forbot base (six wheels), a Schunk LWA4P arm mounted near the
  front of the base, a Schunk WSG 50 gripper with the tool frame gripper_tcp, and a SICK LMS100
  at the front. Collision geometry is primitives only (boxes, cylinders, spheres).

  base_link lies on the floor under the centre of the base (x forward, z up), like the robot
  frames of the grounding module. Body 0.80 x 0.50 m, top at z = 0.36 m; the arm's foot
  (arm_base_link) sits on top of the body at x = 0.30 m, so that blocks 0.65 m (tower) and
  0.80 m (heap) ahead of base_link are inside the arm's workspace.

  LWA4P: every joint turns about its own z axis; shoulder 0.205 m above the foot, upper arm
  0.350 m, forearm 0.305 m, spherical wrist (joints 4-6 meet in one point), limits +-2.95 rad
  (joint 3: +-2.69 rad), 1.26 rad/s. With all joints at zero the arm points straight up.
  Joints 2, 3 and 5 turn about the base's y axis in that pose (positive: tilt forward).
  Wrist centre to flange 0.100 m, flange to gripper_tcp 0.132 m (the TCP lies between the
  0.070 m long fingers, 0.010 m above their tips). WSG 50: finger joints give the distance of each finger's
  inner face from the centre (0 ... 0.055 m: stroke 0 ... 110 mm).
-->
<robot name="shoring_robot">
  <link name="base_link"/>

  <!-- Forbot base -->
  <joint name="forbot_body_joint" type="fixed">
    <parent link="base_link"/>
    <child link="forbot_body"/>
    <origin xyz="0 0 0.22" rpy="0 0 0"/>
  </joint>
  <link name="forbot_body">
    <inertial>
      <mass value="60.0"/>
      <inertia ixx="2.0" ixy="0" ixz="0" iyy="3.5" iyz="0" izz="4.5"/>
    </inertial>
    <visual>
      <geometry><box size="0.80 0.50 0.28"/></geometry>
      <material name="forbot_orange"><color rgba="1.0 0.45 0.0 1.0"/></material>
    </visual>
    <collision>
      <geometry><box size="0.80 0.50 0.28"/></geometry>
    </collision>
  </link>

  <joint name="wheel_front_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_front_left"/>
    <origin xyz="0.30 0.31 0.12" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_front_left">
    <visual><geometry><cylinder radius="0.12" length="0.08"/></geometry>
      <material name="wheel_black"><color rgba="0.1 0.1 0.1 1.0"/></material></visual>
    <collision><geometry><cylinder radius="0.12" length="0.08"/></geometry></collision>
  </link>
  <joint name="wheel_middle_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_middle_left"/>
    <origin xyz="0.0 0.31 0.12" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_middle_left">
    <visual><geometry><cylinder radius="0.12" length="0.08"/></geometry>
      <material name="wheel_black"/></visual>
    <collision><geometry><cylinder radius="0.12" length="0.08"/></geometry></collision>
  </link>
  <joint name="wheel_rear_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_rear_left"/>
    <origin xyz="-0.30 0.31 0.12" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_rear_left">
    <visual><geometry><cylinder radius="0.12" length="0.08"/></geometry>
      <material name="wheel_black"/></visual>
    <collision><geometry><cylinder radius="0.12" length="0.08"/></geometry></collision>
  </link>
  <joint name="wheel_front_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_front_right"/>
    <origin xyz="0.30 -0.31 0.12" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_front_right">
    <visual><geometry><cylinder radius="0.12" length="0.08"/></geometry>
      <material name="wheel_black"/></visual>
    <collision><geometry><cylinder radius="0.12" length="0.08"/></geometry></collision>
  </link>
  <joint name="wheel_middle_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_middle_right"/>
    <origin xyz="0.0 -0.31 0.12" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_middle_right">
    <visual><geometry><cylinder radius="0.12" length="0.08"/></geometry>
      <material name="wheel_black"/></visual>
    <collision><geometry><cylinder radius="0.12" length="0.08"/></geometry></collision>
  </link>
  <joint name="wheel_rear_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_rear_right"/>
    <origin xyz="-0.30 -0.31 0.12" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_rear_right">
    <visual><geometry><cylinder radius="0.12" length="0.08"/></geometry>
      <material name="wheel_black"/></visual>
    <collision><geometry><cylinder radius="0.12" length="0.08"/></geometry></collision>
  </link>

  <!-- SICK LMS100 at the front, below the arm -->
  <joint name="laser_joint" type="fixed">
    <parent link="base_link"/>
    <child link="laser_link"/>
    <origin xyz="0.43 0 0.20" rpy="0 0 0"/>
  </joint>
  <link name="laser_link">
    <visual><geometry><box size="0.105 0.102 0.152"/></geometry>
      <material name="sick_blue"><color rgba="0.3 0.6 0.9 1.0"/></material></visual>
    <collision><geometry><box size="0.105 0.102 0.152"/></geometry></collision>
  </link>

  <!-- Schunk LWA4P -->
  <joint name="arm_mount_joint" type="fixed">
    <parent link="base_link"/>
    <child link="arm_base_link"/>
    <origin xyz="0.30 0 0.36" rpy="0 0 0"/>
  </joint>
  <link name="arm_base_link">
    <visual><origin xyz="0 0 0.045"/><geometry><cylinder radius="0.065" length="0.09"/></geometry>
      <material name="schunk_grey"><color rgba="0.7 0.7 0.7 1.0"/></material></visual>
    <collision><origin xyz="0 0 0.045"/>
      <geometry><cylinder radius="0.065" length="0.09"/></geometry></collision>
  </link>

  <joint name="arm_1_joint" type="revolute">
    <parent link="arm_base_link"/>
    <child link="arm_1_link"/>
    <origin xyz="0 0 0.205" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.95" upper="2.95" velocity="1.26" effort="370"/>
  </joint>
  <link name="arm_1_link">
    <visual><origin xyz="0 0 -0.06"/><geometry><cylinder radius="0.06" length="0.11"/></geometry>
      <material name="schunk_grey"/></visual>
    <collision><origin xyz="0 0 -0.06"/>
      <geometry><cylinder radius="0.06" length="0.11"/></geometry></collision>
  </link>

  <joint name="arm_2_joint" type="revolute">
    <parent link="arm_1_link"/>
    <child link="arm_2_link"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.95" upper="2.95" velocity="1.26" effort="370"/>
  </joint>
  <link name="arm_2_link">
    <!-- the upper arm runs along -y of this frame, the shoulder module along z; the tube stops
         0.10 m before the elbow, where the elbow module (arm_3_link) takes over, so that the
         arm can fold as far as its joint 3 limit allows without the two tubes touching -->
    <visual><origin xyz="0 -0.16 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.18"/></geometry>
      <material name="schunk_grey"/></visual>
    <collision><origin xyz="0 -0.16 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.18"/></geometry></collision>
    <collision><geometry><cylinder radius="0.06" length="0.13"/></geometry></collision>
  </link>

  <joint name="arm_3_joint" type="revolute">
    <parent link="arm_2_link"/>
    <child link="arm_3_link"/>
    <origin xyz="0 -0.350 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.69" upper="2.69" velocity="1.26" effort="176"/>
  </joint>
  <link name="arm_3_link">
    <!-- the elbow module, along the joint axis -->
    <visual><geometry><cylinder radius="0.055" length="0.12"/></geometry>
      <material name="schunk_grey"/></visual>
    <collision><geometry><cylinder radius="0.055" length="0.12"/></geometry></collision>
  </link>

  <joint name="arm_4_joint" type="revolute">
    <parent link="arm_3_link"/>
    <child link="arm_4_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.95" upper="2.95" velocity="1.26" effort="176"/>
  </joint>
  <link name="arm_4_link">
    <!-- the forearm, along z of this frame -->
    <visual><origin xyz="0 0 0.175"/><geometry><cylinder radius="0.04" length="0.15"/></geometry>
      <material name="schunk_grey"/></visual>
    <collision><origin xyz="0 0 0.175"/>
      <geometry><cylinder radius="0.04" length="0.15"/></geometry></collision>
  </link>

  <joint name="arm_5_joint" type="revolute">
    <parent link="arm_4_link"/>
    <child link="arm_5_link"/>
    <origin xyz="0 0 0.305" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.95" upper="2.95" velocity="1.26" effort="41.6"/>
  </joint>
  <link name="arm_5_link">
    <visual><geometry><sphere radius="0.055"/></geometry><material name="schunk_grey"/></visual>
    <collision><geometry><sphere radius="0.055"/></geometry></collision>
  </link>

  <joint name="arm_6_joint" type="revolute">
    <parent link="arm_5_link"/>
    <child link="arm_6_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.95" upper="2.95" velocity="1.26" effort="20.1"/>
  </joint>
  <link name="arm_6_link">
    <visual><origin xyz="0 0 0.075"/><geometry><cylinder radius="0.04" length="0.05"/></geometry>
      <material name="schunk_grey"/></visual>
    <collision><origin xyz="0 0 0.075"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry></collision>
  </link>

  <!-- Schunk WSG 50 -->
  <joint name="gripper_mount_joint" type="fixed">
    <parent link="arm_6_link"/>
    <child link="gripper_base_link"/>
    <origin xyz="0 0 0.100" rpy="0 0 0"/>
  </joint>
  <link name="gripper_base_link">
    <visual><origin xyz="0 0 0.036"/><geometry><box size="0.146 0.050 0.072"/></geometry>
      <material name="schunk_grey"/></visual>
    <collision><origin xyz="0 0 0.036"/><geometry><box size="0.146 0.050 0.072"/></geometry>
    </collision>
  </link>

  <joint name="gripper_finger_left_joint" type="prismatic">
    <parent link="gripper_base_link"/>
    <child link="gripper_finger_left"/>
    <origin xyz="0 0 0.072" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.0" upper="0.055" velocity="0.42" effort="80"/>
  </joint>
  <link name="gripper_finger_left">
    <visual><origin xyz="0.010 0 0.035"/><geometry><box size="0.020 0.030 0.070"/></geometry>
      <material name="schunk_grey"/></visual>
    <collision><origin xyz="0.010 0 0.035"/><geometry><box size="0.020 0.030 0.070"/></geometry>
    </collision>
  </link>

  <joint name="gripper_finger_right_joint" type="prismatic">
    <parent link="gripper_base_link"/>
    <child link="gripper_finger_right"/>
    <origin xyz="0 0 0.072" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0.0" upper="0.055" velocity="0.42" effort="80"/>
    <mimic joint="gripper_finger_left_joint"/>
  </joint>
  <link name="gripper_finger_right">
    <visual><origin xyz="-0.010 0 0.035"/><geometry><box size="0.020 0.030 0.070"/></geometry>
      <material name="schunk_grey"/></visual>
    <collision><origin xyz="-0.010 0 0.035"/><geometry><box size="0.020 0.030 0.070"/></geometry>
    </collision>
  </link>

  <joint name="gripper_tcp_joint" type="fixed">
    <parent link="gripper_base_link"/>
    <child link="gripper_tcp"/>
    <origin xyz="0 0 0.132" rpy="0 0 0"/>
  </joint>
  <link name="gripper_tcp"/>
</robot>
