// arm_driver: the LWA4P's joints on CAN. Boots the chain, publishes joint_states, serves
// ~follow_joint_trajectory (shoring_msgs/FollowJointTrajectory) with set-points streamed on
// SYNC, the services ~init, ~recover, ~halt, ~shutdown, and diagnostics.
#pragma once

#include <actionlib/server/action_server.h>
#include <ros/ros.h>
#include <shoring_msgs/FollowJointTrajectoryAction.h>

#include <memory>
#include <optional>

#include "shoring_can_driver/ros/common.h"
#include "shoring_can_driver/trajectory_executor.h"

namespace shoring_can_driver {

class ArmDriverNode {
 public:
  ArmDriverNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);
  ~ArmDriverNode();

 private:
  using Server = actionlib::ActionServer<shoring_msgs::FollowJointTrajectoryAction>;
  using GoalHandle = Server::GoalHandle;

  void onGoal(GoalHandle goal);
  void onCancel(GoalHandle goal);
  void update(const ros::TimerEvent&);
  void publishDiagnostics(const ros::TimerEvent&);

  ros::NodeHandle nh_, pnh_;
  BusConfig config_;
  std::unique_ptr<CanTransport> transport_;
  std::unique_ptr<SimulatedChain> sims_;
  std::unique_ptr<CanopenMaster> master_;
  std::unique_ptr<DriveChain> chain_;
  std::unique_ptr<TrajectoryExecutor> executor_;
  std::unique_ptr<ros_glue::ChainServices> services_;
  std::unique_ptr<ros_glue::SimulationServices> sim_services_;
  std::unique_ptr<Server> server_;
  std::mutex goal_mutex_;
  std::optional<GoalHandle> active_;
  uint64_t active_id_ = 0;
  ros::Publisher joint_states_, diagnostics_;
  std::unique_ptr<ros_glue::BootRetry> boot_;
  ros::Timer update_timer_, diagnostics_timer_;
};

}  // namespace shoring_can_driver
