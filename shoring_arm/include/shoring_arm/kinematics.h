// Inverse kinematics of the LWA4P-type arm: a yaw joint, two pitch joints and a spherical
// (z-y-z) wrist. The link lengths are read from the robot model at zero configuration; every
// solution is checked against the model's forward kinematics (KDL), so a URDF of another
// structure yields no wrong answers (the constructor rejects it).
#pragma once

#include <memory>
#include <vector>

#include "shoring_arm/robot_model.h"

namespace shoring_arm {

struct ArmGeometry {
  Eigen::Isometry3d base_to_arm = Eigen::Isometry3d::Identity();        // arm foot in base_link
  double shoulder_height_m = 0.0;                                       // foot -> joint 2
  double upper_arm_m = 0.0;                                             // joint 2 -> joint 3
  double forearm_m = 0.0;                                               // joint 3 -> wrist centre
  Eigen::Vector3d wrist_to_tool_m = Eigen::Vector3d::Zero();            // in the tool frame
  Eigen::Matrix3d tool_rotation_at_zero = Eigen::Matrix3d::Identity();  // in the arm foot frame
};

class ArmKinematics {
 public:
  // Throws InputError when the arm is not of this structure (checked by round trips).
  explicit ArmKinematics(std::shared_ptr<const RobotModel> model);

  const ArmGeometry& geometry() const { return geometry_; }
  const RobotModel& model() const { return *model_; }

  Eigen::Isometry3d forward(const JointValues& q) const { return model_->toolPose(q); }

  // Every solution within the joint limits for the tool pose (base frame), the one nearest to
  // `seed` first (Euclidean distance in joint space). At most 8; empty when out of reach.
  std::vector<JointValues> inverse(const Eigen::Isometry3d& tool_pose,
                                   const JointValues& seed) const;

  // The solution nearest to `seed`, if any; false when there is none.
  bool nearest(const Eigen::Isometry3d& tool_pose, const JointValues& seed,
               JointValues& solution) const;

 private:
  std::shared_ptr<const RobotModel> model_;
  ArmGeometry geometry_;
};

}  // namespace shoring_arm
