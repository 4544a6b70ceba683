#include "shoring_arm/ros/arm_planner_node.h"

#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_srvs/Trigger.h>
#include <trajectory_msgs/JointTrajectory.h>
#include <visualization_msgs/Marker.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "shoring_arm/log.h"
#include "shoring_arm/ros/conversions.h"
#include "shoring_arm/ros/parameters.h"
#include "shoring_common/rosout_log.h"

namespace shoring_arm {

using ros_conversions::isFinite;
using ros_conversions::toEigen;
constexpr double kInf = std::numeric_limits<double>::infinity();

using ros_parameters::number;
using ros_parameters::text;

ArmPlannerNode::ArmPlannerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
    : nh_(nh), private_nh_(private_nh), tf_listener_(tf_buffer_) {
  shoring_common::bridgeLogToRosout();
  const ros::NodeHandle& p = private_nh_;
  Arm arm = loadArm(ros_parameters::robotDescription(nh_, private_nh_),
                    number(p, "acceleration_limit_rad_s2", 1.5, 1e-3, 100.0));
  base_frame_ = arm.model->baseLink();

  ArmPlannerConfig config;
  PickPlaceOptions& options = config.pick_place;
  options.planner.planner = text(p, "planner", "RRTConnect");
  options.planner.timeout_s = number(p, "planning_timeout_s", 1.0, 1e-3, 600.0);
  options.planner.resolution_rad = number(p, "motion_resolution_rad", 0.02, 1e-4, 0.5);
  options.approach_distance_m = number(p, "approach_distance_m", 0.10, 0.0, 0.5);
  options.retreat_distance_m = number(p, "retreat_distance_m", 0.10, 0.0, 0.5);
  options.open_width_m = number(p, "gripper_open_m", 0.110, 1e-3, 0.5);
  options.closed_width_m = number(p, "gripper_closed_m", 0.050, 0.0, 0.5);
  options.grasp_height_offset_m = number(p, "grasp_height_offset_m", 0.0, -0.5, 0.5);
  std::vector<double> size{0.10, 0.60, 0.10};
  if (p.hasParam("block_size_m") && !p.getParam("block_size_m", size)) {
    throw InputError("~block_size_m must be a list of three numbers");
  }
  if (size.size() != 3) throw InputError("~block_size_m needs three numbers");
  for (double edge : size) {
    if (!std::isfinite(edge) || edge <= 0.0 || edge > 5.0) {
      throw InputError("~block_size_m needs three finite numbers in (0, 5] m");
    }
  }
  config.default_block_size_m = Eigen::Vector3d(size[0], size[1], size[2]);
  config.octree_resolution_m = number(p, "octree_resolution_m", 0.02, 1e-3, 1.0);
  config.same_block_m = number(p, "same_block_m", 0.05, 0.0, 1.0);
  config.named_configurations = ros_parameters::namedConfigurations(private_nh_, *arm.model);
  try {
    planner_ = std::make_unique<ArmPlanner>(std::move(arm), config);
  } catch (const InputError& error) {
    throw InputError(std::string("~") + error.what());
  }

  tf_timeout_s_ = number(p, "tf_timeout_s", 0.5, 0.0, 60.0);
  controller_wait_s_ = number(p, "controller_wait_s", 2.0, 0.0, 600.0);
  gripper_wait_s_ = number(p, "gripper_wait_s", 2.0, 0.0, 600.0);
  joint_states_timeout_s_ = number(p, "joint_states_timeout_s", 2.0, 0.0, 600.0);
  joint_states_max_age_s_ = number(p, "joint_states_max_age_s", 0.5, 0.0, kInf);
  cloud_timeout_s_ = number(p, "cloud_timeout_s", 5.0, 0.0, kInf);
  cloud_self_filter_m_ = number(p, "cloud_self_filter_m", 0.03, 0.0, 1.0);
  controller_name_ = text(p, "controller_action", "arm_driver/follow_joint_trajectory");
  gripper_services_[GripperCommand::kOpen] =
      nh_.resolveName(text(p, "gripper_open_service", "gripper_driver/open"));
  gripper_services_[GripperCommand::kGrasp] =
      nh_.resolveName(text(p, "gripper_grasp_service", "gripper_driver/grasp"));

  // Every key read above, and the ones other nodes or the actions put here.
  const std::set<std::string> known = {"acceleration_limit_rad_s2",
                                       "planner",
                                       "planning_timeout_s",
                                       "motion_resolution_rad",
                                       "approach_distance_m",
                                       "retreat_distance_m",
                                       "gripper_open_m",
                                       "gripper_closed_m",
                                       "grasp_height_offset_m",
                                       "block_size_m",
                                       "octree_resolution_m",
                                       "same_block_m",
                                       "named_configurations",
                                       "tf_timeout_s",
                                       "controller_wait_s",
                                       "gripper_wait_s",
                                       "joint_states_timeout_s",
                                       "joint_states_max_age_s",
                                       "cloud_timeout_s",
                                       "cloud_self_filter_m",
                                       "controller_action",
                                       "gripper_open_service",
                                       "gripper_grasp_service",
                                       "urdf_path",
                                       "pick_place",
                                       "move_to"};
  for (const std::string& name : ros_parameters::unknownParameters(private_nh_, known)) {
    ROS_WARN("arm_planner: %s is not a parameter of the arm planner; ignored (a typo?)",
             name.c_str());
  }

  joint_state_sub_ = nh_.subscribe("joint_states", 10, &ArmPlannerNode::onJointStates, this);
  cloud_sub_ = nh_.subscribe("cloud", 1, &ArmPlannerNode::onCloud, this);
  trajectory_pub_ =
      private_nh_.advertise<trajectory_msgs::JointTrajectory>("planned_trajectory", 1, true);
  tcp_path_pub_ = private_nh_.advertise<visualization_msgs::Marker>("planned_tcp_path", 1, true);
  scene_pub_ = private_nh_.advertise<visualization_msgs::MarkerArray>("collision_boxes", 1, true);
  controller_ = std::make_unique<ControllerClient>(nh_, controller_name_, true);
  pick_place_server_ = std::make_unique<PickPlaceServer>(
      private_nh_, "pick_place", [this](const auto& goal) { onPickPlace(goal); }, false);
  move_server_ = std::make_unique<MoveServer>(
      private_nh_, "move_to", [this](const auto& goal) { onMoveTo(goal); }, false);
  pick_place_server_->start();
  move_server_->start();
  check_server_ = private_nh_.advertiseService("check_configuration",
                                               &ArmPlannerNode::onCheckConfiguration, this);
  ROS_INFO_STREAM("arm_planner: " << options.planner.planner << " in frame " << base_frame_
                                  << ", actions " << private_nh_.resolveName("pick_place")
                                  << " and " << private_nh_.resolveName("move_to") << ", service "
                                  << check_server_.getService() << ", controller "
                                  << nh_.resolveName(controller_name_));
}

void ArmPlannerNode::onJointStates(const sensor_msgs::JointState::ConstPtr& msg) {
  const auto& names = planner_->arm().model->jointNames();
  JointValues q;
  int found = 0;
  for (int i = 0; i < kArmDof; ++i) {
    for (size_t k = 0; k < msg->name.size() && k < msg->position.size(); ++k) {
      if (msg->name[k] == names[i]) {
        q[i] = msg->position[k];
        ++found;
        break;
      }
    }
  }
  if (found != kArmDof) return;  // e.g. the gripper's own joint_states
  for (double value : q) {
    if (!std::isfinite(value)) {
      ROS_WARN_THROTTLE(5.0, "arm_planner: joint_states with a non-finite arm position ignored");
      return;
    }
  }
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    latest_joints_ = q;
    latest_joints_received_ = ros::Time::now();
  }
  joints_changed_.notify_all();
}

