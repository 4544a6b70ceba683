#include "shoring_nav/ros/localization_node.h"

#include <geometry_msgs/PoseArray.h>
#include <tf2/LinearMath/Transform.h>

#include <cmath>
#include <vector>

#include "shoring_nav/ros/ros_glue.h"

namespace shoring_nav {

LocalizationNode::LocalizationNode() : pnh_("~"), tf_listener_(tf_buffer_) {
  pnh_.param<std::string>("global_frame_id", global_frame_, "map");
  pnh_.param<std::string>("odom_frame_id", odom_frame_, "odom");
  pnh_.param<std::string>("base_frame_id", base_frame_, "base_link");
  pnh_.param("transform_tolerance", transform_tolerance_, 0.1);
  pnh_.param("min_particles", params_.min_particles, params_.min_particles);
  pnh_.param("max_particles", params_.max_particles, params_.max_particles);
  pnh_.param("kld_err", params_.kld_err, params_.kld_err);
  pnh_.param("kld_z", params_.kld_z, params_.kld_z);
  pnh_.param("update_min_d", params_.update_min_d, params_.update_min_d);
  pnh_.param("update_min_a", params_.update_min_a, params_.update_min_a);
  pnh_.param("resample_interval", params_.resample_interval, params_.resample_interval);
  pnh_.param("odom_alpha1", params_.odom_alpha1, params_.odom_alpha1);
  pnh_.param("odom_alpha2", params_.odom_alpha2, params_.odom_alpha2);
  pnh_.param("odom_alpha3", params_.odom_alpha3, params_.odom_alpha3);
  pnh_.param("odom_alpha4", params_.odom_alpha4, params_.odom_alpha4);
  pnh_.param("laser_z_hit", params_.laser_z_hit, params_.laser_z_hit);
  pnh_.param("laser_z_rand", params_.laser_z_rand, params_.laser_z_rand);
  pnh_.param("laser_sigma_hit", params_.laser_sigma_hit, params_.laser_sigma_hit);
  pnh_.param("laser_likelihood_max_dist", params_.laser_likelihood_max_dist,
             params_.laser_likelihood_max_dist);
  pnh_.param("laser_max_beams", params_.laser_max_beams, params_.laser_max_beams);
  std::string resampling;
  pnh_.param<std::string>("resampling", resampling, "kld");
  if (resampling != "kld" && resampling != "fixed") {
    throw std::invalid_argument("~resampling must be 'kld' or 'fixed', not '" + resampling + "'");
  }
  params_.adaptive = resampling == "kld";
  pnh_.param("initial_pose_x", initial_.x, 0.0);
  pnh_.param("initial_pose_y", initial_.y, 0.0);
  pnh_.param("initial_pose_a", initial_.yaw, 0.0);
  pnh_.param("initial_cov_xx", initial_cov_[0], 0.25);
  pnh_.param("initial_cov_yy", initial_cov_[1], 0.25);
  pnh_.param("initial_cov_aa", initial_cov_[2], std::pow(M_PI / 12, 2));
  pose_pub_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("amcl_pose", 2, true);
  cloud_pub_ = nh_.advertise<geometry_msgs::PoseArray>("particlecloud", 2, true);
  map_sub_ = nh_.subscribe("map", 1, &LocalizationNode::onMap, this);
  scan_sub_ = nh_.subscribe("scan", 5, &LocalizationNode::onScan, this);
  initial_sub_ = nh_.subscribe("initialpose", 2, &LocalizationNode::onInitialPose, this);
}

void LocalizationNode::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  filter_ = std::make_unique<ParticleFilter>(fromGridMsg(*msg), params_);
  filter_->initialize(initial_, std::sqrt(initial_cov_[0]), std::sqrt(initial_cov_[1]),
                      std::sqrt(initial_cov_[2]));
  ROS_INFO("localization: map received; %zu particles around (%.2f, %.2f, %.2f)",
           filter_->particles().size(), initial_.x, initial_.y, initial_.yaw);
}

