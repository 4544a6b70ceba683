// Setting up the arm planner: the robot from its URDF, the collision world of a scene (floor,
// exact block boxes, obstacles and point clouds in an octree), named configurations.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "shoring_arm/collision_world.h"
#include "shoring_arm/kinematics.h"

namespace shoring_arm {

struct Arm {
  std::shared_ptr<const RobotModel> model;
  std::shared_ptr<const ArmKinematics> kinematics;
  std::shared_ptr<const CollisionWorld> robot_world;  // the robot alone (ACM computed once)
};

// Parses the URDF and computes the allowed-collision matrix. Throws InputError.
Arm loadArm(const std::string& urdf_xml, double acceleration_rad_s2 = 1.5);

struct SceneDescription {
  std::vector<Box> blocks;                // exact boxes (the blocks of the abstract state)
  std::vector<Box> obstacles;             // octree cells (pole, obstacle boxes)
  std::vector<Eigen::Vector3d> points_m;  // point cloud cells (octree)
  double octree_resolution_m = 0.02;
  bool floor = true;                 // the floor z <= 0 as an exact box
  double block_clearance_m = 0.001;  // blocks shrink by this on every side
};

// The robot world plus the scene. Throws InputError on a malformed box.
CollisionWorld buildWorld(const Arm& arm, const SceneDescription& scene);

// Named arm configurations, e.g. "home" (the arm straight up) and "transport" (the block carried
// above the front of the base). They are defined once, under `named_configurations` in
// config/arm_planner.yaml.
using NamedConfigurations = std::map<std::string, JointValues>;

// Six finite joint positions within the model's limits; InputError naming `where` otherwise.
JointValues checkNamedConfiguration(const std::string& where, const std::vector<double>& q,
                                    const RobotModel& model);

// The `named_configurations` map of a YAML file (name: [six joint positions]). InputError
// naming the file, the line and the key when it is missing or malformed.
NamedConfigurations readNamedConfigurationsFile(const std::string& path, const RobotModel& model);

}  // namespace shoring_arm
