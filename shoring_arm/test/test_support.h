// Shared set-up of the library tests: the robot of shoring_description, loaded once.
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "shoring_arm/pick_place.h"
#include "shoring_arm/scene.h"

namespace shoring_arm::test {

inline std::string robotUrdf() {
  std::ifstream file(SHORING_URDF);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

inline const Arm& robot() {
  static const Arm arm = loadArm(robotUrdf());
  return arm;
}

inline Eigen::Isometry3d at(double x, double y, double z, double yaw = 0.0) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(x, y, z);
  pose.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return pose;
}

// A RoboCup Rescue block (0.10 x 0.60 x 0.10 m) with its centre at (x, y, z), turned by yaw.
inline Box block(const std::string& id, double x, double y, double z, double yaw = 0.0) {
  Box box;
  box.id = id;
  box.pose = at(x, y, z, yaw);
  box.size_m = Eigen::Vector3d(0.10, 0.60, 0.10);
  return box;
}

inline Box box(const std::string& id, const Eigen::Vector3d& centre, const Eigen::Vector3d& size) {
  Box out;
  out.id = id;
  out.pose.translation() = centre;
  out.size_m = size;
  return out;
}

// The named configurations where they are defined: config/arm_planner.yaml.
inline const NamedConfigurations& named() {
  static const NamedConfigurations configurations =
      readNamedConfigurationsFile(SHORING_ARM_CONFIG, *robot().model);
  return configurations;
}
inline JointValues home() { return named().at("home"); }
inline JointValues transport() { return named().at("transport"); }

}  // namespace shoring_arm::test
