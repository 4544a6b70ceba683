// gripper_driver: the WSG gripper on CAN (thesis 5.3.3): ~open, ~close, ~grasp (force from
// ~grasp_force_n, at most ~max_force_n), ~home, ~stop; finger joint states and diagnostics.
#pragma once

#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "shoring_can_driver/ros/common.h"
#include "shoring_can_driver/sim_runner.h"
#include "shoring_can_driver/sim_wsg_gripper.h"
#include "shoring_can_driver/wsg.h"

namespace shoring_can_driver {

class GripperDriverNode {
 public:
  GripperDriverNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);
  ~GripperDriverNode();

 private:
  using Request = std_srvs::Trigger::Request;
  using Response = std_srvs::Trigger::Response;
  bool run(const char* what, const std::function<std::string()>& action, Response& res);
  void poll(const ros::TimerEvent&);

  ros::NodeHandle nh_, pnh_;
  std::unique_ptr<CanTransport> transport_;
  std::unique_ptr<SimWsgGripper> sim_;
  SimulationRunner sim_runner_;
  std::unique_ptr<CanopenMaster> master_;
  std::unique_ptr<wsg::WsgGripper> gripper_;
  std::mutex command_mutex_;  // one service at a time; the poll skips while one runs
  std::mutex state_mutex_;
  double width_mm_ = 0.0;
  double force_n_ = 0.0;
  std::string grasping_ = "unknown";
  std::string last_error_;
  std::vector<std::string> finger_joints_;  // left, right
  std::vector<ros::ServiceServer> services_;
  ros::Publisher joint_states_, diagnostics_;
  ros::Timer poll_timer_;
};

}  // namespace shoring_can_driver
