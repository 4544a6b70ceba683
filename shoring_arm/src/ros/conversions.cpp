#include "shoring_arm/ros/conversions.h"

#include <cmath>

namespace shoring_arm::ros_conversions {

bool isFinite(const geometry_msgs::Pose& pose) {
  for (double value : {pose.position.x, pose.position.y, pose.position.z, pose.orientation.x,
                       pose.orientation.y, pose.orientation.z, pose.orientation.w}) {
    if (!std::isfinite(value)) return false;
  }
  return true;
}

Eigen::Isometry3d toEigen(const geometry_msgs::Pose& pose) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  Eigen::Quaterniond q(pose.orientation.w, pose.orientation.x, pose.orientation.y,
                       pose.orientation.z);
  if (q.norm() < 1e-9) q = Eigen::Quaterniond::Identity();  // an unset orientation
  out.linear() = q.normalized().toRotationMatrix();
  return out;
}

Eigen::Isometry3d toEigen(const geometry_msgs::Transform& transform) {
  geometry_msgs::Pose pose;
  pose.position.x = transform.translation.x;
  pose.position.y = transform.translation.y;
  pose.position.z = transform.translation.z;
  pose.orientation = transform.rotation;
  return toEigen(pose);
}

geometry_msgs::Pose toPoseMsg(const Eigen::Isometry3d& pose) {
  geometry_msgs::Pose out;
  out.position.x = pose.translation().x();
  out.position.y = pose.translation().y();
  out.position.z = pose.translation().z();
  const Eigen::Quaterniond q(pose.linear());
  out.orientation.w = q.w();
  out.orientation.x = q.x();
  out.orientation.y = q.y();
  out.orientation.z = q.z();
  return out;
}

namespace {
void append(trajectory_msgs::JointTrajectory& out, const std::vector<TrajectoryPoint>& points,
            double offset_s, bool skip_first) {
  for (size_t k = skip_first ? 1 : 0; k < points.size(); ++k) {
    const TrajectoryPoint& point = points[k];
    trajectory_msgs::JointTrajectoryPoint msg;
    msg.positions.assign(point.positions.begin(), point.positions.end());
    msg.velocities.assign(point.velocities.begin(), point.velocities.end());
    msg.accelerations.assign(point.accelerations.begin(), point.accelerations.end());
    msg.time_from_start = ros::Duration(offset_s + point.time_s);
    out.points.push_back(msg);
  }
}
}  // namespace

trajectory_msgs::JointTrajectory toTrajectoryMsg(const std::vector<TrajectoryPoint>& points,
                                                 const std::array<std::string, kArmDof>& names) {
  trajectory_msgs::JointTrajectory out;
  out.joint_names.assign(names.begin(), names.end());
  append(out, points, 0.0, false);
  return out;
}

trajectory_msgs::JointTrajectory concatenate(const std::vector<PlannedSegment>& segments,
                                             const std::array<std::string, kArmDof>& names) {
  trajectory_msgs::JointTrajectory out;
  out.joint_names.assign(names.begin(), names.end());
  double offset_s = 0.0;
  for (const auto& segment : segments) {
    append(out, segment.trajectory, offset_s, !out.points.empty());
    if (!segment.trajectory.empty()) offset_s += segment.trajectory.back().time_s;
  }
  return out;
}

}  // namespace shoring_arm::ros_conversions
