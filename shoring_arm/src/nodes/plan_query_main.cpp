// rosrun shoring_arm plan_query --help
#include <ros/package.h>

#include <iostream>

#include "shoring_arm/plan_query.h"

int main(int argc, char** argv) {
  const std::string description = ros::package::getPath("shoring_description");
  const std::string urdf = description.empty() ? "" : description + "/urdf/shoring_robot.urdf";
  const std::string arm = ros::package::getPath("shoring_arm");
  const std::string config = arm.empty() ? "" : arm + "/config/arm_planner.yaml";
  return shoring_arm::planQueryMain(std::vector<std::string>(argv + 1, argv + argc), urdf, config,
                                    std::cout, std::cerr);
}