void ArmPlannerNode::onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  Eigen::Isometry3d to_base = Eigen::Isometry3d::Identity();
  const std::string frame = msg->header.frame_id.empty() ? base_frame_ : msg->header.frame_id;
  if (frame != base_frame_) {
    try {
      to_base = toEigen(
          tf_buffer_
              .lookupTransform(base_frame_, frame, msg->header.stamp, ros::Duration(tf_timeout_s_))
              .transform);
    } catch (const tf2::TransformException& ex) {
      ROS_WARN_STREAM_THROTTLE(5.0, "arm_planner: cloud dropped, no transform from '"
                                        << frame << "' to '" << base_frame_ << "': " << ex.what());
      return;
    }
  }
  std::vector<Eigen::Vector3d> points;
  try {
    points.reserve(static_cast<size_t>(msg->width) * msg->height);
    sensor_msgs::PointCloud2ConstIterator<float> x(*msg, "x"), y(*msg, "y"), z(*msg, "z");
    for (; x != x.end(); ++x, ++y, ++z) points.push_back(to_base * Eigen::Vector3d(*x, *y, *z));
  } catch (const std::runtime_error& ex) {
    ROS_WARN_STREAM_THROTTLE(5.0, "arm_planner: cloud without float x, y, z fields: " << ex.what());
    return;
  }
  std::optional<JointValues> joints;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    joints = latest_joints_;
  }
  if (!joints) {
    ROS_WARN_STREAM_THROTTLE(10.0,
                             "arm_planner: cloud used without removing the arm's own "
                             "points: no joint_states yet");
  }
  std::vector<Eigen::Vector3d> cells = planner_->cloudCells(points, joints, cloud_self_filter_m_);
  std::lock_guard<std::mutex> lock(state_mutex_);
  cloud_cells_m_ = std::move(cells);
  cloud_received_ = ros::Time::now();
}

