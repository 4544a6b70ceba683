// Conversions between ROS messages and the library's types (used by the node only).
#pragma once

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <vector>

#include "shoring_arm/pick_place.h"

namespace shoring_arm::ros_conversions {

// True when every number of the pose is finite.
bool isFinite(const geometry_msgs::Pose& pose);
Eigen::Isometry3d toEigen(const geometry_msgs::Pose& pose);
Eigen::Isometry3d toEigen(const geometry_msgs::Transform& transform);
geometry_msgs::Pose toPoseMsg(const Eigen::Isometry3d& pose);

trajectory_msgs::JointTrajectory toTrajectoryMsg(const std::vector<TrajectoryPoint>& points,
                                                 const std::array<std::string, kArmDof>& names);
// Concatenates the segments' trajectories into one (times add up).
trajectory_msgs::JointTrajectory concatenate(const std::vector<PlannedSegment>& segments,
                                             const std::array<std::string, kArmDof>& names);

}  // namespace shoring_arm::ros_conversions
