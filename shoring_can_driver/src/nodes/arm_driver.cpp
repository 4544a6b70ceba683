// arm_driver: CANopen driver of the LWA4P arm (see README.md for its interface).
#include <ros/ros.h>

#include "shoring_can_driver/ros/arm_driver_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "arm_driver");
  ros::NodeHandle nh, pnh("~");
  shoring_can_driver::ros_glue::bridgeLogging();
  std::unique_ptr<shoring_can_driver::ArmDriverNode> node;
  try {
    node = std::make_unique<shoring_can_driver::ArmDriverNode>(nh, pnh);
  } catch (const std::exception& e) {
    ROS_FATAL("arm_driver: %s", e.what());
    return 1;
  }
  ros::AsyncSpinner spinner(2);  // services block on the bus while the timers keep running
  spinner.start();
  ros::waitForShutdown();
  return 0;
}
