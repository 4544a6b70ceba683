#include "shoring_arm/ros/arm_planner_node.h"

#include <ros/package.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <trajectory_msgs/JointTrajectory.h>
#include <visualization_msgs/Marker.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "shoring_arm/log.h"
#include "shoring_arm/ros/conversions.h"

namespace shoring_arm {

using ros_conversions::toEigen;

namespace {

constexpr double kSameBlockM = 0.02;  // a world block this close to the target is the target

std::string readRobotDescription(ros::NodeHandle& nh, ros::NodeHandle& private_nh) {
  std::string urdf;
  if (nh.getParam("robot_description", urdf) && !urdf.empty()) return urdf;
  std::string path;
  const std::string package = ros::package::getPath("shoring_description");
  private_nh.param<std::string>("urdf_path", path,
                                package.empty() ? "" : package + "/urdf/shoring_robot.urdf");
  std::ifstream file(path);
  if (!file) {
    throw InputError("no robot_description parameter and cannot read the URDF '" + path + "'");
  }
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

Box toBox(const shoring_msgs::CollisionBox& msg, const Eigen::Isometry3d& pose) {
  Box box;
  box.id = msg.id;
  box.pose = pose;
  box.size_m = Eigen::Vector3d(msg.size_m.x, msg.size_m.y, msg.size_m.z);
  return box;
}

}  // namespace

ArmPlannerNode::ArmPlannerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
    : nh_(nh), private_nh_(private_nh), tf_listener_(tf_buffer_) {
  setLogHandler([](LogLevel level, const std::string& message) {
    switch (level) {
      case LogLevel::kDebug:
        ROS_DEBUG_STREAM_NAMED("shoring_arm", message);
        break;
      case LogLevel::kInfo:
        ROS_INFO_STREAM_NAMED("shoring_arm", message);
        break;
      case LogLevel::kWarn:
        ROS_WARN_STREAM_NAMED("shoring_arm", message);
        break;
      case LogLevel::kError:
        ROS_ERROR_STREAM_NAMED("shoring_arm", message);
        break;
    }
  });
  const double acceleration = private_nh_.param("acceleration_limit_rad_s2", 1.5);
  arm_ = loadArm(readRobotDescription(nh_, private_nh_), acceleration);
  base_frame_ = arm_.model->baseLink();

  PickPlaceOptions options;
  options.planner.planner = private_nh_.param<std::string>("planner", "RRTConnect");
  options.planner.timeout_s = private_nh_.param("planning_timeout_s", 1.0);
  options.planner.resolution_rad = private_nh_.param("motion_resolution_rad", 0.02);
  options.approach_distance_m = private_nh_.param("approach_distance_m", 0.10);
  options.retreat_distance_m = private_nh_.param("retreat_distance_m", 0.10);
  options.open_width_m = private_nh_.param("gripper_open_m", 0.110);
  options.closed_width_m = private_nh_.param("gripper_closed_m", 0.050);
  options.grasp_height_offset_m = private_nh_.param("grasp_height_offset_m", 0.0);
  const auto& names = plannerNames();
  if (std::find(names.begin(), names.end(), options.planner.planner) == names.end()) {
    throw InputError("~planner: unknown OMPL planner '" + options.planner.planner + "'");
  }
  planner_ = std::make_unique<PickPlacePlanner>(arm_.kinematics, options);

  std::vector<double> size;
  if (private_nh_.getParam("block_size_m", size)) {
    if (size.size() != 3) throw InputError("~block_size_m needs three numbers");
    block_size_m_ = Eigen::Vector3d(size[0], size[1], size[2]);
  }
  octree_resolution_m_ = private_nh_.param("octree_resolution_m", 0.02);
  tf_timeout_s_ = private_nh_.param("tf_timeout_s", 0.5);
  controller_wait_s_ = private_nh_.param("controller_wait_s", 2.0);
  gripper_wait_s_ = private_nh_.param("gripper_wait_s", 2.0);
  joint_states_timeout_s_ = private_nh_.param("joint_states_timeout_s", 2.0);
  joint_states_max_age_s_ = private_nh_.param("joint_states_max_age_s", 0.5);
  gripper_service_names_[GripperCommand::kOpen] =
      private_nh_.param<std::string>("gripper_open_service", "gripper_driver/open");
  gripper_service_names_[GripperCommand::kGrasp] =
      private_nh_.param<std::string>("gripper_grasp_service", "gripper_driver/grasp");
  cloud_timeout_s_ = private_nh_.param("cloud_timeout_s", 5.0);
  cloud_self_filter_m_ = private_nh_.param("cloud_self_filter_m", 0.03);

  named_ = defaultNamedConfigurations();
  XmlRpc::XmlRpcValue configured;
  if (private_nh_.getParam("named_configurations", configured)) {
    if (configured.getType() != XmlRpc::XmlRpcValue::TypeStruct) {
      throw InputError("~named_configurations must map names to six joint positions");
    }
    for (auto& [name, value] : configured) {
      if (value.getType() != XmlRpc::XmlRpcValue::TypeArray || value.size() != kArmDof) {
        throw InputError("~named_configurations/" + name + " needs six joint positions");
      }
      JointValues q;
      for (int i = 0; i < kArmDof; ++i) q[i] = static_cast<double>(value[i]);
      if (!arm_.model->withinLimits(q)) {
        throw InputError("~named_configurations/" + name + " is outside the joint limits");
      }
      named_[name] = q;
    }
  }

  joint_state_sub_ = nh_.subscribe("joint_states", 10, &ArmPlannerNode::onJointStates, this);
  cloud_sub_ = nh_.subscribe("cloud", 1, &ArmPlannerNode::onCloud, this);
  trajectory_pub_ =
      private_nh_.advertise<trajectory_msgs::JointTrajectory>("planned_trajectory", 1, true);
  tcp_path_pub_ = private_nh_.advertise<visualization_msgs::Marker>("planned_tcp_path", 1, true);
  scene_pub_ = private_nh_.advertise<visualization_msgs::MarkerArray>("collision_boxes", 1, true);
  controller_name_ =
      private_nh_.param<std::string>("controller_action", "arm_driver/follow_joint_trajectory");
  controller_ = std::make_unique<ControllerClient>(nh_, controller_name_, true);
  pick_place_server_ = std::make_unique<PickPlaceServer>(
      private_nh_, "pick_place", [this](const auto& goal) { onPickPlace(goal); }, false);
  move_server_ = std::make_unique<MoveServer>(
      private_nh_, "move_to", [this](const auto& goal) { onMoveTo(goal); }, false);
  pick_place_server_->start();
  move_server_->start();
  ROS_INFO_STREAM("arm_planner: " << options.planner.planner << " in frame " << base_frame_
                                  << ", actions " << private_nh_.resolveName("pick_place")
                                  << " and " << private_nh_.resolveName("move_to"));
}

void ArmPlannerNode::onJointStates(const sensor_msgs::JointState::ConstPtr& msg) {
  const auto& names = arm_.model->jointNames();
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
    if (!std::isfinite(value)) return;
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
    for (; x != x.end(); ++x, ++y, ++z) {
      const Eigen::Vector3d p(*x, *y, *z);
      if (p.allFinite()) points.push_back(to_base * p);
    }
  } catch (const std::runtime_error& ex) {
    ROS_WARN_STREAM_THROTTLE(5.0, "arm_planner: cloud without float x, y, z fields: " << ex.what());
    return;
  }
  std::optional<JointValues> joints;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    joints = latest_joints_;
  }
  if (joints) {
    // The arm as it stands now, with the widest gripper: its own points are no obstacles.
    points = removeRobotPoints(*arm_.model, *joints, arm_.model->maxGripperOpeningM(), points,
                               cloud_self_filter_m_);
  } else {
    ROS_WARN_STREAM_THROTTLE(10.0,
                             "arm_planner: cloud used without removing the arm's own "
                             "points: no joint_states yet");
  }
  // One point per occupied octree cell: later plans insert cells, not the raw cloud.
  std::vector<Eigen::Vector3d> cells;
  if (!points.empty()) {
    const auto tree = makeOctree({}, points, octree_resolution_m_);
    for (auto leaf = tree->begin_leafs(); leaf != tree->end_leafs(); ++leaf) {
      if (!tree->isNodeOccupied(*leaf)) continue;
      // A pruned leaf covers several cells: one point per cell of it.
      const int per_side =
          std::max(1, static_cast<int>(std::lround(leaf.getSize() / octree_resolution_m_)));
      const double corner = -0.5 * leaf.getSize() + 0.5 * octree_resolution_m_;
      for (int i = 0; i < per_side; ++i) {
        for (int j = 0; j < per_side; ++j) {
          for (int k = 0; k < per_side; ++k) {
            cells.emplace_back(leaf.getX() + corner + i * octree_resolution_m_,
                               leaf.getY() + corner + j * octree_resolution_m_,
                               leaf.getZ() + corner + k * octree_resolution_m_);
          }
        }
      }
    }
  }
  std::lock_guard<std::mutex> lock(state_mutex_);
  cloud_points_m_ = std::move(cells);
  cloud_stamp_ = ros::Time::now();
}