Status ArmPlannerNode::toPlanningFrame(const std::string& frame, const geometry_msgs::Pose& pose,
                                       const ros::Time& at, Eigen::Isometry3d& out) const {
  const std::string source = frame.empty() ? base_frame_ : frame;
  if (!isFinite(pose)) {
    return {Failure::kInvalidInput, "a pose in '" + source + "' is not finite"};
  }
  if (source == base_frame_) {
    out = toEigen(pose);
    return Status::success();
  }
  try {
    const auto transform =
        tf_buffer_.lookupTransform(base_frame_, source, at, ros::Duration(tf_timeout_s_));
    out = toEigen(transform.transform) * toEigen(pose);
    return Status::success();
  } catch (const tf2::TransformException& ex) {
    return {Failure::kTfLookupFailed,
            "no transform from '" + source + "' to '" + base_frame_ + "': " + ex.what()};
  }
}

Status ArmPlannerNode::worldState(const std::vector<shoring_msgs::CollisionBox>& blocks,
                                  const std::vector<shoring_msgs::CollisionBox>& obstacles,
                                  const ros::Time& at, WorldState& out, bool with_cloud) const {
  for (const auto* list : {&blocks, &obstacles}) {
    for (const auto& msg : *list) {
      Box box;
      box.id = msg.id;
      box.size_m = Eigen::Vector3d(msg.size_m.x, msg.size_m.y, msg.size_m.z);
      if (Status status = toPlanningFrame(msg.pose.header.frame_id, msg.pose.pose, at, box.pose);
          !status.ok()) {
        status.message = "box '" + msg.id + "': " + status.message;
        return status;
      }
      (list == &blocks ? out.blocks : out.obstacles).push_back(box);
    }
  }
  if (!with_cloud) return Status::success();
  std::lock_guard<std::mutex> lock(state_mutex_);
  if (!cloud_cells_m_.empty() && (ros::Time::now() - cloud_received_).toSec() <= cloud_timeout_s_) {
    out.cloud_cells_m = cloud_cells_m_;
  }
  return Status::success();
}

