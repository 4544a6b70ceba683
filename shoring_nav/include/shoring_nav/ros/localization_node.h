// The localization node: the particle filter (AMCL's models) on `scan`, odometry from tf
// (odom -> base_link), the map from `map`; initial pose from ~initial_pose_* or `initialpose`.
// Publishes tf map -> odom, amcl_pose and particlecloud.
#pragma once

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <string>

#include "shoring_nav/geometry.h"
#include "shoring_nav/particle_filter.h"

namespace shoring_nav {

class LocalizationNode {
 public:
  // Reads the private parameters; throws std::invalid_argument naming a bad one.
  LocalizationNode();

 private:
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onInitialPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg);
  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg);
  void publishEstimate(const ros::Time& stamp, const Pose2D& odom_pose);

  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster broadcaster_;
  std::string global_frame_, odom_frame_, base_frame_;
  double transform_tolerance_ = 0.1;
  ParticleFilterParams params_;
  Pose2D initial_;
  double initial_cov_[3] = {0.25, 0.25, 0.07};
  std::unique_ptr<ParticleFilter> filter_;
  geometry_msgs::TransformStamped map_to_odom_;
  bool have_transform_ = false;
  ros::Publisher pose_pub_, cloud_pub_;
  ros::Subscriber map_sub_, scan_sub_, initial_sub_;
};

}  // namespace shoring_nav