bool ArmPlannerNode::toBase(const std::string& frame, const geometry_msgs::Pose& pose,
                            const ros::Time& at, Eigen::Isometry3d& out,
                            std::string& error) const {
  const std::string source = frame.empty() ? base_frame_ : frame;
  if (source == base_frame_) {
    out = toEigen(pose);
    return true;
  }
  try {
    const auto transform =
        tf_buffer_.lookupTransform(base_frame_, source, at, ros::Duration(tf_timeout_s_));
    out = toEigen(transform.transform) * toEigen(pose);
    return true;
  } catch (const tf2::TransformException& ex) {
    error = "no transform from '" + source + "' to '" + base_frame_ + "': " + ex.what();
    return false;
  }
}

bool ArmPlannerNode::buildScene(const std::vector<shoring_msgs::CollisionBox>& blocks,
                                const std::vector<shoring_msgs::CollisionBox>& obstacles,
                                const ros::Time& at, CollisionWorld& world,
                                std::string& error) const {
  SceneDescription scene;
  scene.octree_resolution_m = octree_resolution_m_;
  for (const auto* list : {&blocks, &obstacles}) {
    for (const auto& msg : *list) {
      Eigen::Isometry3d pose;
      if (!toBase(msg.pose.header.frame_id, msg.pose.pose, at, pose, error)) return false;
      (list == &blocks ? scene.blocks : scene.obstacles).push_back(toBox(msg, pose));
    }
  }
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (!cloud_points_m_.empty() && (ros::Time::now() - cloud_stamp_).toSec() <= cloud_timeout_s_) {
      scene.points_m = cloud_points_m_;
    }
  }
  publishScene(scene.blocks, scene.obstacles);
  try {
    world = buildWorld(arm_, scene);
  } catch (const InputError& ex) {
    error = ex.what();
    return false;
  }
  return true;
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
  // Where the arm is now: a joint_states message no older than the maximum age (received after
  // the request when the last one is older), within the timeout (wall clock: it also ends when
  // a simulated clock stands still).
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(joint_states_timeout_s_);
  std::unique_lock<std::mutex> lock(state_mutex_);
  const ros::Time asked = ros::Time::now();
  const auto fresh = [&] {
    if (!latest_joints_) return false;
    return joint_states_max_age_s_ <= 0.0 ||
           (asked - latest_joints_received_).toSec() <= joint_states_max_age_s_ ||
           latest_joints_received_ >= asked;
  };
  while (!fresh()) {
    if (ros::WallTime::now() > deadline || !ros::ok()) {
      return {Failure::kNoJointStates,
              latest_joints_ ? "no joint_states with the six arm joints for " +
                                   std::to_string(joint_states_timeout_s_) + " s"
                             : "no joint_states with the six arm joints received within " +
                                   std::to_string(joint_states_timeout_s_) + " s"};
    }
    joints_changed_.wait_for(lock, std::chrono::milliseconds(50));
  }
  start = *latest_joints_;
  return Status::success();
}

