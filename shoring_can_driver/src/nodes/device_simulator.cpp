// device_simulator: simulated CANopen drives and WSG gripper on a bus (see README.md).
#include <ros/ros.h>

#include "shoring_can_driver/ros/device_simulator_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "device_simulator");
  ros::NodeHandle nh, pnh("~");
  shoring_can_driver::ros_glue::bridgeLogging();
  std::unique_ptr<shoring_can_driver::DeviceSimulatorNode> node;
  try {
    node = std::make_unique<shoring_can_driver::DeviceSimulatorNode>(nh, pnh);
  } catch (const std::exception& e) {
    ROS_FATAL("device_simulator: %s", e.what());
    return 1;
  }
  ros::spin();
  return 0;
}
