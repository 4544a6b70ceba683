#include "shoring_can_driver/ros/gripper_driver_node.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <sensor_msgs/JointState.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "shoring_common/ros_param.h"

namespace shoring_can_driver {

GripperDriverNode::GripperDriverNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
    : nh_(nh), pnh_(pnh) {
  using shoring_common::numberParam;
  const auto [command_id, reply_id] =
      ros_glue::canIdParameters(pnh_, "command_can_id", "reply_can_id");
  // The WSG 50's stroke is 110 mm and its rating 80 N (the simulator's limits).
  wsg::GripperLimits limits;
  limits.max_force_n = numberParam(pnh_, "max_force_n", limits.max_force_n, 1.0, 80.0);
  limits.open_width_mm = numberParam(pnh_, "open_width_mm", limits.open_width_mm, 0.0, 110.0);
  limits.closed_width_mm = numberParam(pnh_, "closed_width_mm", limits.closed_width_mm, 0.0, 110.0);
  limits.speed_mm_s = numberParam(pnh_, "speed_mm_s", limits.speed_mm_s, 0.1, 420.0);
  if (!(limits.closed_width_mm < limits.open_width_mm)) {
    throw std::invalid_argument("~closed_width_mm must be below ~open_width_mm");
  }
  const double publish_rate_hz = numberParam(pnh_, "publish_rate_hz", 10.0, 0.1, 1000.0);
  const double part_width_mm = numberParam(pnh_, "sim_part_width_mm", 80.0, 0.0, 110.0);
  numberParam(pnh_, "grasp_force_n", limits.max_force_n, 1.0, limits.max_force_n);
  home_timeout_s_ = numberParam(pnh_, "home_timeout_s", 10.0, 0.1, 600.0);
  home_retry_s_ = numberParam(pnh_, "home_retry_s", 1.0, 0.0, 3600.0);
  home_retry_max_s_ = numberParam(pnh_, "home_retry_max_s", 30.0, home_retry_s_, 3600.0);
  // The URDF's two prismatic fingers; each moves half the opening width.
  finger_joints_ = {shoring_common::typedParam<std::string>(pnh_, "left_finger_joint",
                                                            "gripper_finger_left_joint"),
                    shoring_common::typedParam<std::string>(pnh_, "right_finger_joint",
                                                            "gripper_finger_right_joint")};
  if (pnh_.hasParam("joint_name")) {
    ROS_WARN(
        "gripper_driver: ~joint_name is no longer read: the fingers are "
        "~left_finger_joint (%s) and ~right_finger_joint (%s)",
        finger_joints_[0].c_str(), finger_joints_[1].c_str());
  }
  const shoring_common::BusUri bus = ros_glue::busParameter(pnh_, "virtual:gripper");
  if (shoring_common::typedParam<bool>(pnh_, "simulate", false)) {
    if (!bus.isVirtual())
      throw CanError("~simulate needs a virtual bus, ~bus is '" + bus.str() + "'");
    sim_ = std::make_unique<SimWsgGripper>(VirtualBus::get(bus.name), command_id, reply_id);
    // Fault injection for tests: the first ~sim_homing_failures homings fail, "blocked"
    // (E_AXIS_BLOCKED) or "silent" (no reply, as a gripper gone from the bus).
    const int failures = shoring_common::integerParam(pnh_, "sim_homing_failures", 0, 0, 1000000);
    const std::string fault =
        shoring_common::typedParam<std::string>(pnh_, "sim_homing_fault", "blocked");
    if (fault != "blocked" && fault != "silent")
      throw CanError(pnh_.resolveName("sim_homing_fault") + " is '" + fault +
                     "': give blocked or silent");
    sim_->failHomings(failures, fault == "silent" ? wsg::E_TIMEOUT : wsg::E_AXIS_BLOCKED);
    sim_runner_.add([this](SimulationRunner::Clock::time_point now) { sim_->tick(now); });
    sim_runner_.start();
    auto add_sim = [&](const char* name, std::function<std::string()> action) {
      services_.push_back(
          pnh_.advertiseService<Request, Response>(name, [action](Request&, Response& res) {
            res.success = true;
            res.message = action();
            return true;
          }));
    };
    add_sim("sim/insert_part", [this, part_width_mm] {
      const double w = part_width_mm;
      sim_->setPart(w);
      return "simulated part of " + std::to_string(w) + " mm between the fingers";
    });
    add_sim("sim/remove_part", [this] {
      sim_->setPart(std::nullopt);
      return std::string("no part between the fingers");
    });
  }
  transport_ = ros_glue::openBus(pnh_, bus);
  master_ = std::make_unique<CanopenMaster>(*transport_);
  gripper_ = std::make_unique<wsg::WsgGripper>(*master_, command_id, reply_id, limits);
  master_->start();
  auto add = [&](const char* name, std::function<std::string()> action) {
    services_.push_back(pnh_.advertiseService<Request, Response>(
        name, [this, name, action](Request&, Response& res) { return run(name, action, res); }));
  };
  add("home", [this] {
    gripper_->homing(std::chrono::milliseconds(long(home_timeout_s_ * 1000)));
    homed_ = true;
    std::lock_guard<std::mutex> state(state_mutex_);
    homing_failures_ = 0;
    homing_error_.clear();
    return std::string("homed");
  });
  add("open", [this] {
    gripper_->open();
    return "open at " + std::to_string(gripper_->openingWidthMm()) + " mm";
  });
  add("close", [this] {
    const bool part = gripper_->close();
    return std::string(part ? "holding a part" : "closed, no part found") + " at " +
           std::to_string(gripper_->openingWidthMm()) + " mm";
  });
  add("grasp", [this] {
    // read at each call (the force for the next part); checked, a bad one fails the grasp
    const double force = numberParam(pnh_, "grasp_force_n", gripper_->limits().max_force_n, 1.0,
                                     gripper_->limits().max_force_n);
    if (!gripper_->graspWithForce(force)) throw std::runtime_error("no part between the fingers");
    return "holding a part with " + std::to_string(gripper_->forceN()) + " N at " +
           std::to_string(gripper_->openingWidthMm()) + " mm";
  });
  add("stop", [this] {
    gripper_->stop();
    return std::string("stopped");
  });
  joint_states_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  diagnostics_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  if (shoring_common::typedParam<bool>(pnh_, "home_on_start", true) && !home() &&
      home_retry_s_ > 0.0) {
    homing_thread_ = std::thread([this] { retryHoming(); });
  } else if (!homed_) {
    std::lock_guard<std::mutex> state(state_mutex_);
    if (homing_error_.empty()) homing_error_ = "~home_on_start is false: call ~home";
  }
  poll_timer_ =
      nh_.createTimer(ros::Duration(1.0 / publish_rate_hz), &GripperDriverNode::poll, this);
}

GripperDriverNode::~GripperDriverNode() {
  {
    std::lock_guard<std::mutex> lock(stop_mutex_);
    stopping_ = true;
  }
  stop_cv_.notify_all();
  if (homing_thread_.joinable()) homing_thread_.join();
  poll_timer_.stop();
  if (master_) master_->stop();
  sim_runner_.stop();
}

bool GripperDriverNode::home() {
  std::lock_guard<std::mutex> lock(command_mutex_);
  if (homed_) return true;  // through ~home meanwhile
  try {
    gripper_->homing(std::chrono::milliseconds(long(home_timeout_s_ * 1000)));
    homed_ = true;
    std::lock_guard<std::mutex> state(state_mutex_);
    if (homing_failures_ > 0)
      ROS_INFO("gripper_driver: homed after %d failed attempts", homing_failures_);
    else
      ROS_INFO("gripper_driver: homed");
    homing_failures_ = 0;
    homing_error_.clear();
    return true;
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> state(state_mutex_);
    ++homing_failures_;
    // ~home_retry_s, doubled per failure after the first, at most ~home_retry_max_s.
    next_homing_s_ = std::min(home_retry_max_s_,
                              home_retry_s_ * std::pow(2.0, std::min(homing_failures_ - 1, 30)));
    std::ostringstream text;
    text << "not homed: attempt " << homing_failures_ << " failed: " << e.what();
    if (home_retry_s_ > 0.0)
      text << "; next attempt in " << next_homing_s_ << " s";
    else
      text << "; ~home_retry_s is 0: call ~home";
    homing_error_ = text.str();
    ROS_ERROR("gripper_driver: %s", homing_error_.c_str());
    return false;
  }
}

void GripperDriverNode::retryHoming() {
  while (!homed_) {
    double delay_s;
    {
      std::lock_guard<std::mutex> state(state_mutex_);
      delay_s = next_homing_s_;
    }
    std::unique_lock<std::mutex> lock(stop_mutex_);
    if (stop_cv_.wait_for(lock, std::chrono::duration<double>(delay_s),
                          [this] { return stopping_; }))
      return;
    lock.unlock();
    home();
  }
}

bool GripperDriverNode::run(const char* what, const std::function<std::string()>& action,
                            Response& res) {
  std::lock_guard<std::mutex> lock(command_mutex_);
  try {
    res.message = action();
    res.success = true;
    std::lock_guard<std::mutex> state(state_mutex_);
    last_error_.clear();
    ROS_INFO("gripper_driver: %s: %s", what, res.message.c_str());
  } catch (const std::exception& e) {
    res.success = false;
    res.message = std::string(what) + " failed: " + e.what();
    std::lock_guard<std::mutex> state(state_mutex_);
    last_error_ = res.message;
    ROS_ERROR("gripper_driver: %s", res.message.c_str());
  }
  return true;
}

void GripperDriverNode::poll(const ros::TimerEvent&) {
  std::unique_lock<std::mutex> busy(command_mutex_, std::try_to_lock);
  if (busy.owns_lock()) {
    try {
      const double width = gripper_->openingWidthMm();
      const double force = gripper_->forceN();
      const std::string grasping = wsg::graspingStateName(gripper_->graspingState());
      std::lock_guard<std::mutex> state(state_mutex_);
      width_mm_ = width;
      force_n_ = force;
      grasping_ = grasping;
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> state(state_mutex_);
      last_error_ = e.what();
    }
  }
  sensor_msgs::JointState js;
  diagnostic_msgs::DiagnosticArray diag;
  {
    std::lock_guard<std::mutex> state(state_mutex_);
    js.header.stamp = ros::Time::now();
    js.name = finger_joints_;
    const double finger_m = width_mm_ / 2000.0;  // each finger's travel from the middle, m
    js.position = {finger_m, finger_m};
    js.effort = {force_n_, force_n_};  // grip force (N) on each finger
    diagnostic_msgs::DiagnosticStatus s;
    s.name = ros::this_node::getName() + ": WSG gripper";
    s.hardware_id = transport_->name();
    // Not homed outranks a failed command: nothing moves until homing succeeds.
    const std::string& error = !homed_ ? homing_error_ : last_error_;
    s.level = error.empty() ? diagnostic_msgs::DiagnosticStatus::OK
                            : diagnostic_msgs::DiagnosticStatus::ERROR;
    s.message = error.empty() ? grasping_ : error;
    diagnostic_msgs::KeyValue kv;
    kv.key = "homed";
    kv.value = homed_ ? "true" : "false";
    s.values.push_back(kv);
    kv.key = "homing_failures";
    kv.value = std::to_string(homing_failures_);
    s.values.push_back(kv);
    kv.key = "width_mm";
    kv.value = std::to_string(width_mm_);
    s.values.push_back(kv);
    kv.key = "force_n";
    kv.value = std::to_string(force_n_);
    s.values.push_back(kv);
    diag.header.stamp = js.header.stamp;
    diag.status.push_back(s);
  }
  joint_states_.publish(js);
  diagnostics_.publish(diag);
}

}  // namespace shoring_can_driver