void ArmPlannerNode::publishScene(const std::vector<Box>& blocks,
                                  const std::vector<Box>& obstacles) const {
  visualization_msgs::MarkerArray markers;
  visualization_msgs::Marker clear;
  clear.action = visualization_msgs::Marker::DELETEALL;
  markers.markers.push_back(clear);
  int id = 0;
  for (const auto* list : {&blocks, &obstacles}) {
    for (const Box& box : *list) {
      visualization_msgs::Marker marker;
      marker.header.frame_id = base_frame_;
      marker.header.stamp = ros::Time::now();
      marker.ns = list == &blocks ? "blocks" : "obstacles";
      marker.id = id++;
      marker.type = visualization_msgs::Marker::CUBE;
      marker.action = visualization_msgs::Marker::ADD;
      marker.pose = ros_conversions::toPoseMsg(box.pose);
      marker.scale.x = box.size_m.x();
      marker.scale.y = box.size_m.y();
      marker.scale.z = box.size_m.z();
      marker.color.r = list == &blocks ? 0.2f : 0.8f;
      marker.color.g = list == &blocks ? 0.7f : 0.2f;
      marker.color.b = 0.2f;
      marker.color.a = 0.6f;
      markers.markers.push_back(marker);
    }
  }
  scene_pub_.publish(markers);
}

