// rosrun shoring_nav localization: the particle filter on `scan`, publishing tf map -> odom,
// amcl_pose and particlecloud (shoring_nav/ros/localization_node.h).
#include <ros/ros.h>

#include <stdexcept>

#include "shoring_common/rosout_log.h"
#include "shoring_nav/ros/localization_node.h"
#include "shoring_nav/ros/ros_glue.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "localization");
  shoring_common::bridgeLogToRosout();
  // Held for the whole run: when the node's own handles go (a bad parameter), roscpp would
  // shut down, and its console with it, before the fatal line below is printed.
  ros::NodeHandle keep_ros_up;
  try {
    shoring_nav::LocalizationNode node;
    ros::spin();
  } catch (const std::invalid_argument& e) {
    ROS_FATAL("localization: bad parameter: %s", e.what());
    return 1;
  }
  return 0;
}
