#include "shoring_arm/robot_model.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <urdf_parser/urdf_parser.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace shoring_arm {
namespace {

Eigen::Isometry3d toEigen(const KDL::Frame& frame) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    pose.translation()[r] = frame.p[r];
    for (int c = 0; c < 3; ++c) pose.linear()(r, c) = frame.M(r, c);
  }
  return pose;
}

Eigen::Isometry3d toEigen(const urdf::Pose& pose) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  out.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  return out;
}

std::shared_ptr<const fcl::CollisionGeometryd> toFcl(const urdf::Geometry& geometry,
                                                     const std::string& link) {
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(geometry);
      return std::make_shared<fcl::Boxd>(box.dim.x, box.dim.y, box.dim.z);
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
      return std::make_shared<fcl::Cylinderd>(cylinder.radius, cylinder.length);
    }
    case urdf::Geometry::SPHERE: {
      const auto& sphere = static_cast<const urdf::Sphere&>(geometry);
      return std::make_shared<fcl::Sphered>(sphere.radius);
    }
    default:
      throw InputError("link '" + link +
                       "' has a mesh collision geometry; only boxes, cylinders and spheres are "
                       "supported");
  }
}

// The KDL tree of a URDF model, as kdl_parser builds it (kdl_parser links roscpp; this core
// stays free of ROS): one segment per link below the root, its joint from the URDF joint to
// its parent (fixed, revolute/continuous about the axis, prismatic along it). Inertias are not
// needed here and stay zero.
KDL::Vector toKdl(const urdf::Vector3& v) { return KDL::Vector(v.x, v.y, v.z); }
KDL::Frame toKdl(const urdf::Pose& pose) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(pose.rotation.x, pose.rotation.y, pose.rotation.z, pose.rotation.w),
      toKdl(pose.position));
}

KDL::Joint toKdl(const urdf::Joint& joint) {
  const KDL::Frame origin = toKdl(joint.parent_to_joint_origin_transform);
  switch (joint.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      return KDL::Joint(joint.name, origin.p, origin.M * toKdl(joint.axis), KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC:
      return KDL::Joint(joint.name, origin.p, origin.M * toKdl(joint.axis), KDL::Joint::TransAxis);
    case urdf::Joint::FIXED:
      return KDL::Joint(joint.name, KDL::Joint::None);
    default:
      throw InputError("joint '" + joint.name +
                       "' is floating or planar; only fixed, revolute, continuous and prismatic "
                       "joints are supported");
  }
}

void addChildren(const urdf::Link& link, KDL::Tree& tree) {
  for (const auto& child : link.child_links) {
    const urdf::Joint& joint = *child->parent_joint;
    const KDL::Segment segment(child->name, toKdl(joint),
                               toKdl(joint.parent_to_joint_origin_transform));
    if (!tree.addSegment(segment, link.name)) {
      throw InputError("link '" + child->name + "' cannot join the kinematic tree");
    }
    addChildren(*child, tree);
  }
}

KDL::Tree treeOf(const urdf::ModelInterface& urdf) {
  const auto root = urdf.getRoot();
  if (!root) throw InputError("the URDF has no root link");
  KDL::Tree tree(root->name);
  addChildren(*root, tree);
  return tree;
}

}  // namespace

std::shared_ptr<const RobotModel> RobotModel::fromUrdfFile(const std::string& path,
                                                           const std::string& base_link,
                                                           const std::string& tip_link,
                                                           double acceleration_rad_s2) {
  std::error_code code;
  std::ifstream file(path);
  if (!file || !std::filesystem::is_regular_file(path, code)) {
    throw InputError("cannot read the URDF file '" + path + "' (missing or not a regular file)");
  }
  std::stringstream text;
  text << file.rdbuf();
  return fromUrdfString(text.str(), base_link, tip_link, acceleration_rad_s2);
}

