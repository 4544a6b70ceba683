#include "shoring_can_driver/ros/base_driver_node.h"

#include <nav_msgs/Odometry.h>
#include <ros/package.h>
#include <sensor_msgs/JointState.h>

#include <cmath>

#include "shoring_common/ros_param.h"

namespace shoring_can_driver {

BaseDriverNode::BaseDriverNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh) {
  config_ = ros_glue::busConfigParameter(pnh_, "forbot_bus.yaml");
  ros_glue::applyBusOverrides(pnh_, config_);
  const std::string left =
      shoring_common::typedParam<std::string>(pnh_, "left_drive", "left_wheels");
  const std::string right =
      shoring_common::typedParam<std::string>(pnh_, "right_drive", "right_wheels");
  for (const auto& [param, name] :
       {std::pair{"left_drive", left}, std::pair{"right_drive", right}}) {
    if (!config_.find(name)) {
      throw CanError(pnh_.resolveName(param) + ": the bus configuration has no drive '" + name +
                     "'");
    }
  }
  // The URDF's six wheels: the three of a side turn with that side's drive.
  left_wheel_joints_ = shoring_common::typedParam<std::vector<std::string>>(
      pnh_, "left_wheel_joints",
      {"wheel_front_left_joint", "wheel_middle_left_joint", "wheel_rear_left_joint"});
  right_wheel_joints_ = shoring_common::typedParam<std::vector<std::string>>(
      pnh_, "right_wheel_joints",
      {"wheel_front_right_joint", "wheel_middle_right_joint", "wheel_rear_right_joint"});
  // Limits are a safety matter: never wider than the URDF's (the set-points are clamped to them).
  ros_glue::checkUrdfLimits(nh_, pnh_, config_,
                            {{left, left_wheel_joints_}, {right, right_wheel_joints_}});
  DiffDriveGeometry geometry;
  geometry.wheel_radius_m =
      shoring_common::numberParam(pnh_, "wheel_radius_m", geometry.wheel_radius_m, 0.01, 2.0);
  geometry.track_width_m =
      shoring_common::numberParam(pnh_, "track_width_m", geometry.track_width_m, 0.05, 10.0);
  const double drive_max_rad_s =
      std::min(config_.find(left)->max_velocity_rad_s, config_.find(right)->max_velocity_rad_s);
  geometry.max_wheel_speed_rad_s = shoring_common::numberParam(
      pnh_, "max_wheel_speed_rad_s", drive_max_rad_s, 1e-3, drive_max_rad_s);
  const double cmd_timeout_s = shoring_common::numberParam(pnh_, "cmd_timeout_s", 0.5, 0.01, 60.0);
  const double publish_rate_hz =
      shoring_common::numberParam(pnh_, "publish_rate_hz", 50.0, 0.1, 1000.0);
  odom_frame_ = shoring_common::typedParam<std::string>(pnh_, "odom_frame", "odom");
  base_frame_ = shoring_common::typedParam<std::string>(pnh_, "base_frame", "base_link");
  publish_tf_ = shoring_common::typedParam<bool>(pnh_, "publish_tf", true);
  const shoring_common::BusUri bus = ros_glue::busParameter(pnh_, "virtual:base");
  if (shoring_common::typedParam<bool>(pnh_, "simulate", false)) {
    if (!bus.isVirtual())
      throw CanError("~simulate needs a virtual bus, ~bus is '" + bus.str() + "'");
    sims_ = std::make_unique<SimulatedChain>(VirtualBus::get(bus.name), config_, 1.0);
    sims_->powerOn();
    sim_services_ = std::make_unique<ros_glue::SimulationServices>(pnh_, *sims_, config_);
  }
  transport_ = ros_glue::openBus(pnh_, bus);
  master_ = std::make_unique<CanopenMaster>(*transport_);
  chain_ = std::make_unique<DriveChain>(*master_, config_);
  base_ = std::make_unique<BaseController>(
      *chain_, geometry, left, right, std::chrono::milliseconds(int64_t(1000 * cmd_timeout_s)));
  master_->start();
  if (!transport_->canTransmit()) {
    chain_->listen();
  } else if (shoring_common::typedParam<bool>(pnh_, "auto_init", true)) {
    boot_ = std::make_unique<ros_glue::BootRetry>(nh_, pnh_, *chain_, "base_driver");
  }
  services_ = std::make_unique<ros_glue::ChainServices>(pnh_, *chain_);
  left_index_ = chain_->indexOf(left);  // checked by BaseController
  right_index_ = chain_->indexOf(right);
  odom_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
  joint_states_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  diagnostics_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  cmd_vel_ = nh_.subscribe("cmd_vel", 10, &BaseDriverNode::onCmdVel, this);
  publish_timer_ =
      nh_.createTimer(ros::Duration(1.0 / publish_rate_hz), &BaseDriverNode::publish, this);
  diagnostics_timer_ =
      nh_.createTimer(ros::Duration(1.0), &BaseDriverNode::publishDiagnostics, this);
}

