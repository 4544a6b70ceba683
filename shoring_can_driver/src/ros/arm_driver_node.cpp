#include "shoring_can_driver/ros/arm_driver_node.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/package.h>
#include <sensor_msgs/JointState.h>

#include "shoring_common/ros_param.h"

namespace shoring_can_driver {

namespace {
std::map<std::string, double> tolerances(const std::vector<shoring_msgs::JointTolerance>& list) {
  std::map<std::string, double> out;
  for (const auto& t : list) out[t.name] = t.position;
  return out;
}
}  // namespace

ArmDriverNode::ArmDriverNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh) {
  config_ = ros_glue::busConfigParameter(pnh_, "lwa4p_bus.yaml");
  ros_glue::applyBusOverrides(pnh_, config_);
  // Limits are a safety matter: never wider than the URDF's (the set-points are clamped to them).
  ros_glue::checkUrdfLimits(nh_, pnh_, config_, sameNameJoints(config_));
  const double sim_speed_factor =
      shoring_common::numberParam(pnh_, "sim_speed_factor", 1.5, 0.1, 100);
  TrajectoryDefaults defaults;
  // < 0: no check (control_msgs' JointTolerance)
  defaults.goal_tolerance_rad =
      shoring_common::numberParam(pnh_, "goal_tolerance_rad", defaults.goal_tolerance_rad, -1, 10);
  defaults.goal_time_tolerance_s = shoring_common::numberParam(
      pnh_, "goal_time_tolerance_s", defaults.goal_time_tolerance_s, -1, 3600);
  defaults.path_tolerance_rad =
      shoring_common::numberParam(pnh_, "path_tolerance_rad", defaults.path_tolerance_rad, -1, 10);
  const double rate = shoring_common::numberParam(
      pnh_, "publish_rate_hz", 1000.0 / double(config_.sync_period.count()), 0.1, 1000);
  const shoring_common::BusUri bus = ros_glue::busParameter(pnh_, "virtual:arm");
  if (shoring_common::typedParam<bool>(pnh_, "simulate", false)) {
    if (!bus.isVirtual()) {
      throw CanError("~simulate needs a virtual bus, ~bus is '" + bus.str() + "'");
    }
    sims_ = std::make_unique<SimulatedChain>(VirtualBus::get(bus.name), config_, sim_speed_factor);
    sims_->powerOn();
    sim_services_ = std::make_unique<ros_glue::SimulationServices>(pnh_, *sims_, config_);
    ROS_INFO("arm_driver: %zu simulated joints on %s", sims_->size(), bus.str().c_str());
  }
  transport_ = ros_glue::openBus(pnh_, bus);
  master_ = std::make_unique<CanopenMaster>(*transport_);
  chain_ = std::make_unique<DriveChain>(*master_, config_);
  executor_ = std::make_unique<TrajectoryExecutor>(*chain_, defaults);
  master_->start();
  if (!transport_->canTransmit()) {
    chain_->listen();
    ROS_INFO("arm_driver: %s is listen-only: publishing the recorded joint states",
             transport_->name().c_str());
  } else if (shoring_common::typedParam<bool>(pnh_, "auto_init", true)) {
    boot_ = std::make_unique<ros_glue::BootRetry>(nh_, pnh_, *chain_, "arm_driver");
  }
  services_ = std::make_unique<ros_glue::ChainServices>(pnh_, *chain_);
  joint_states_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  diagnostics_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  server_ = std::make_unique<Server>(
      pnh_, "follow_joint_trajectory", [this](GoalHandle g) { onGoal(g); },
      [this](GoalHandle g) { onCancel(g); }, false);
  server_->start();
  update_timer_ = nh_.createTimer(ros::Duration(1.0 / rate), &ArmDriverNode::update, this);
  diagnostics_timer_ =
      nh_.createTimer(ros::Duration(1.0), &ArmDriverNode::publishDiagnostics, this);
}

ArmDriverNode::~ArmDriverNode() {
  update_timer_.stop();
  if (master_) master_->stop();
}