Status ArmPlannerNode::startConfiguration(const std::vector<double>& given,
                                          JointValues& start) const {
  if (!given.empty()) {
    if (given.size() != kArmDof) {
      return {Failure::kInvalidInput,
              "start_positions needs six values, got " + std::to_string(given.size())};
    }
    for (double value : given) {
      if (!std::isfinite(value)) return {Failure::kInvalidInput, "start_positions is not finite"};
    }
    std::copy(given.begin(), given.end(), start.begin());
    return Status::success();
  }
  // The timeout runs on the wall clock: it also ends when a simulated clock stands still.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(joint_states_timeout_s_);
  std::unique_lock<std::mutex> lock(state_mutex_);
  const ros::Time asked = ros::Time::now();
  const auto fresh = [&] {
    return latest_joints_ && (joint_states_max_age_s_ <= 0.0 || latest_joints_received_ >= asked ||
                              (asked - latest_joints_received_).toSec() <= joint_states_max_age_s_);
  };
  while (!fresh()) {
    if (ros::WallTime::now() > deadline || !ros::ok()) {
      std::ostringstream message;
      message << (latest_joints_ ? "no new" : "no") << " joint_states with the six arm joints on '"
              << joint_state_sub_.getTopic() << "' within " << joint_states_timeout_s_ << " s";
      return {Failure::kNoJointStates, message.str()};
    }
    joints_changed_.wait_for(lock, std::chrono::milliseconds(50));
  }
  start = *latest_joints_;
  return Status::success();
}

Status ArmPlannerNode::execute(const PickPlaceResult& plan, const Preempted& preempted) {
  // Everything the plan needs must answer before the arm moves.
  if (!controller_->waitForServer(ros::Duration(controller_wait_s_))) {
    return {Failure::kControllerUnavailable, "no FollowJointTrajectory server answers on '" +
                                                 nh_.resolveName(controller_name_) + "'"};
  }
  for (const auto& segment : plan.segments) {
    for (GripperCommand command : {segment.before, segment.after}) {
      if (command == GripperCommand::kNone) continue;
      const std::string& name = gripper_services_.at(command);
      if (!ros::service::waitForService(name, ros::Duration(gripper_wait_s_))) {
        return {Failure::kGripperUnavailable, "the gripper service '" + name + "' does not exist"};
      }
    }
  }
  for (const auto& segment : plan.segments) {
    if (preempted()) return {Failure::kPreempted, "cancelled before '" + segment.name + "'"};
    if (Status status = commandGripper(segment.before); !status.ok()) return status;
    if (Status status = runSegment(segment, preempted); !status.ok()) return status;
    if (preempted()) return {Failure::kPreempted, "cancelled after '" + segment.name + "'"};
    if (Status status = commandGripper(segment.after); !status.ok()) return status;
  }
  return Status::success();
}

Status ArmPlannerNode::commandGripper(GripperCommand command) {
  if (command == GripperCommand::kNone) return Status::success();
  const std::string& name = gripper_services_.at(command);
  std_srvs::Trigger call;
  if (!ros::service::call(name, call)) {
    return {Failure::kGripperUnavailable, "the gripper service '" + name + "' did not answer"};
  }
  if (!call.response.success) {
    return {command == GripperCommand::kGrasp ? Failure::kGraspFailed : Failure::kExecutionFailed,
            name + ": " + call.response.message};
  }
  ROS_INFO_STREAM("arm_planner: " << name << ": " << call.response.message);
  return Status::success();
}

