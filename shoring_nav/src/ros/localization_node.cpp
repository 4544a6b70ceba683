#include "shoring_nav/ros/localization_node.h"

#include <geometry_msgs/PoseArray.h>
#include <tf2/LinearMath/Transform.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "shoring_common/ros_param.h"
#include "shoring_nav/ros/ros_glue.h"

namespace shoring_nav {

namespace {
using shoring_common::integerParam;
using shoring_common::numberParam;

// A frame name or mode: a text, and not an empty one.
std::string text(const ros::NodeHandle& pnh, const std::string& name, const std::string& fallback) {
  const std::string value = shoring_common::typedParam(pnh, name, fallback);
  if (value.empty())
    throw std::invalid_argument(pnh.resolveName(name) + " must be a non-empty text");
  return value;
}
}  // namespace

LocalizationNode::LocalizationNode() : pnh_("~"), tf_listener_(tf_buffer_) {
  global_frame_ = text(pnh_, "global_frame_id", "map");
  odom_frame_ = text(pnh_, "odom_frame_id", "odom");
  base_frame_ = text(pnh_, "base_frame_id", "base_link");
  transform_tolerance_ = numberParam(pnh_, "transform_tolerance", 0.1, 0.0, 100.0);
  // The particle filter's ranges (checkParticleFilterParams), so that the error names the
  // parameter as set; that check still refuses the open bounds and min_particles >
  // max_particles.
  ParticleFilterParams& p = params_;
  p.min_particles = integerParam(pnh_, "min_particles", p.min_particles, 1, kMaxParticles);
  p.max_particles = integerParam(pnh_, "max_particles", p.max_particles, 1, kMaxParticles);
  p.kld_err = numberParam(pnh_, "kld_err", p.kld_err, 0.0, 1.0);
  p.kld_z = numberParam(pnh_, "kld_z", p.kld_z, 0.0, 1.0);
  p.update_min_d = numberParam(pnh_, "update_min_d", p.update_min_d, 0.0, 100.0);
  p.update_min_a = numberParam(pnh_, "update_min_a", p.update_min_a, 0.0, 2 * M_PI);
  p.resample_interval = integerParam(pnh_, "resample_interval", p.resample_interval, 1, 1000);
  p.odom_alpha1 = numberParam(pnh_, "odom_alpha1", p.odom_alpha1, 0.0, 10.0);
  p.odom_alpha2 = numberParam(pnh_, "odom_alpha2", p.odom_alpha2, 0.0, 10.0);
  p.odom_alpha3 = numberParam(pnh_, "odom_alpha3", p.odom_alpha3, 0.0, 10.0);
  p.odom_alpha4 = numberParam(pnh_, "odom_alpha4", p.odom_alpha4, 0.0, 10.0);
  p.laser_z_hit = numberParam(pnh_, "laser_z_hit", p.laser_z_hit, 0.0, 1.0);
  p.laser_z_rand = numberParam(pnh_, "laser_z_rand", p.laser_z_rand, 0.0, 1.0);
  p.laser_sigma_hit = numberParam(pnh_, "laser_sigma_hit", p.laser_sigma_hit, 0.0, 10.0);
  p.laser_likelihood_max_dist =
      numberParam(pnh_, "laser_likelihood_max_dist", p.laser_likelihood_max_dist, 0.0, 100.0);
  p.laser_max_beams = integerParam(pnh_, "laser_max_beams", p.laser_max_beams, 1, 100000);
  const std::string resampling = text(pnh_, "resampling", "kld");
  if (resampling != "kld" && resampling != "fixed") {
    throw std::invalid_argument("~resampling must be 'kld' or 'fixed', not '" + resampling + "'");
  }
  params_.adaptive = resampling == "kld";
  checkParticleFilterParams(params_);  // at start-up, not when the map arrives
  initial_.x = numberParam(pnh_, "initial_pose_x", 0.0, -1e6, 1e6);
  initial_.y = numberParam(pnh_, "initial_pose_y", 0.0, -1e6, 1e6);
  initial_.yaw = numberParam(pnh_, "initial_pose_a", 0.0, -1e6, 1e6);
  initial_cov_[0] = numberParam(pnh_, "initial_cov_xx", 0.25, 0.0, 1e6);
  initial_cov_[1] = numberParam(pnh_, "initial_cov_yy", 0.25, 0.0, 1e6);
  initial_cov_[2] = numberParam(pnh_, "initial_cov_aa", std::pow(M_PI / 12, 2), 0.0, 1e6);
  pose_pub_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("amcl_pose", 2, true);
  cloud_pub_ = nh_.advertise<geometry_msgs::PoseArray>("particlecloud", 2, true);
  map_sub_ = nh_.subscribe("map", 1, &LocalizationNode::onMap, this);
  scan_sub_ = nh_.subscribe("scan", 5, &LocalizationNode::onScan, this);
  initial_sub_ = nh_.subscribe("initialpose", 2, &LocalizationNode::onInitialPose, this);
}

void LocalizationNode::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  const OccupancyMap map = fromGridMsg(*msg);
  try {
    checkMap(map);  // a grid whose size, resolution or origin is wrong would be read past its end
  } catch (const std::invalid_argument& e) {
    ROS_ERROR("localization: map ignored: %s", e.what());
    return;
  }
  filter_ = std::make_unique<ParticleFilter>(map, params_);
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
  const Pose2D pose = toPose2D(msg->pose.pose);
  const double cov[3] = {msg->pose.covariance[0], msg->pose.covariance[7],
                         msg->pose.covariance[35]};
  // NaN or negative numbers would spread the particles to NaN: refused, the filter untouched.
  if (!(std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.yaw) &&
        cov[0] >= 0.0 && cov[1] >= 0.0 && cov[2] >= 0.0 &&
        std::isfinite(cov[0] + cov[1] + cov[2]))) {
    ROS_ERROR(
        "localization: initialpose ignored: pose (%g, %g, %g) or variances (%g, %g, %g) "
        "not finite or negative",
        pose.x, pose.y, pose.yaw, cov[0], cov[1], cov[2]);
    return;
  }
  initial_ = pose;
  std::copy(cov, cov + 3, initial_cov_);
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
