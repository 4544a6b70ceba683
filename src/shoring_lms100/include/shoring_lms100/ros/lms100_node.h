// ROS glue of the lms100 node: parameters in, LaserScan and diagnostics out; the session runs
// in the library (Lms100Driver) on a thread of its own.
#pragma once

#include <ros/ros.h>

#include <memory>
#include <thread>

#include "shoring_lms100/driver.h"
#include "shoring_lms100/laser_scan.h"
#include "shoring_lms100/transport.h"

namespace shoring_lms100 {

class Lms100Node {
 public:
  // Throws std::invalid_argument naming the parameter that is missing or out of range.
  Lms100Node(ros::NodeHandle& nh, ros::NodeHandle& pnh);
  ~Lms100Node();

 private:
  void publishScan(const ScanTelegram& telegram, const ScanConfig& config);
  void publishDiagnostics(const ros::TimerEvent&);

  std::string frame_id_;
  std::string port_param_;
  ScanLimits limits_;
  DriverOptions options_;
  ros::Publisher scan_pub_;
  ros::Publisher diagnostics_pub_;
  ros::Timer diagnostics_timer_;
  TcpTransport transport_;
  std::unique_ptr<Lms100Driver> driver_;
  std::thread thread_;
  std::mutex warn_mutex_;
  ros::WallTime last_warn_;
};

}  // namespace shoring_lms100
