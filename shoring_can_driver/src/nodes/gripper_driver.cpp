// gripper_driver: WSG gripper on CAN (see README.md for its interface).
#include <ros/ros.h>

#include "shoring_can_driver/ros/gripper_driver_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "gripper_driver");
  ros::NodeHandle nh, pnh("~");
  shoring_can_driver::ros_glue::bridgeLogging();
  std::unique_ptr<shoring_can_driver::GripperDriverNode> node;
  try {
    node = std::make_unique<shoring_can_driver::GripperDriverNode>(nh, pnh);
  } catch (const std::exception& e) {
    ROS_FATAL("gripper_driver: %s", e.what());
    return 1;
  }
  ros::AsyncSpinner spinner(2);  // a gripper motion blocks its service; the timer keeps going
  spinner.start();
  ros::waitForShutdown();
  return 0;
}