std::shared_ptr<const RobotModel> RobotModel::fromUrdfString(const std::string& urdf_xml,
                                                             const std::string& base_link,
                                                             const std::string& tip_link,
                                                             double acceleration_rad_s2) {
  if (!(acceleration_rad_s2 > 0.0)) throw InputError("the joint acceleration limit must be > 0");
  const urdf::ModelInterfaceSharedPtr parsed =
      urdf_xml.empty() ? nullptr : urdf::parseURDF(urdf_xml);
  if (!parsed) {
    throw InputError("the robot description is not a valid URDF (urdfdom could not parse it)");
  }
  const urdf::ModelInterface& urdf = *parsed;
  std::shared_ptr<RobotModel> model(new RobotModel());
  model->tree_ = treeOf(urdf);
  const auto& segments = model->tree_.getSegments();
  if (segments.find(base_link) == segments.end()) {
    throw InputError("the URDF has no link '" + base_link + "' (the planning base)");
  }
  if (segments.find(tip_link) == segments.end()) {
    throw InputError("the URDF has no link '" + tip_link + "' (the tool frame)");
  }
  model->base_link_ = base_link;
  model->tip_link_ = tip_link;

  KDL::Chain chain;
  if (!model->tree_.getChain(base_link, tip_link, chain)) {
    throw InputError("no chain from '" + base_link + "' to '" + tip_link + "' in the URDF");
  }
  int arm_joint = 0;
  std::map<std::string, int> arm_joint_of;
  for (const auto& segment : chain.segments) {
    const KDL::Joint& joint = segment.getJoint();
    if (joint.getType() == KDL::Joint::None) continue;
    auto urdf_joint = urdf.getJoint(joint.getName());
    if (!urdf_joint || urdf_joint->type != urdf::Joint::REVOLUTE || !urdf_joint->limits) {
      throw InputError("joint '" + joint.getName() +
                       "' of the arm chain is not a revolute joint with limits");
    }
    if (arm_joint >= kArmDof) {
      throw InputError("the arm chain '" + base_link + "' -> '" + tip_link +
                       "' has more than six joints");
    }
    model->joint_names_[arm_joint] = joint.getName();
    JointLimit& limit = model->limits_[arm_joint];
    limit.lower_rad = urdf_joint->limits->lower;
    limit.upper_rad = urdf_joint->limits->upper;
    limit.velocity_rad_s = urdf_joint->limits->velocity;
    limit.acceleration_rad_s2 = acceleration_rad_s2;
    if (!(limit.upper_rad > limit.lower_rad) || !(limit.velocity_rad_s > 0.0)) {
      throw InputError("joint '" + joint.getName() + "' has empty limits or no velocity limit");
    }
    arm_joint_of[joint.getName()] = arm_joint++;
  }
  if (arm_joint != kArmDof) {
    throw InputError("the arm chain '" + base_link + "' -> '" + tip_link + "' has " +
                     std::to_string(arm_joint) + " joints, six are needed");
  }

  // Links below base_link in depth-first order: a parent always comes before its children.
  std::vector<std::pair<KDL::SegmentMap::const_iterator, int>> stack;
  stack.emplace_back(segments.find(base_link), -1);
  while (!stack.empty()) {
    auto [it, parent] = stack.back();
    stack.pop_back();
    const KDL::Segment& segment = it->second.segment;
    RobotLink link;
    link.name = it->first;
    link.parent = parent;
    const KDL::Joint& joint = segment.getJoint();
    if (parent >= 0) {
      auto arm = arm_joint_of.find(joint.getName());
      if (arm != arm_joint_of.end()) link.arm_joint = arm->second;
      if (joint.getType() != KDL::Joint::None && link.arm_joint < 0 &&
          joint.getName().find("finger") != std::string::npos) {
        auto urdf_joint = urdf.getJoint(joint.getName());
        if (urdf_joint && urdf_joint->type == urdf::Joint::PRISMATIC && urdf_joint->limits) {
          link.finger_sign = 1;
          model->max_opening_m_ = std::max(model->max_opening_m_, 2.0 * urdf_joint->limits->upper);
        }
      }
      link.moves_with_arm =
          link.arm_joint >= 0 || link.finger_sign != 0 || model->links_[parent].moves_with_arm;
    }
    auto urdf_link = urdf.getLink(link.name);
    if (urdf_link) {
      for (const auto& collision : urdf_link->collision_array) {
        if (!collision || !collision->geometry) continue;
        link.shapes.push_back({toFcl(*collision->geometry, link.name), toEigen(collision->origin)});
      }
    }
    const int index = static_cast<int>(model->links_.size());
    model->index_[link.name] = index;
    model->links_.push_back(std::move(link));
    JointModel joint_model;
    joint_model.type = joint.getType();
    joint_model.origin =
        Eigen::Vector3d(joint.JointOrigin().x(), joint.JointOrigin().y(), joint.JointOrigin().z());
    joint_model.axis =
        Eigen::Vector3d(joint.JointAxis().x(), joint.JointAxis().y(), joint.JointAxis().z());
    joint_model.tip = toEigen(segment.getFrameToTip());
    if (joint_model.type != KDL::Joint::None && joint_model.type != KDL::Joint::RotAxis &&
        joint_model.type != KDL::Joint::TransAxis) {
      throw InputError("joint '" + joint.getName() +
                       "' is of a type the kinematic tree does not make");
    }
    model->joints_.push_back(joint_model);
    for (const auto& child : it->second.children) stack.emplace_back(child, index);
  }
  model->tip_ = model->index_.at(tip_link);
  return model;
}

