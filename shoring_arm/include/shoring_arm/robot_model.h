// The robot from its URDF: the KDL tree, the six arm joints with their limits, the collision
// primitives of every link, and forward kinematics of all links.
#pragma once

#include <fcl/geometry/collision_geometry.h>

#include <kdl/tree.hpp>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "shoring_arm/types.h"

namespace shoring_arm {

struct JointLimit {
  double lower_rad = 0.0;
  double upper_rad = 0.0;
  double velocity_rad_s = 0.0;
  double acceleration_rad_s2 = 0.0;  // not in a URDF: set by the caller (default 1.5 rad/s^2)
};

struct CollisionShape {
  std::shared_ptr<const fcl::CollisionGeometryd> geometry;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // in the link frame
};

struct RobotLink {
  std::string name;
  int parent = -1;              // index into links(), -1 for the root
  int arm_joint = -1;           // 0..5 when the joint to the parent is an arm joint
  int finger_sign = 0;          // +1/-1 for the gripper's finger joints (half the opening each)
  bool moves_with_arm = false;  // the link's pose depends on an arm joint (or a finger)
  std::vector<CollisionShape> shapes;
};

class RobotModel {
 public:
  // Parses the URDF. The arm is the chain base_link -> tip_link with exactly six revolute
  // joints; finger joints are prismatic children named *finger*. Throws InputError naming
  // the problem (unparsable XML, missing link, wrong joint count, unsupported geometry).
  static std::shared_ptr<const RobotModel> fromUrdfString(
      const std::string& urdf_xml, const std::string& base_link = "base_link",
      const std::string& tip_link = "gripper_tcp", double acceleration_rad_s2 = 1.5);
  static std::shared_ptr<const RobotModel> fromUrdfFile(const std::string& path,
                                                        const std::string& base_link = "base_link",
                                                        const std::string& tip_link = "gripper_tcp",
                                                        double acceleration_rad_s2 = 1.5);

  const std::vector<RobotLink>& links() const { return links_; }
  int linkIndex(const std::string& name) const;  // -1 when unknown
  int tipIndex() const { return tip_; }
  const std::array<std::string, kArmDof>& jointNames() const { return joint_names_; }
  const std::array<JointLimit, kArmDof>& limits() const { return limits_; }
  const std::string& baseLink() const { return base_link_; }
  const std::string& tipLink() const { return tip_link_; }
  // Largest opening of the gripper (distance between the finger faces), metres.
  double maxGripperOpeningM() const { return max_opening_m_; }

  bool withinLimits(const JointValues& q, double tolerance_rad = 1e-9) const;

  // Poses of all links in the base frame (index as links()); the fingers stand at
  // gripper_opening_m (distance between the finger faces).
  void linkPoses(const JointValues& q, double gripper_opening_m,
                 std::vector<Eigen::Isometry3d>& poses) const;
  // Pose of the tip link (gripper_tcp) in the base frame.
  Eigen::Isometry3d toolPose(const JointValues& q) const;
  Eigen::Isometry3d linkPose(const JointValues& q, int link) const;

 private:
  RobotModel() = default;
  KDL::Tree tree_;
  std::vector<RobotLink> links_;
  // The joint of link i to its parent, taken from the KDL segment. Evaluated here rather than
  // with KDL::Segment::pose(), whose joint caches its last pose in mutable members and so is
  // not safe to call from several threads.
  struct JointModel {
    KDL::Joint::JointType type = KDL::Joint::None;
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    double scale = 1.0, offset = 0.0;
    Eigen::Isometry3d tip = Eigen::Isometry3d::Identity();  // joint frame -> link frame
    Eigen::Isometry3d pose(double q) const;
  };
  std::vector<JointModel> joints_;
  std::map<std::string, int> index_;
  std::array<std::string, kArmDof> joint_names_;
  std::array<JointLimit, kArmDof> limits_;
  std::string base_link_, tip_link_;
  int tip_ = -1;
  double max_opening_m_ = 0.0;
};

}  // namespace shoring_arm
