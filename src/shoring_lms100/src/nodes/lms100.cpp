// lms100: the SICK LMS100 on CoLa-A over TCP (see README.md for its interface).
#include <ros/ros.h>

#include <memory>

#include "shoring_common/rosout_log.h"
#include "shoring_lms100/ros/lms100_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "lms100");
  ros::NodeHandle nh, pnh("~");
  shoring_common::bridgeLogToRosout();
  std::unique_ptr<shoring_lms100::Lms100Node> node;
  try {
    node = std::make_unique<shoring_lms100::Lms100Node>(nh, pnh);
  } catch (const std::exception& e) {
    ROS_FATAL("lms100: %s", e.what());
    return 1;
  }
  ros::spin();
  return 0;
}
