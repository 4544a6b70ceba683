// Reading the node's parameters, checked: every number finite and in range, every error naming
// the parameter (used by the node only).
#pragma once

#include <ros/ros.h>

#include <set>
#include <string>
#include <vector>

#include "shoring_arm/scene.h"

namespace shoring_arm::ros_parameters {

// The URDF: the global robot_description, else the file ~urdf_path (default
// shoring_description's). InputError when neither is there.
std::string robotDescription(ros::NodeHandle& nh, ros::NodeHandle& private_nh);

// ~name (fallback when unset): a finite number within [low, high]; InputError naming it.
double number(const ros::NodeHandle& nh, const std::string& name, double fallback, double low,
              double high);

// ~name (fallback when unset): a non-empty string; InputError naming it.
std::string text(const ros::NodeHandle& nh, const std::string& name, const std::string& fallback);

// The private parameters under `nh` whose first name is not in `known` (a typo such as
// ~planning_timeout would otherwise be ignored without a word), as "~name".
std::vector<std::string> unknownParameters(const ros::NodeHandle& nh,
                                           const std::set<std::string>& known);

// ~named_configurations: a dict name -> six joint positions, checked against the model. Without
// it, the package's config/arm_planner.yaml (where they are defined), also put on the
// parameter server for the other nodes that read them.
NamedConfigurations namedConfigurations(ros::NodeHandle& nh, const RobotModel& model);

}  // namespace shoring_arm::ros_parameters
