// rosrun shoring_nav diff_drive_sim _world:=MAP.yaml: a kinematic differential-drive robot with
// a ray-cast laser for node tests (shoring_nav/ros/diff_drive_sim_node.h).
#include <ros/ros.h>

#include <exception>
#include <string>

#include "shoring_nav/map.h"
#include "shoring_nav/ros/diff_drive_sim_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "diff_drive_sim");
  ros::NodeHandle pnh("~");
  std::string world;
  if (!pnh.getParam("world", world)) {
    ROS_FATAL("diff_drive_sim: set ~world to a map_server YAML file");
    return 1;
  }
  try {
    shoring_nav::DiffDriveSimNode node(shoring_nav::loadMap(world), pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("diff_drive_sim: %s", e.what());
    return 1;
  }
  return 0;
}
