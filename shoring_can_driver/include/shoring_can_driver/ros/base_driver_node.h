// base_driver: the Forbot base on CAN: cmd_vel in; odom (nav_msgs/Odometry) and tf
// odom -> base_link and the six wheel joints on joint_states out; ~init, ~recover, ~halt,
// ~shutdown; diagnostics.
#pragma once

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <memory>
#include <string>
#include <vector>

#include "shoring_can_driver/diff_drive.h"
#include "shoring_can_driver/ros/common.h"

namespace shoring_can_driver {

class BaseDriverNode {
 public:
  BaseDriverNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);
  ~BaseDriverNode();

 private:
  void onCmdVel(const geometry_msgs::Twist& twist);
  void publish(const ros::TimerEvent&);
  void publishDiagnostics(const ros::TimerEvent&);

  ros::NodeHandle nh_, pnh_;
  BusConfig config_;
  std::unique_ptr<CanTransport> transport_;
  std::unique_ptr<SimulatedChain> sims_;
  std::unique_ptr<CanopenMaster> master_;
  std::unique_ptr<DriveChain> chain_;
  std::unique_ptr<BaseController> base_;
  std::unique_ptr<ros_glue::ChainServices> services_;
  std::unique_ptr<ros_glue::SimulationServices> sim_services_;
  tf2_ros::TransformBroadcaster tf_;
  std::string odom_frame_, base_frame_;
  std::vector<std::string> left_wheel_joints_, right_wheel_joints_;
  int left_index_ = -1, right_index_ = -1;
  bool publish_tf_ = true;
  ros::Subscriber cmd_vel_;
  ros::Publisher odom_, joint_states_, diagnostics_;
  std::unique_ptr<ros_glue::BootRetry> boot_;
  ros::Timer publish_timer_, diagnostics_timer_;
};

}  // namespace shoring_can_driver