Status ArmPlannerNode::runSegment(const PlannedSegment& segment, const Preempted& preempted) {
  shoring_msgs::FollowJointTrajectoryGoal goal;
  goal.trajectory =
      ros_conversions::toTrajectoryMsg(segment.trajectory, planner_->arm().model->jointNames());
  // Zero: the controller starts the segment when it receives it (control_msgs semantics). A
  // stamp of now would let a short segment count as already over when the goal arrives late
  // (a loaded machine, a simulated clock running ahead), and the controller refuses it.
  goal.trajectory.header.stamp = ros::Time(0);
  goal.goal_time_tolerance = ros::Duration(0.5);
  const double duration_s = segment.trajectory.empty() ? 0.0 : segment.trajectory.back().time_s;
  const double margin_s = controller_wait_s_ + 10.0;
  // The segment's time runs on the ROS clock (simulated or not); the wall clock only guards
  // against a clock that stands still (10 times as long).
  const ros::Time deadline = ros::Time::now() + ros::Duration(duration_s + margin_s);
  const ros::WallTime wall_deadline =
      ros::WallTime::now() + ros::WallDuration(10.0 * (duration_s + margin_s));
  controller_->sendGoal(goal);
  while (!controller_->waitForResult(ros::Duration(0.05))) {
    if (preempted()) {
      controller_->cancelGoal();
      return {Failure::kPreempted, "cancelled during segment '" + segment.name + "'"};
    }
    if (ros::Time::now() > deadline || ros::WallTime::now() > wall_deadline || !ros::ok()) {
      controller_->cancelGoal();
      std::ostringstream message;
      message << "segment '" << segment.name << "' did not finish within its duration + "
              << margin_s << " s";
      return {Failure::kExecutionFailed, message.str()};
    }
  }
  const auto state = controller_->getState();
  const auto result = controller_->getResult();
  if (state != actionlib::SimpleClientGoalState::SUCCEEDED || !result ||
      result->error_code != shoring_msgs::FollowJointTrajectoryResult::SUCCESSFUL) {
    return {
        Failure::kExecutionFailed,
        "segment '" + segment.name + "': controller ended in " + state.toString() +
            (result ? " (" + std::to_string(result->error_code) + " " + result->error_string + ")"
                    : "")};
  }
  return Status::success();
}

void ArmPlannerNode::publishScene(const std::vector<shoring_msgs::CollisionBox>& blocks,
                                  const std::vector<shoring_msgs::CollisionBox>& obstacles,
                                  const std::string& target_frame,
                                  const geometry_msgs::Pose& target_pose,
                                  const Eigen::Vector3d& target_size_m) const {
  // Every box in the frame it was given in (the world's boxes stay where they are in `map`
  // when the robot drives on), stamp zero: rviz shows it with the latest transform.
  visualization_msgs::MarkerArray markers;
  visualization_msgs::Marker clear;
  clear.action = visualization_msgs::Marker::DELETEALL;
  markers.markers.push_back(clear);
  int id = 0;
  auto add = [&](const std::string& ns, const std::string& frame, const geometry_msgs::Pose& pose,
                 const Eigen::Vector3d& size, float r, float g, float b) {
    visualization_msgs::Marker marker;
    marker.header.frame_id = frame.empty() ? base_frame_ : frame;
    marker.ns = ns;
    marker.id = id++;
    marker.type = visualization_msgs::Marker::CUBE;
    marker.action = visualization_msgs::Marker::ADD;
    marker.pose = pose;
    marker.scale.x = size.x();
    marker.scale.y = size.y();
    marker.scale.z = size.z();
    marker.color.r = r;
    marker.color.g = g;
    marker.color.b = b;
    marker.color.a = 0.6f;
    markers.markers.push_back(marker);
  };
  for (const auto& box : blocks) {
    add("blocks", box.pose.header.frame_id, box.pose.pose,
        {box.size_m.x, box.size_m.y, box.size_m.z}, 0.2f, 0.7f, 0.2f);
  }
  for (const auto& box : obstacles) {
    add("obstacles", box.pose.header.frame_id, box.pose.pose,
        {box.size_m.x, box.size_m.y, box.size_m.z}, 0.8f, 0.2f, 0.2f);
  }
  add("target", target_frame, target_pose, target_size_m, 0.2f, 0.4f, 0.9f);
  scene_pub_.publish(markers);
}

