// The arm_planner node: pick/place and named-move actions over the library, trajectory
// execution through a FollowJointTrajectory controller, rviz output.
#pragma once

#include <actionlib/client/simple_action_client.h>
#include <actionlib/server/simple_action_server.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <shoring_msgs/FollowJointTrajectoryAction.h>
#include <shoring_msgs/MoveArmToAction.h>
#include <shoring_msgs/PlanPickPlaceAction.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "shoring_arm/pick_place.h"
#include "shoring_arm/scene.h"

namespace shoring_arm {

class ArmPlannerNode {
 public:
  // Reads the parameters and the robot description; throws InputError when they are unusable.
  ArmPlannerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);

 private:
  using PickPlaceServer = actionlib::SimpleActionServer<shoring_msgs::PlanPickPlaceAction>;
  using MoveServer = actionlib::SimpleActionServer<shoring_msgs::MoveArmToAction>;
  using ControllerClient = actionlib::SimpleActionClient<shoring_msgs::FollowJointTrajectoryAction>;


  void onJointStates(const sensor_msgs::JointState::ConstPtr& msg);
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg);
  void onPickPlace(const shoring_msgs::PlanPickPlaceGoalConstPtr& goal);
  void onMoveTo(const shoring_msgs::MoveArmToGoalConstPtr& goal);

  // Pose of `frame` (or of a pose in it) in the planning frame, with tf at time `at` (the time
  // of the request); false with a message.
  bool toBase(const std::string& frame, const geometry_msgs::Pose& pose, const ros::Time& at,
              Eigen::Isometry3d& out, std::string& error) const;
  bool buildScene(const std::vector<shoring_msgs::CollisionBox>& blocks,
                  const std::vector<shoring_msgs::CollisionBox>& obstacles, const ros::Time& at,
                  CollisionWorld& world, std::string& error) const;
  // The given start, or the latest joint_states (waiting up to ~joint_states_timeout_s for one
  // younger than ~joint_states_max_age_s).
  Status startConfiguration(const std::vector<double>& given, JointValues& start) const;
  void publish(const PickPlaceResult& result);
  void publishScene(const std::vector<Box>& blocks, const std::vector<Box>& obstacles) const;
  // Runs the segments on the controller; `preempted` tells whether the caller's goal was
  // cancelled (the controller goal is then cancelled too).
  Status execute(const PickPlaceResult& result, const std::function<bool()>& preempted);
  Status runSegment(const PlannedSegment& segment, const std::function<bool()>& preempted);
  Status commandGripper(GripperCommand command);

  ros::NodeHandle nh_, private_nh_;
  Arm arm_;
  std::unique_ptr<PickPlacePlanner> planner_;
  std::map<std::string, JointValues> named_;
  std::string base_frame_;
  std::string controller_name_;
  Eigen::Vector3d block_size_m_{0.10, 0.60, 0.10};
  double octree_resolution_m_ = 0.02;
  double tf_timeout_s_ = 0.5;
  double controller_wait_s_ = 2.0;
  double gripper_wait_s_ = 2.0;
  double joint_states_timeout_s_ = 2.0;
  double joint_states_max_age_s_ = 0.5;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Subscriber joint_state_sub_, cloud_sub_;
  ros::Publisher trajectory_pub_, tcp_path_pub_, scene_pub_;
  std::map<GripperCommand, std::string> gripper_service_names_;
  std::unique_ptr<ControllerClient> controller_;
  std::unique_ptr<PickPlaceServer> pick_place_server_;
  std::unique_ptr<MoveServer> move_server_;

  mutable std::mutex state_mutex_;
  mutable std::condition_variable joints_changed_;
  std::optional<JointValues> latest_joints_;
  ros::Time latest_joints_received_;
  std::vector<Eigen::Vector3d> cloud_points_m_;  // latest cloud, in the planning frame
  ros::Time cloud_stamp_;
  double cloud_timeout_s_ = 5.0;
  double cloud_self_filter_m_ = 0.03;
  std::optional<Box> held_block_;  // set by an executed pick, cleared by an executed place
  std::mutex planning_mutex_;      // one plan at a time: the two action servers share the planner
};

}  // namespace shoring_arm