Eigen::Isometry3d RobotModel::JointModel::pose(double q) const {
  // KDL: Segment::pose(q) = Joint::pose(q) * f_tip, with a rotation about the axis through the
  // joint origin, or a translation along it.
  Eigen::Isometry3d joint_pose = Eigen::Isometry3d::Identity();
  if (type == KDL::Joint::RotAxis) {
    joint_pose.linear() = Eigen::AngleAxisd(scale * q + offset, axis).toRotationMatrix();
    joint_pose.translation() = origin - joint_pose.linear() * origin;
  } else if (type == KDL::Joint::TransAxis) {
    joint_pose.translation() = axis * (scale * q + offset);
  }
  return joint_pose * tip;
}

int RobotModel::linkIndex(const std::string& name) const {
  auto it = index_.find(name);
  return it == index_.end() ? -1 : it->second;
}

bool RobotModel::withinLimits(const JointValues& q, double tolerance_rad) const {
  for (int i = 0; i < kArmDof; ++i) {
    if (!std::isfinite(q[i]) || q[i] < limits_[i].lower_rad - tolerance_rad ||
        q[i] > limits_[i].upper_rad + tolerance_rad) {
      return false;
    }
  }
  return true;
}

void RobotModel::linkPoses(const JointValues& q, double gripper_opening_m,
                           std::vector<Eigen::Isometry3d>& poses) const {
  poses.resize(links_.size());
  for (size_t i = 0; i < links_.size(); ++i) {
    const RobotLink& link = links_[i];
    if (link.parent < 0) {
      poses[i] = Eigen::Isometry3d::Identity();
      continue;
    }
    double value = 0.0;
    if (link.arm_joint >= 0) value = q[link.arm_joint];
    if (link.finger_sign != 0) value = 0.5 * gripper_opening_m;
    poses[i] = poses[link.parent] * joints_[i].pose(value);
  }
}

Eigen::Isometry3d RobotModel::linkPose(const JointValues& q, int link) const {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int i = link; i >= 0 && links_[i].parent >= 0; i = links_[i].parent) {
    const double value = links_[i].arm_joint >= 0 ? q[links_[i].arm_joint] : 0.0;
    pose = joints_[i].pose(value) * pose;
  }
  return pose;
}

Eigen::Isometry3d RobotModel::toolPose(const JointValues& q) const { return linkPose(q, tip_); }

}  // namespace shoring_arm