void ArmPlannerNode::publishPlan(const PickPlaceResult& plan) {
  const Arm& arm = planner_->arm();
  trajectory_msgs::JointTrajectory trajectory =
      ros_conversions::concatenate(plan.segments, arm.model->jointNames());
  trajectory.header.frame_id = base_frame_;
  trajectory_pub_.publish(trajectory);
  // The TCP path relative to the arm's base: in the planning frame, locked to it (rviz draws
  // it with the latest transform of base_link, wherever the robot stands).
  visualization_msgs::Marker marker;
  marker.header.frame_id = base_frame_;
  marker.ns = "planned_tcp_path";
  marker.type = visualization_msgs::Marker::LINE_STRIP;
  marker.action = visualization_msgs::Marker::ADD;
  marker.frame_locked = true;
  marker.pose.orientation.w = 1.0;
  marker.scale.x = 0.005;
  marker.color.g = 0.8f;
  marker.color.b = 0.2f;
  marker.color.a = 1.0f;
  for (const auto& segment : plan.segments) {
    for (const auto& point : segment.trajectory) {
      marker.points.push_back(
          ros_conversions::toPoseMsg(arm.kinematics->forward(point.positions)).position);
    }
  }
  tcp_path_pub_.publish(marker);
}

void ArmPlannerNode::onPickPlace(const shoring_msgs::PlanPickPlaceGoalConstPtr& goal) {
  shoring_msgs::PlanPickPlaceResult result;
  auto finish = [&](const Status& status) {
    result.success = status.ok();
    result.reason = status.ok() ? "" : failureName(status.failure);
    result.message = status.message;
    if (!status.ok()) ROS_WARN_STREAM("arm_planner: " << result.reason << ": " << status.message);
    if (status.failure == Failure::kPreempted) return pick_place_server_->setPreempted(result);
    pick_place_server_->setSucceeded(result);
  };
  const bool pick = goal->operation == shoring_msgs::PlanPickPlaceGoal::PICK;
  if (!pick && goal->operation != shoring_msgs::PlanPickPlaceGoal::PLACE) {
    return finish({Failure::kInvalidInput, "operation must be PICK (0) or PLACE (1)"});
  }
  const ros::Time now = ros::Time::now();  // tf at the time of the request
  shoring_msgs::PlanPickPlaceFeedback feedback;
  feedback.stage = "building the collision world";
  pick_place_server_->publishFeedback(feedback);

  Box block;
  block.id = goal->block_frame.empty() ? "target_block" : goal->block_frame;
  const auto& size = goal->block_size_m;
  block.size_m = Eigen::Vector3d(size.x, size.y, size.z);
  if (!block.size_m.allFinite() || block.size_m.minCoeff() < 0.0) {
    return finish({Failure::kInvalidInput, "block_size_m must be finite and >= 0 (0: default)"});
  }
  geometry_msgs::Pose identity;
  identity.orientation.w = 1.0;
  const std::string& frame =
      goal->block_frame.empty() ? goal->block_pose.header.frame_id : goal->block_frame;
  const geometry_msgs::Pose& pose = goal->block_frame.empty() ? goal->block_pose.pose : identity;
  if (const Status status = toPlanningFrame(frame, pose, now, block.pose); !status.ok()) {
    return finish(status);
  }
  WorldState world;
  if (const Status status = worldState(goal->world_blocks, goal->obstacles, now, world);
      !status.ok()) {
    return finish(status);
  }
  JointValues start;
  if (const Status status = startConfiguration(goal->start_positions, start); !status.ok()) {
    return finish(status);
  }
  feedback.stage = pick ? "planning the pick" : "planning the place";
  pick_place_server_->publishFeedback(feedback);
  const PickPlaceResult plan =
      pick ? planner_->pick(world, start, block) : planner_->place(world, start, block);
  publishScene(goal->world_blocks, goal->obstacles, frame, pose, plan.block.size_m);
  result.planning_time_s = plan.planning_time_s;
  if (!plan.success) return finish({plan.failure, plan.message});
  const auto& names = planner_->arm().model->jointNames();
  for (const auto& segment : plan.segments) {
    result.segment_names.push_back(segment.name);
    result.segments.push_back(ros_conversions::toTrajectoryMsg(segment.trajectory, names));
    result.gripper_widths_m.push_back(segment.gripper_width_m);
  }
  result.trajectory = ros_conversions::concatenate(plan.segments, names);
  publishPlan(plan);
  ROS_INFO_STREAM("arm_planner: " << (pick ? "pick" : "place") << " planned in "
                                  << plan.planning_time_s * 1000.0 << " ms, "
                                  << plan.waypointCount() << " waypoints, " << plan.durationS()
                                  << " s");
  if (goal->execute) {
    feedback.stage = "executing";
    pick_place_server_->publishFeedback(feedback);
    const Status status =
        execute(plan, [this] { return pick_place_server_->isPreemptRequested(); });
    if (!status.ok()) return finish(status);
    if (pick) {
      planner_->hold(plan.block);
    } else {
      planner_->release();
    }
  }
  finish(Status::success());
}

