<!-- The robot's two CAN buses with simulated devices in their own nodes, and the drivers on
     them, each bus shared by processes over loopback UDP (thesis 5.6: arm and gripper on one
     bus, the base on another). Swap the udp: buses for socketcan:can0 / socketcan:can1 and
     drop the device_simulator nodes to run the same drivers on the robot. -->
<launch>
  <arg name="arm_bus" default="udp:47300/arm" />
  <arg name="base_bus" default="udp:47301/base" />

  <node pkg="shoring_can_driver" type="device_simulator" name="arm_devices" output="screen">
    <param name="bus" value="$(arg arm_bus)" />
    <param name="bus_config" value="$(find shoring_can_driver)/config/lwa4p_bus.yaml" />
    <param name="gripper" value="true" />
  </node>
  <node pkg="shoring_can_driver" type="device_simulator" name="base_devices" output="screen">
    <param name="bus" value="$(arg base_bus)" />
    <param name="bus_config" value="$(find shoring_can_driver)/config/forbot_bus.yaml" />
    <param name="sim_speed_factor" value="1.0" />
  </node>

  <node pkg="shoring_can_driver" type="arm_driver" name="arm_driver" output="screen">
    <param name="bus" value="$(arg arm_bus)" />
  </node>
  <node pkg="shoring_can_driver" type="gripper_driver" name="gripper_driver" output="screen">
    <param name="bus" value="$(arg arm_bus)" />
  </node>
  <node pkg="shoring_can_driver" type="base_driver" name="base_driver" output="screen">
    <param name="bus" value="$(arg base_bus)" />
  </node>
</launch>
