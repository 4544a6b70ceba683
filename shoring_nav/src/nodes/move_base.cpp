// rosrun shoring_nav move_base: the MoveBase action, ~make_plan, ~clear_costmaps and
// move_base_simple/goal over the library's navigator (shoring_nav/ros/move_base_node.h).
#include <ros/ros.h>

#include <stdexcept>

#include "shoring_common/rosout_log.h"
#include "shoring_nav/ros/move_base_node.h"
#include "shoring_nav/ros/ros_glue.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "move_base");
  shoring_common::bridgeLogToRosout();
  // Held for the whole run: when the node's own handles go (a bad parameter), roscpp would
  // shut down, and its console with it, before the fatal line below is printed.
  ros::NodeHandle keep_ros_up;
  try {
    shoring_nav::MoveBaseNode node;
    ros::spin();
  } catch (const std::invalid_argument& e) {
    ROS_FATAL("move_base: bad parameter: %s", e.what());
    return 1;
  }
  return 0;
}