void ArmPlannerNode::onMoveTo(const shoring_msgs::MoveArmToGoalConstPtr& goal) {
  shoring_msgs::MoveArmToResult result;
  auto finish = [&](const Status& status) {
    result.success = status.ok();
    result.reason = status.ok() ? "" : failureName(status.failure);
    result.message = status.message;
    if (!status.ok()) ROS_WARN_STREAM("arm_planner: " << result.reason << ": " << status.message);
    if (status.failure == Failure::kPreempted) return move_server_->setPreempted(result);
    move_server_->setSucceeded(result);
  };
  WorldState world;
  if (const Status status =
          worldState(goal->world_blocks, goal->obstacles, ros::Time::now(), world);
      !status.ok()) {
    return finish(status);
  }
  JointValues start;
  if (const Status status = startConfiguration(goal->start_positions, start); !status.ok()) {
    return finish(status);
  }
  const PickPlaceResult plan = planner_->moveTo(world, start, goal->name);
  result.planning_time_s = plan.planning_time_s;
  if (!plan.success) return finish({plan.failure, plan.message});
  result.trajectory =
      ros_conversions::concatenate(plan.segments, planner_->arm().model->jointNames());
  publishPlan(plan);
  if (goal->execute) {
    const Status status = execute(plan, [this] { return move_server_->isPreemptRequested(); });
    if (!status.ok()) return finish(status);
  }
  finish(Status::success());
}

bool ArmPlannerNode::onCheckConfiguration(shoring_msgs::CheckArmConfiguration::Request& request,
                                          shoring_msgs::CheckArmConfiguration::Response& response) {
  auto finish = [&](const Status& status) {
    response.collision_free = status.ok();
    response.reason = status.ok() ? "" : failureName(status.failure);
    response.message = status.message;
    return true;  // a refusal is an answer, not a failed call
  };
  // Without the cloud: the sensors see the world around the base as it stands now, while the
  // boxes may describe it at a pose the base has not reached.
  WorldState world;
  if (const Status status =
          worldState(request.world_blocks, request.obstacles, ros::Time::now(), world, false);
      !status.ok()) {
    return finish(status);
  }
  if (request.positions.size() != std::size_t(kArmDof)) {
    return finish({Failure::kInvalidInput,
                   "positions needs six values, got " + std::to_string(request.positions.size())});
  }
  JointValues q;
  for (int i = 0; i < kArmDof; ++i) {
    if (!std::isfinite(request.positions[i])) {
      return finish({Failure::kInvalidInput, "positions is not finite"});
    }
    q[i] = request.positions[i];
  }
  std::optional<Eigen::Vector3d> held;
  if (request.holding) {
    const auto& size = request.held_block_size_m;
    held = Eigen::Vector3d(size.x, size.y, size.z);
  }
  return finish(planner_->checkConfiguration(world, q, held));
}

}  // namespace shoring_arm
