// base_driver: the Forbot base on CAN (see README.md for its interface).
#include <ros/ros.h>

#include "shoring_can_driver/ros/base_driver_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "base_driver");
  ros::NodeHandle nh, pnh("~");
  shoring_can_driver::ros_glue::bridgeLogging();
  std::unique_ptr<shoring_can_driver::BaseDriverNode> node;
  try {
    node = std::make_unique<shoring_can_driver::BaseDriverNode>(nh, pnh);
  } catch (const std::exception& e) {
    ROS_FATAL("base_driver: %s", e.what());
    return 1;
  }
  ros::AsyncSpinner spinner(2);
  spinner.start();
  ros::waitForShutdown();
  return 0;
}
