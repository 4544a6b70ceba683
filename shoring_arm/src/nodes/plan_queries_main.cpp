// rosrun shoring_arm plan_queries --help
#include <ros/package.h>

#include <iostream>

#include "shoring_arm/plan_queries.h"

int main(int argc, char** argv) {
  const std::string description = ros::package::getPath("shoring_description");
  const std::string urdf = description.empty() ? "" : description + "/urdf/shoring_robot.urdf";
  return shoring_arm::planQueriesMain(std::vector<std::string>(argv + 1, argv + argc), urdf,
                                      std::cout, std::cerr);
}
