#include "shoring_can_driver/ros/gripper_driver_node.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <sensor_msgs/JointState.h>

#include <sstream>

namespace shoring_can_driver {

GripperDriverNode::GripperDriverNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
    : nh_(nh), pnh_(pnh) {
  const uint32_t command_id = uint32_t(pnh_.param("command_can_id", 0x300));
  const uint32_t reply_id = uint32_t(pnh_.param("reply_can_id", 0x301));
  wsg::GripperLimits limits;
  limits.max_force_n = pnh_.param("max_force_n", limits.max_force_n);
  limits.open_width_mm = pnh_.param("open_width_mm", limits.open_width_mm);
  limits.closed_width_mm = pnh_.param("closed_width_mm", limits.closed_width_mm);
  limits.speed_mm_s = pnh_.param("speed_mm_s", limits.speed_mm_s);
  if (!(limits.closed_width_mm < limits.open_width_mm)) {
    throw std::invalid_argument("~closed_width_mm must be below ~open_width_mm");
  }
  // The URDF's two prismatic fingers; each moves half the opening width.
  finger_joints_ = {pnh_.param<std::string>("left_finger_joint", "gripper_finger_left_joint"),
                    pnh_.param<std::string>("right_finger_joint", "gripper_finger_right_joint")};
  if (pnh_.hasParam("joint_name")) {
    ROS_WARN(
        "gripper_driver: ~joint_name is no longer read: the fingers are "
        "~left_finger_joint (%s) and ~right_finger_joint (%s)",
        finger_joints_[0].c_str(), finger_joints_[1].c_str());
  }
  const shoring_common::BusUri bus = ros_glue::busParameter(pnh_, "virtual:gripper");
  if (pnh_.param("simulate", false)) {
    if (!bus.isVirtual())
      throw CanError("~simulate needs a virtual bus, ~bus is '" + bus.str() + "'");
    sim_ = std::make_unique<SimWsgGripper>(VirtualBus::get(bus.name), command_id, reply_id);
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
    add_sim("sim/insert_part", [this] {
      const double w = pnh_.param("sim_part_width_mm", 80.0);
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
    gripper_->homing();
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
    const double force = pnh_.param("grasp_force_n", gripper_->limits().max_force_n);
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
  if (pnh_.param("home_on_start", true)) {
    try {
      std::lock_guard<std::mutex> lock(command_mutex_);
      gripper_->homing();
      ROS_INFO("gripper_driver: homed");
    } catch (const std::exception& e) {
      last_error_ = e.what();
      ROS_ERROR("gripper_driver: %s (call ~home to retry)", e.what());
    }
  }
  poll_timer_ = nh_.createTimer(ros::Duration(1.0 / pnh_.param("publish_rate_hz", 10.0)),
                                &GripperDriverNode::poll, this);
}

GripperDriverNode::~GripperDriverNode() {
  poll_timer_.stop();
  if (master_) master_->stop();
  sim_runner_.stop();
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
    s.level = last_error_.empty() ? diagnostic_msgs::DiagnosticStatus::OK
                                  : diagnostic_msgs::DiagnosticStatus::ERROR;
    s.message = last_error_.empty() ? grasping_ : last_error_;
    diagnostic_msgs::KeyValue kv;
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