void LocalizationNode::onInitialPose(
    const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) {
  if (!msg->header.frame_id.empty() && msg->header.frame_id != global_frame_) {
    ROS_WARN("localization: initialpose in frame %s ignored, expected %s",
             msg->header.frame_id.c_str(), global_frame_.c_str());
    return;
  }
  initial_ = toPose2D(msg->pose.pose);
  initial_cov_[0] = msg->pose.covariance[0];
  initial_cov_[1] = msg->pose.covariance[7];
  initial_cov_[2] = msg->pose.covariance[35];
  if (filter_) {
    filter_->initialize(initial_, std::sqrt(initial_cov_[0]), std::sqrt(initial_cov_[1]),
                        std::sqrt(initial_cov_[2]));
  }
  ROS_INFO("localization: initial pose (%.2f, %.2f, %.2f)", initial_.x, initial_.y, initial_.yaw);
}

void LocalizationNode::onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
  if (!filter_) return;
  Pose2D odom_pose, laser_in_base;
  try {
    odom_pose = toPose2D(
        tf_buffer_.lookupTransform(odom_frame_, base_frame_, msg->header.stamp, ros::Duration(0.1))
            .transform);
    laser_in_base = toPose2D(
        tf_buffer_.lookupTransform(base_frame_, msg->header.frame_id, ros::Time(0)).transform);
  } catch (const tf2::TransformException& e) {
    ROS_WARN_THROTTLE(2.0, "localization: scan dropped: %s", e.what());
    return;
  }
  LaserScan scan;
  scan.sensor_pose = laser_in_base;
  scan.angle_min_rad = msg->angle_min;
  scan.angle_increment_rad = msg->angle_increment;
  scan.range_min_m = msg->range_min;
  scan.range_max_m = msg->range_max;
  scan.ranges_m = msg->ranges;
  if (filter_->update(odom_pose, scan)) {
    publishEstimate(msg->header.stamp, odom_pose);
  }
  if (have_transform_) {
    map_to_odom_.header.stamp = msg->header.stamp + ros::Duration(transform_tolerance_);
    broadcaster_.sendTransform(map_to_odom_);
  }
}

void LocalizationNode::publishEstimate(const ros::Time& stamp, const Pose2D& odom_pose) {
  const Pose2D est = filter_->estimate();
  const std::vector<double> cov = filter_->covariance();
  geometry_msgs::PoseWithCovarianceStamped pose;
  pose.header.stamp = stamp;
  pose.header.frame_id = global_frame_;
  pose.pose.pose = toPoseMsg(est);
  const int index[3] = {0, 1, 5};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) pose.pose.covariance[index[i] * 6 + index[j]] = cov[i * 3 + j];
  pose_pub_.publish(pose);
  geometry_msgs::PoseArray cloud;
  cloud.header = pose.header;
  for (const Particle& p : filter_->particles()) cloud.poses.push_back(toPoseMsg(p.pose));
  cloud_pub_.publish(cloud);
  // map -> odom = (map -> base) * (odom -> base)^-1
  tf2::Transform map_base, odom_base;
  map_base.setOrigin({est.x, est.y, 0.0});
  map_base.setRotation(tf2::Quaternion({0, 0, 1}, est.yaw));
  odom_base.setOrigin({odom_pose.x, odom_pose.y, 0.0});
  odom_base.setRotation(tf2::Quaternion({0, 0, 1}, odom_pose.yaw));
  const tf2::Transform map_odom = map_base * odom_base.inverse();
  map_to_odom_.header.frame_id = global_frame_;
  map_to_odom_.child_frame_id = odom_frame_;
  map_to_odom_.transform.translation.x = map_odom.getOrigin().x();
  map_to_odom_.transform.translation.y = map_odom.getOrigin().y();
  map_to_odom_.transform.translation.z = 0.0;
  const tf2::Quaternion q = map_odom.getRotation();
  map_to_odom_.transform.rotation.x = q.x();
  map_to_odom_.transform.rotation.y = q.y();
  map_to_odom_.transform.rotation.z = q.z();
  map_to_odom_.transform.rotation.w = q.w();
  have_transform_ = true;
}

}  // namespace shoring_nav
