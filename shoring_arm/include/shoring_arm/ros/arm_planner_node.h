// The arm_planner node: converts ROS messages (tf2 into the planning frame, joint_states, the
// cloud) into the library's ArmPlanner requests, executes plans on a FollowJointTrajectory
// controller and the gripper's std_srvs/Trigger services, and publishes the plan for rviz.
#pragma once

#include <actionlib/client/simple_action_client.h>
#include <actionlib/server/simple_action_server.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <shoring_msgs/CheckArmConfiguration.h>
#include <shoring_msgs/CollisionBox.h>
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

#include "shoring_arm/arm_planner.h"

namespace shoring_arm {

class ArmPlannerNode {
 public:
  // Reads the parameters and the robot description; throws InputError naming the parameter
  // when one is unusable.
  ArmPlannerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);

 private:
  using PickPlaceServer = actionlib::SimpleActionServer<shoring_msgs::PlanPickPlaceAction>;
  using MoveServer = actionlib::SimpleActionServer<shoring_msgs::MoveArmToAction>;
  using ControllerClient = actionlib::SimpleActionClient<shoring_msgs::FollowJointTrajectoryAction>;
  using Preempted = std::function<bool()>;

  void onJointStates(const sensor_msgs::JointState::ConstPtr& msg);
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg);
  void onPickPlace(const shoring_msgs::PlanPickPlaceGoalConstPtr& goal);
  void onMoveTo(const shoring_msgs::MoveArmToGoalConstPtr& goal);
  bool onCheckConfiguration(shoring_msgs::CheckArmConfiguration::Request& request,
                            shoring_msgs::CheckArmConfiguration::Response& response);

  // A pose in `frame` ("" = the planning frame) in the planning frame, with tf at time `at`
  // (the time of the request): kTfLookupFailed or kInvalidInput (not finite).
  Status toPlanningFrame(const std::string& frame, const geometry_msgs::Pose& pose,
                         const ros::Time& at, Eigen::Isometry3d& out) const;
  // The goal's boxes and (with_cloud) the latest cloud's cells in the planning frame.
  Status worldState(const std::vector<shoring_msgs::CollisionBox>& blocks,
                    const std::vector<shoring_msgs::CollisionBox>& obstacles, const ros::Time& at,
                    WorldState& out, bool with_cloud = true) const;
  // The given start, or where the arm is: a joint_states message no older than
  // ~joint_states_max_age_s, waiting up to ~joint_states_timeout_s for one.
  Status startConfiguration(const std::vector<double>& given, JointValues& start) const;

  // Runs the plan: the gripper commands and the segments in order. Checks first that the
  // controller and every gripper service the plan needs answer.
  Status execute(const PickPlaceResult& plan, const Preempted& preempted);
  Status runSegment(const PlannedSegment& segment, const Preempted& preempted);
  Status commandGripper(GripperCommand command);

  void publishPlan(const PickPlaceResult& plan);
  void publishScene(const std::vector<shoring_msgs::CollisionBox>& blocks,
                    const std::vector<shoring_msgs::CollisionBox>& obstacles,
                    const std::string& target_frame, const geometry_msgs::Pose& target_pose,
                    const Eigen::Vector3d& target_size_m) const;

  ros::NodeHandle nh_, private_nh_;
  std::unique_ptr<ArmPlanner> planner_;
  std::string base_frame_;
  std::string controller_name_;
  std::map<GripperCommand, std::string> gripper_services_;  // resolved names
  double tf_timeout_s_ = 0.5;
  double controller_wait_s_ = 2.0;
  double gripper_wait_s_ = 2.0;
  double joint_states_timeout_s_ = 2.0;
  double joint_states_max_age_s_ = 0.5;
  double cloud_timeout_s_ = 5.0;
  double cloud_self_filter_m_ = 0.03;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Subscriber joint_state_sub_, cloud_sub_;
  ros::Publisher trajectory_pub_, tcp_path_pub_, scene_pub_;
  std::unique_ptr<ControllerClient> controller_;
  std::unique_ptr<PickPlaceServer> pick_place_server_;
  std::unique_ptr<MoveServer> move_server_;
  ros::ServiceServer check_server_;

  mutable std::mutex state_mutex_;
  mutable std::condition_variable joints_changed_;
  std::optional<JointValues> latest_joints_;
  ros::Time latest_joints_received_;
  std::vector<Eigen::Vector3d> cloud_cells_m_;  // latest cloud, in the planning frame
  ros::Time cloud_received_;
};

}  // namespace shoring_arm
