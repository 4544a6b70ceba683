// ROS glue shared by the driver nodes: the library's log hook bridged to rosout, the bus
// opened from the ~bus parameter, the chain's services and diagnostics.
#pragma once

#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <memory>
#include <string>

#include "shoring_can_driver/canopen_master.h"
#include "shoring_can_driver/drive_chain.h"
#include "shoring_can_driver/joint_limits.h"
#include "shoring_can_driver/simulated_chain.h"
#include "shoring_can_driver/transport.h"
#include "shoring_common/bus_uri.h"

namespace shoring_can_driver {
namespace ros_glue {

// Sends the library's messages to rosout (logger "ros.shoring_can_driver").
void bridgeLogging();

// ~bus ("socketcan:can0", "virtual:NAME", "udp:PORT/NAME", "replay:FILE"), parsed once;
// throws CanError naming the parameter.
shoring_common::BusUri busParameter(ros::NodeHandle& private_nh, const std::string& default_bus);

// Opens the bus, with ~record (candump log path) and ~replay_speed. Throws CanError naming the
// bad parameter.
std::unique_ptr<CanTransport> openBus(ros::NodeHandle& private_nh,
                                      const shoring_common::BusUri& bus);

// ~heartbeat_timeout_factor, when set, replaces the bus configuration's (finite, 1..1000;
// std::invalid_argument naming the parameter otherwise): how many producer periods without a
// heartbeat make a drive lost, and how long the drives wait for the master's.
void applyBusOverrides(ros::NodeHandle& private_nh, BusConfig& config);

// The gripper's command and reply CAN identifiers, ~<command_name> (default 0x300) and
// ~<reply_name> (0x301): 11-bit integers (std::invalid_argument naming the parameter
// otherwise) and two different ones (CanError otherwise).
struct CanIdPair {
  uint32_t command, reply;
};
CanIdPair canIdParameters(const ros::NodeHandle& private_nh, const std::string& command_name,
                          const std::string& reply_name);

// The bus configuration of ~bus_config (default: config/<default_file> of this package);
// CanError naming the parameter and the file's fault.
BusConfig busConfigParameter(ros::NodeHandle& private_nh, const std::string& default_file);

// Refuses (CanError) a configuration whose joint limits are wider than the URDF's: the URDF
// is the robot_description parameter, or else the file ~urdf_path (default:
// shoring_description's urdf/shoring_robot.urdf).
void checkUrdfLimits(ros::NodeHandle& nh, ros::NodeHandle& private_nh, const BusConfig& config,
                     const DriveJoints& drive_joints);

// init / recover / halt / shutdown (std_srvs/Trigger) of a chain, advertised under `nh`.
class ChainServices {
 public:
  ChainServices(ros::NodeHandle& nh, DriveChain& chain);

 private:
  using Request = std_srvs::Trigger::Request;
  using Response = std_srvs::Trigger::Response;
  bool run(const char* what, const std::function<void()>& action, Response& res);
  DriveChain& chain_;
  std::vector<ros::ServiceServer> servers_;
};

// Boots a chain at start; if the drives do not answer yet (powered later), retries the boot
// every ~init_retry_period_s (0: never) until it succeeds, or until the chain has been
// initialized or has faulted otherwise (through the services). A fault once running is not
// retried: that needs ~recover.
class BootRetry {
 public:
  BootRetry(ros::NodeHandle& nh, ros::NodeHandle& private_nh, DriveChain& chain,
            std::string node_name);

 private:
  void retry(const ros::TimerEvent&);
  DriveChain& chain_;
  std::string node_name_;
  ros::Timer timer_;
  bool pending_ = false;
};

// One DiagnosticStatus for the bus and one per drive.
diagnostic_msgs::DiagnosticArray chainDiagnostics(const std::string& node_name,
                                                  const DriveChain& chain,
                                                  const CanopenMaster& master);

// In simulation mode: ~sim/<drive>/fault (EMCY 0x8611, Fault) and ~sim/<drive>/disconnect
// (silence the drive, heartbeat lost) services.
class SimulationServices {
 public:
  SimulationServices(ros::NodeHandle& private_nh, SimulatedChain& sims, const BusConfig& config);

 private:
  std::vector<ros::ServiceServer> servers_;
};

}  // namespace ros_glue
}  // namespace shoring_can_driver