void ArmPlannerNode::publish(const PickPlaceResult& result) {
  trajectory_msgs::JointTrajectory trajectory =
      ros_conversions::concatenate(result.segments, arm_.model->jointNames());
  trajectory.header.frame_id = base_frame_;
  trajectory_pub_.publish(trajectory);
  visualization_msgs::Marker marker;
  marker.header.frame_id = base_frame_;
  marker.header.stamp = ros::Time::now();
  marker.ns = "planned_tcp_path";
  marker.type = visualization_msgs::Marker::LINE_STRIP;
  marker.action = visualization_msgs::Marker::ADD;
  marker.pose.orientation.w = 1.0;
  marker.scale.x = 0.005;
  marker.color.g = 0.8f;
  marker.color.b = 0.2f;
  marker.color.a = 1.0f;
  for (const auto& segment : result.segments) {
    for (const auto& point : segment.trajectory) {
      marker.points.push_back(
          ros_conversions::toPoseMsg(arm_.kinematics->forward(point.positions)).position);
    }
  }
  tcp_path_pub_.publish(marker);
}

Status ArmPlannerNode::execute(const PickPlaceResult& result,
                               const std::function<bool()>& preempted) {
  // Everything the plan needs must answer before the arm moves.
  if (!controller_->waitForServer(ros::Duration(controller_wait_s_))) {
    return {Failure::kControllerUnavailable,
            "no FollowJointTrajectory server answers on '" + controller_name_ + "'"};
  }
  for (const auto& segment : result.segments) {
    for (GripperCommand command : {segment.before, segment.after}) {
      if (command == GripperCommand::kNone) continue;
      const std::string& name = gripper_service_names_.at(command);
      if (!ros::service::waitForService(nh_.resolveName(name),
                                        ros::Duration(gripper_wait_s_))) {
        return {Failure::kGripperUnavailable,
                "the gripper service '" + nh_.resolveName(name) + "' does not exist"};
      }
    }
  }
  for (const auto& segment : result.segments) {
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
  const std::string name = nh_.resolveName(gripper_service_names_.at(command));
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

Status ArmPlannerNode::runSegment(const PlannedSegment& segment,
                                  const std::function<bool()>& preempted) {
  shoring_msgs::FollowJointTrajectoryGoal goal;
  goal.trajectory = ros_conversions::toTrajectoryMsg(segment.trajectory, arm_.model->jointNames());
  goal.trajectory.header.stamp = ros::Time::now();
  goal.goal_time_tolerance = ros::Duration(0.5);
  const double duration = segment.trajectory.empty() ? 0.0 : segment.trajectory.back().time_s;
  const ros::WallTime deadline =
      ros::WallTime::now() + ros::WallDuration(duration + controller_wait_s_ + 10.0);
  controller_->sendGoal(goal);
  while (!controller_->waitForResult(ros::Duration(0.05))) {
    if (preempted()) {
      controller_->cancelGoal();
      return {Failure::kPreempted, "cancelled during segment '" + segment.name + "'"};
    }
    if (ros::WallTime::now() > deadline || !ros::ok()) {
      controller_->cancelGoal();
      return {Failure::kExecutionFailed, "segment '" + segment.name +
                                             "' did not finish within its duration + " +
                                             std::to_string(controller_wait_s_ + 10.0) + " s"};
    }
  }
  const auto state = controller_->getState();
  const auto result = controller_->getResult();
  if (state != actionlib::SimpleClientGoalState::SUCCEEDED || !result ||
      result->error_code != shoring_msgs::FollowJointTrajectoryResult::SUCCESSFUL) {
    return {Failure::kExecutionFailed,
            "segment '" + segment.name + "': controller ended in " + state.toString() +
                (result ? " (" + std::to_string(result->error_code) + " " + result->error_string +
                              ")"
                        : "")};
  }
  return Status::success();
}

void ArmPlannerNode::onPickPlace(const shoring_msgs::PlanPickPlaceGoalConstPtr& goal) {
  shoring_msgs::PlanPickPlaceResult result;
  auto finish = [&](const std::string& reason, const std::string& message) {
    result.success = reason.empty();
    result.reason = reason;
    result.message = message;
    if (!reason.empty()) ROS_WARN_STREAM("arm_planner: " << reason << ": " << message);
    if (reason == "preempted") return pick_place_server_->setPreempted(result);
    pick_place_server_->setSucceeded(result);
  };
  const bool pick = goal->operation == shoring_msgs::PlanPickPlaceGoal::PICK;
  if (!pick && goal->operation != shoring_msgs::PlanPickPlaceGoal::PLACE) {
    return finish("invalid_input", "operation must be PICK (0) or PLACE (1)");
  }
  const ros::Time now = ros::Time::now();  // tf at the time of the request
  shoring_msgs::PlanPickPlaceFeedback feedback;
  feedback.stage = "building the collision world";
  pick_place_server_->publishFeedback(feedback);
  std::string error;
  Box block;
  block.id = goal->block_frame.empty() ? "target_block" : goal->block_frame;
  block.size_m = Eigen::Vector3d(goal->block_size_m.x, goal->block_size_m.y, goal->block_size_m.z);
  if (block.size_m.isZero()) {
    std::lock_guard<std::mutex> lock(state_mutex_);
    block.size_m = !pick && held_block_ ? held_block_->size_m : block_size_m_;
  }
  geometry_msgs::Pose identity;
  identity.orientation.w = 1.0;
  const bool located =
      goal->block_frame.empty()
          ? toBase(goal->block_pose.header.frame_id, goal->block_pose.pose, now, block.pose, error)
          : toBase(goal->block_frame, identity, now, block.pose, error);
  if (!located) return finish("tf_lookup_failed", error);
  // The abstract state may list the block to pick among the world's blocks: it is the target.
  std::vector<shoring_msgs::CollisionBox> others;
  for (const auto& msg : goal->world_blocks) {
    Eigen::Isometry3d pose;
    if (pick && toBase(msg.pose.header.frame_id, msg.pose.pose, now, pose, error) &&
        (pose.translation() - block.pose.translation()).norm() < kSameBlockM) {
      continue;
    }
    others.push_back(msg);
  }
  error.clear();
  CollisionWorld world = *arm_.robot_world;
  if (!buildScene(others, goal->obstacles, now, world, error)) {
    return finish(
        error.find("transform") != std::string::npos ? "tf_lookup_failed" : "invalid_input", error);
  }
  JointValues start;
  if (const Status status = startConfiguration(goal->start_positions, start); !status.ok()) {
    return finish(failureName(status.failure), status.message);
  }
  if (pick) {
    Box cleared = planner_->clearedBox(block);
    world.addBox(cleared);
  } else {
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (held_block_) {  // an executed pick: the block in the gripper is the one placed
      Box held = planner_->clearedBox(block);
      held.pose = planner_->nominalGraspInTool();
      world.attachBox(held);
      world.setGripperOpening(std::min(block.size_m.x(), arm_.model->maxGripperOpeningM()));
    }
  }
  feedback.stage = pick ? "planning the pick" : "planning the place";
  pick_place_server_->publishFeedback(feedback);
  PickPlaceResult plan;
  {
    std::lock_guard<std::mutex> lock(planning_mutex_);
    plan =
        pick ? planner_->planPick(world, start, block) : planner_->planPlace(world, start, block);
  }
  result.planning_time_s = plan.planning_time_s;
  if (!plan.success) return finish(failureName(plan.failure), plan.message);
  for (const auto& segment : plan.segments) {
    result.segment_names.push_back(segment.name);
    result.segments.push_back(
        ros_conversions::toTrajectoryMsg(segment.trajectory, arm_.model->jointNames()));
    result.gripper_widths_m.push_back(segment.gripper_width_m);
  }
  result.trajectory = ros_conversions::concatenate(plan.segments, arm_.model->jointNames());
  publish(plan);
  ROS_INFO_STREAM("arm_planner: " << (pick ? "pick" : "place") << " planned in "
                                  << plan.planning_time_s * 1000.0 << " ms, "
                                  << plan.waypointCount() << " waypoints, " << plan.durationS()
                                  << " s");
  if (goal->execute) {
    feedback.stage = "executing";
    pick_place_server_->publishFeedback(feedback);
    const Status status =
        execute(plan, [this] { return pick_place_server_->isPreemptRequested(); });
    if (!status.ok()) return finish(failureName(status.failure), status.message);
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (pick) {
      held_block_ = block;
    } else {
      held_block_.reset();
    }
  }
  finish("", "");
}

void ArmPlannerNode::onMoveTo(const shoring_msgs::MoveArmToGoalConstPtr& goal) {
  shoring_msgs::MoveArmToResult result;
  auto finish = [&](const std::string& reason, const std::string& message) {
    result.success = reason.empty();
    result.reason = reason;
    result.message = message;
    if (!reason.empty()) ROS_WARN_STREAM("arm_planner: " << reason << ": " << message);
    if (reason == "preempted") return move_server_->setPreempted(result);
    move_server_->setSucceeded(result);
  };
  auto named = named_.find(goal->name);
  if (named == named_.end()) {
    std::string known;
    for (const auto& [name, q] : named_) known += (known.empty() ? "" : ", ") + name;
    return finish("invalid_input",
                  "unknown configuration '" + goal->name + "' (known: " + known + ")");
  }
  std::string error;
  CollisionWorld world = *arm_.robot_world;
  if (!buildScene(goal->world_blocks, goal->obstacles, ros::Time::now(), world, error)) {
    return finish("invalid_input", error);
  }
  JointValues start;
  if (const Status status = startConfiguration(goal->start_positions, start); !status.ok()) {
    return finish(failureName(status.failure), status.message);
  }
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (held_block_) {  // an executed pick: the block moves with the gripper
      Box held = planner_->clearedBox(*held_block_);
      held.pose = planner_->nominalGraspInTool();
      world.attachBox(held);
      world.setGripperOpening(std::min(held_block_->size_m.x(), arm_.model->maxGripperOpeningM()));
    }
  }
  PickPlaceResult plan;
  {
    std::lock_guard<std::mutex> lock(planning_mutex_);
    plan = planner_->planMoveTo(world, start, named->second);
  }
  result.planning_time_s = plan.planning_time_s;
  if (!plan.success) return finish(failureName(plan.failure), plan.message);
  result.trajectory = ros_conversions::concatenate(plan.segments, arm_.model->jointNames());
  publish(plan);
  if (goal->execute) {
    const Status status = execute(plan, [this] { return move_server_->isPreemptRequested(); });
    if (!status.ok()) return finish(failureName(status.failure), status.message);
  }
  finish("", "");
}

}  // namespace shoring_arm
