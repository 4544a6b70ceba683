#include "shoring_arm/scene.h"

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

std::map<std::string, JointValues> defaultNamedConfigurations() {
  return {
      {"home", {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}},
      {"transport", {0.0, -0.3, 2.0, 0.0, 1.44, 0.0}},
  };
}

}  // namespace shoring_arm