void ArmDriverNode::onGoal(GoalHandle handle) {
  const auto& goal = *handle.getGoal();
  shoring_msgs::FollowJointTrajectoryResult result;
  TrajectoryGoal g;
  g.joint_names = goal.trajectory.joint_names;
  for (const auto& p : goal.trajectory.points) {
    g.points.push_back({p.positions, p.velocities, p.time_from_start.toSec()});
  }
  g.path_tolerance_rad = tolerances(goal.path_tolerance);
  g.goal_tolerance_rad = tolerances(goal.goal_tolerance);
  g.goal_time_tolerance_s = goal.goal_time_tolerance.toSec();
  const ros::Time stamp = goal.trajectory.header.stamp;
  if (!stamp.isZero()) {
    const double end_s = g.points.empty() ? 0.0 : g.points.back().time_from_start_s;
    const double delay_s = (stamp - ros::Time::now()).toSec();
    if (delay_s + end_s < 0) {
      result.error_code = shoring_msgs::FollowJointTrajectoryResult::OLD_HEADER_TIMESTAMP;
      result.error_string = "the trajectory ended " + std::to_string(-(delay_s + end_s)) +
                            " s ago (header.stamp is too old)";
      handle.setRejected(result, result.error_string);
      return;
    }
    g.start_time = std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(delay_s));
  }
  TrajectoryError error;
  std::string message;
  std::lock_guard<std::mutex> lock(goal_mutex_);
  const uint64_t id = executor_->start(g, &error, &message);
  if (id == 0) {
    result.error_code = int32_t(error);
    result.error_string = message;
    ROS_WARN("arm_driver: trajectory rejected: %s", message.c_str());
    handle.setRejected(result, message);
    return;
  }
  if (active_) {
    shoring_msgs::FollowJointTrajectoryResult preempted;
    preempted.error_string = "preempted by a new goal";
    active_->setCanceled(preempted, preempted.error_string);
  }
  handle.setAccepted();
  active_ = handle;
  active_id_ = id;
}

void ArmDriverNode::onCancel(GoalHandle handle) {
  std::lock_guard<std::mutex> lock(goal_mutex_);
  if (!active_ || !(*active_ == handle)) return;
  executor_->cancel(active_id_);
  shoring_msgs::FollowJointTrajectoryResult result;
  result.error_string = "canceled; the arm holds its position";
  active_->setCanceled(result, result.error_string);
  active_.reset();
}

void ArmDriverNode::update(const ros::TimerEvent&) {
  sensor_msgs::JointState js;
  js.header.stamp = ros::Time::now();
  bool complete = true;
  for (const JointReading& r : chain_->readings()) {
    complete = complete && r.has_feedback;
    js.name.push_back(r.name);
    js.position.push_back(r.position_rad);
    js.velocity.push_back(r.velocity_rad_s);
  }
  if (complete) joint_states_.publish(js);  // publish only complete states

  std::lock_guard<std::mutex> lock(goal_mutex_);
  if (!active_) return;
  const TrajectoryStatus s = executor_->status();
  if (s.goal_id != active_id_) return;
  using Phase = TrajectoryStatus::Phase;
  if (s.phase == Phase::kActive) {
    shoring_msgs::FollowJointTrajectoryFeedback fb;
    fb.header.stamp = js.header.stamp;
    fb.joint_names = s.joint_names;
    fb.desired.positions = s.desired;
    fb.desired.velocities = s.desired_velocity;
    fb.actual.positions = s.actual;
    fb.error.positions = s.error_rad;
    fb.desired.time_from_start = fb.actual.time_from_start = fb.error.time_from_start =
        ros::Duration(std::max(0.0, s.time_s));
    active_->publishFeedback(fb);
    return;
  }
  shoring_msgs::FollowJointTrajectoryResult result;
  result.error_code = int32_t(s.error);
  result.error_string = s.message;
  if (s.phase == Phase::kSucceeded) {
    active_->setSucceeded(result);
  } else if (s.phase == Phase::kAborted) {
    ROS_ERROR("arm_driver: trajectory aborted: %s", s.message.c_str());
    active_->setAborted(result, s.message);
  } else {
    active_->setCanceled(result, s.message);
  }
  active_.reset();
}

void ArmDriverNode::publishDiagnostics(const ros::TimerEvent&) {
  diagnostics_.publish(ros_glue::chainDiagnostics(ros::this_node::getName(), *chain_, *master_));
}

}  // namespace shoring_can_driver