BaseDriverNode::~BaseDriverNode() {
  publish_timer_.stop();
  if (master_) master_->stop();
}

void BaseDriverNode::onCmdVel(const geometry_msgs::Twist& twist) {
  if (chain_->state() != ChainState::kReady) {
    ROS_WARN_THROTTLE(2.0, "base_driver: cmd_vel ignored, the base is %s",
                      chainStateName(chain_->state()));
    return;
  }
  base_->command(twist.linear.x, twist.angular.z);
}

void BaseDriverNode::publish(const ros::TimerEvent&) {
  base_->updateOdometry();
  const Pose2D pose = base_->pose();
  const ros::Time now = ros::Time::now();
  nav_msgs::Odometry odom;
  odom.header.stamp = now;
  odom.header.frame_id = odom_frame_;
  odom.child_frame_id = base_frame_;
  odom.pose.pose.position.x = pose.x_m;
  odom.pose.pose.position.y = pose.y_m;
  odom.pose.pose.orientation.z = std::sin(pose.yaw_rad / 2);
  odom.pose.pose.orientation.w = std::cos(pose.yaw_rad / 2);
  odom.twist.twist.linear.x = base_->linearVelocity();
  odom.twist.twist.angular.z = base_->angularVelocity();
  // Planar dead reckoning: x, y, yaw uncertain by wheel slip; z, roll, pitch fixed.
  for (int i : {0, 7, 35}) odom.pose.covariance[size_t(i)] = 0.01;
  for (int i : {14, 21, 28}) odom.pose.covariance[size_t(i)] = 1e6;
  for (int i : {0, 7, 35}) odom.twist.covariance[size_t(i)] = 0.01;
  for (int i : {14, 21, 28}) odom.twist.covariance[size_t(i)] = 1e6;
  odom_.publish(odom);
  const Cia402Drive& left = chain_->drive(size_t(left_index_));
  const Cia402Drive& right = chain_->drive(size_t(right_index_));
  if (left.hasFeedback() && right.hasFeedback()) {
    sensor_msgs::JointState js;
    js.header.stamp = now;
    for (const auto& [names, drive] :
         {std::pair{&left_wheel_joints_, &left}, std::pair{&right_wheel_joints_, &right}}) {
      for (const std::string& name : *names) {
        js.name.push_back(name);
        js.position.push_back(drive->positionRad());  // wheel angle, rad
        js.velocity.push_back(drive->velocityRadS());
      }
    }
    joint_states_.publish(js);
  }
  if (publish_tf_) {
    geometry_msgs::TransformStamped t;
    t.header = odom.header;
    t.child_frame_id = base_frame_;
    t.transform.translation.x = pose.x_m;
    t.transform.translation.y = pose.y_m;
    t.transform.rotation = odom.pose.pose.orientation;
    tf_.sendTransform(t);
  }
}

void BaseDriverNode::publishDiagnostics(const ros::TimerEvent&) {
  diagnostics_.publish(ros_glue::chainDiagnostics(ros::this_node::getName(), *chain_, *master_));
}

}  // namespace shoring_can_driver
