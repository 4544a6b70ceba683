// gripper_driver: the WSG gripper on CAN (thesis 5.3.3): ~open, ~close, ~grasp (force from
// ~grasp_force_n, at most ~max_force_n), ~home, ~stop; finger joint states and diagnostics.
// Homing at start-up is retried with a back-off until it succeeds; diagnostics say why not.
#pragma once

#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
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
  // One homing attempt; false (the failure counted and logged) when it fails.
  bool home();
  // Retries homing after a failed one, waiting ~home_retry_s, doubled after each failure up
  // to ~home_retry_max_s, until it succeeds (here or through ~home) or the node stops.
  void retryHoming();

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
  // Homing: done, failures since the last success, what the last one said, the next delay.
  std::atomic<bool> homed_{false};
  int homing_failures_ = 0;
  std::string homing_error_;
  double next_homing_s_ = 0.0;
  double home_timeout_s_ = 10.0, home_retry_s_ = 1.0, home_retry_max_s_ = 30.0;
  std::thread homing_thread_;
  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  bool stopping_ = false;
  std::vector<ros::ServiceServer> services_;
  ros::Publisher joint_states_, diagnostics_;
  ros::Timer poll_timer_;
};

}  // namespace shoring_can_driver
