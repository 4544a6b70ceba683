#include "shoring_lms100/ros/lms100_node.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <sensor_msgs/LaserScan.h>

#include <stdexcept>

#include "shoring_common/ros_param.h"

namespace shoring_lms100 {

namespace {

diagnostic_msgs::KeyValue keyValue(const std::string& key, const std::string& value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  kv.value = value;
  return kv;
}

}  // namespace

Lms100Node::Lms100Node(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
  if (!pnh.getParam("host", options_.host) || options_.host.empty()) {
    throw std::invalid_argument(pnh.resolveName("host") +
                                " is required: the scanner's address (no default)");
  }
  // read as a number: roscpp would round 2111.7 into an int without a word
  options_.port = shoring_common::integerParam<uint16_t>(pnh, "port", 2111, 1, 65535);
  // a parameter that holds the port, read before every connect (the simulator's bound_port)
  port_param_ = shoring_common::typedParam(pnh, "port_param", "");
  frame_id_ = shoring_common::typedParam(pnh, "frame_id", "laser_link");
  if (frame_id_.empty()) throw std::invalid_argument(pnh.resolveName("frame_id") + " is empty");
  limits_.range_min_m = shoring_common::numberParam(pnh, "range_min_m", 0.05, 0.0, 100.0);
  limits_.range_max_m = shoring_common::numberParam(pnh, "range_max_m", 20.0, 0.0, 100.0);
  if (!(limits_.range_min_m < limits_.range_max_m)) {
    throw std::invalid_argument(pnh.resolveName("range_min_m") + " must be below " +
                                pnh.resolveName("range_max_m"));
  }
  const std::string echo = shoring_common::typedParam(pnh, "echo", "first");
  try {
    limits_.echo = parseEcho(echo);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(pnh.resolveName("echo") + ": " + e.what());
  }
  options_.reconnect_delay_s =
      shoring_common::numberParam(pnh, "reconnect_delay_s", 1.0, 0.01, 3600.0);
  options_.connect_timeout_s =
      shoring_common::numberParam(pnh, "connect_timeout_s", 3.0, 0.01, 3600.0);
  options_.reply_timeout_s = shoring_common::numberParam(pnh, "reply_timeout_s", 2.0, 0.01, 3600.0);
  options_.scan_timeout_s = shoring_common::numberParam(pnh, "scan_timeout_s", 1.0, 0.01, 3600.0);
  options_.ready_timeout_s =
      shoring_common::numberParam(pnh, "ready_timeout_s", 10.0, 0.01, 3600.0);

  scan_pub_ = nh.advertise<sensor_msgs::LaserScan>("scan", 10);
  diagnostics_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5);
  driver_ = std::make_unique<Lms100Driver>(transport_, options_);
  if (!port_param_.empty()) {
    const std::string name = nh.resolveName(port_param_);
    driver_->setPortProvider([name]() -> uint16_t {
      int value = 0;
      if (!ros::param::get(name, value)) throw std::runtime_error(name + " is not set yet");
      if (value < 1 || value > 65535) {
        throw std::runtime_error(name + " is " + std::to_string(value) + ", not 1..65535");
      }
      return static_cast<uint16_t>(value);
    });
  }
  driver_->setScanCallback([this](const ScanTelegram& telegram, const ScanConfig& config) {
    publishScan(telegram, config);
  });
  diagnostics_timer_ = nh.createTimer(ros::Duration(1.0), &Lms100Node::publishDiagnostics, this);
  ROS_INFO(
      "%s: LMS100 at %s:%s, frame %s, ranges %.2f-%.2f m", ros::this_node::getName().c_str(),
      options_.host.c_str(),
      port_param_.empty() ? std::to_string(options_.port).c_str() : ("$" + port_param_).c_str(),
      frame_id_.c_str(), limits_.range_min_m, limits_.range_max_m);
  thread_ = std::thread([this] { driver_->run(); });
}

Lms100Node::~Lms100Node() {
  driver_->stop();
  if (thread_.joinable()) thread_.join();
}

void Lms100Node::publishScan(const ScanTelegram& telegram, const ScanConfig& config) {
  LaserScanData data;
  try {
    data = toLaserScan(telegram, config, limits_);
  } catch (const ParseError& e) {
    std::lock_guard<std::mutex> lock(warn_mutex_);
    if ((ros::WallTime::now() - last_warn_).toSec() > 5.0) {
      ROS_WARN("%s: skipped a scan: %s", ros::this_node::getName().c_str(), e.what());
      last_warn_ = ros::WallTime::now();
    }
    return;
  }
  sensor_msgs::LaserScan msg;
  msg.header.stamp = ros::Time::now();
  msg.header.frame_id = frame_id_;
  msg.angle_min = static_cast<float>(data.angle_min_rad);
  msg.angle_max = static_cast<float>(data.angle_max_rad);
  msg.angle_increment = static_cast<float>(data.angle_increment_rad);
  msg.time_increment = static_cast<float>(data.time_increment_s);
  msg.scan_time = static_cast<float>(data.scan_time_s);
  msg.range_min = static_cast<float>(data.range_min_m);
  msg.range_max = static_cast<float>(data.range_max_m);
  msg.ranges = std::move(data.ranges_m);
  msg.intensities = std::move(data.intensities);
  scan_pub_.publish(msg);
}

void Lms100Node::publishDiagnostics(const ros::TimerEvent&) {
  const DriverStatus status = driver_->status();
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  diagnostic_msgs::DiagnosticStatus s;
  s.name = ros::this_node::getName() + ": laser";
  s.hardware_id = "LMS100 " + options_.host + ":" + std::to_string(options_.port);
  const bool streaming = status.state == DriverState::kStreaming;
  s.level = streaming ? (status.counters.malformed > 0 ? diagnostic_msgs::DiagnosticStatus::WARN
                                                       : diagnostic_msgs::DiagnosticStatus::OK)
                      : diagnostic_msgs::DiagnosticStatus::ERROR;
  s.message = driverStateName(status.state);
  s.values.push_back(keyValue("state", driverStateName(status.state)));
  s.values.push_back(keyValue("last_error", status.last_error_message.empty()
                                                ? std::string("none")
                                                : status.last_error_message));
  s.values.push_back(keyValue("last_malformed", status.last_malformed));
  s.values.push_back(keyValue("scans", std::to_string(status.counters.scans)));
  s.values.push_back(keyValue("malformed", std::to_string(status.counters.malformed)));
  s.values.push_back(keyValue("sessions", std::to_string(status.counters.sessions)));
  s.values.push_back(keyValue("failures", std::to_string(status.counters.failures)));
  s.values.push_back(keyValue("frequency_hz", std::to_string(status.config.frequencyHz())));
  s.values.push_back(keyValue("resolution_deg", std::to_string(status.config.resolutionDeg())));
  array.status.push_back(s);
  diagnostics_pub_.publish(array);
}

}  // namespace shoring_lms100
