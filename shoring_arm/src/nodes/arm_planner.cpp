// rosrun shoring_arm arm_planner: pick/place planning actions for the LWA4P.
#include <ros/ros.h>

#include "shoring_arm/ros/arm_planner_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "arm_planner");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  std::unique_ptr<shoring_arm::ArmPlannerNode> node;
  try {
    node = std::make_unique<shoring_arm::ArmPlannerNode>(nh, private_nh);
  } catch (const shoring_arm::InputError& error) {
    ROS_FATAL_STREAM("arm_planner: " << error.what());
    return 2;
  }
  // Two threads: the pick/place and move actions, the joint_states and tf callbacks.
  ros::AsyncSpinner spinner(2);
  spinner.start();
  ros::waitForShutdown();
  return 0;
}
