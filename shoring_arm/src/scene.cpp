#include "shoring_arm/scene.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>

namespace shoring_arm {

Arm loadArm(const std::string& urdf_xml, double acceleration_rad_s2) {
  Arm arm;
  arm.model = RobotModel::fromUrdfString(urdf_xml, "base_link", "gripper_tcp", acceleration_rad_s2);
  arm.kinematics = std::make_shared<ArmKinematics>(arm.model);
  arm.robot_world = std::make_shared<CollisionWorld>(arm.model);
  return arm;
}

CollisionWorld buildWorld(const Arm& arm, const SceneDescription& scene) {
  CollisionWorld world = *arm.robot_world;
  if (scene.floor) {
    Box floor;
    floor.id = "floor";
    floor.size_m = Eigen::Vector3d(20.0, 20.0, 0.1);
    floor.pose.translation() = Eigen::Vector3d(0.0, 0.0, -0.05);
    world.addBox(floor);
  }
  for (const Box& block : scene.blocks) {
    Box cleared = block;
    cleared.size_m = (block.size_m.array() - 2.0 * scene.block_clearance_m).max(1e-4);
    if (!(block.size_m.minCoeff() > 0.0)) cleared.size_m = block.size_m;  // rejected by addBox
    world.addBox(cleared);
  }
  if (!scene.obstacles.empty() || !scene.points_m.empty()) {
    world.setOctree(makeOctree(scene.obstacles, scene.points_m, scene.octree_resolution_m));
  }
  return world;
}

JointValues checkNamedConfiguration(const std::string& where, const std::vector<double>& q,
                                    const RobotModel& model) {
  if (q.size() != kArmDof) {
    throw InputError(where + " needs six joint positions, got " + std::to_string(q.size()));
  }
  JointValues out;
  for (int i = 0; i < kArmDof; ++i) {
    if (!std::isfinite(q[i])) {
      throw InputError(where + "[" + std::to_string(i) + "] is not a finite number");
    }
    out[i] = q[i];
  }
  if (!model.withinLimits(out)) throw InputError(where + " is outside the joint limits");
  return out;
}

NamedConfigurations readNamedConfigurationsFile(const std::string& path, const RobotModel& model) {
  // A directory opens as a stream and fails only when read, with an exception of its own.
  std::error_code code;
  if (!std::filesystem::is_regular_file(path, code)) {
    throw InputError("cannot read named configurations from '" + path +
                     "': not a regular file (missing or a directory)");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const std::exception& error) {
    throw InputError("cannot read named configurations from '" + path + "': " + error.what());
  }
  const YAML::Node named = root.IsMap() ? root["named_configurations"] : YAML::Node();
  if (!named || !named.IsMap()) {
    throw InputError(path + ": no map 'named_configurations' (name: [six joint positions])");
  }
  NamedConfigurations out;
  for (const auto& entry : named) {
    if (!entry.first.IsScalar()) {
      throw InputError(path + ":" + std::to_string(entry.first.Mark().line + 1) +
                       ": named_configurations: a name must be a text");
    }
    const std::string name = entry.first.as<std::string>();
    const std::string where = path + ":" + std::to_string(entry.second.Mark().line + 1) +
                              ": named_configurations/" + name;
    if (!entry.second.IsSequence()) throw InputError(where + " is not a list of numbers");
    std::vector<double> q;
    for (const auto& value : entry.second) {
      try {
        q.push_back(value.as<double>());
      } catch (const YAML::Exception&) {
        throw InputError(where + ": '" + value.as<std::string>("?") + "' is not a number");
      }
    }
    out[name] = checkNamedConfiguration(where, q, model);
  }
  return out;
}

}  // namespace shoring_arm
