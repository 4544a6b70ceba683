// device_simulator: simulated CANopen drives (from a bus configuration) and optionally a WSG
// gripper, on any bus (~bus: udp:PORT/NAME, socketcan:vcan0, ...), so the drivers run against
// them as separate nodes, exactly as against the hardware.
#pragma once

#include <ros/ros.h>

#include <memory>

#include "shoring_can_driver/bus_bridge.h"
#include "shoring_can_driver/ros/common.h"
#include "shoring_can_driver/sim_wsg_gripper.h"

namespace shoring_can_driver {

class DeviceSimulatorNode {
 public:
  DeviceSimulatorNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);
  ~DeviceSimulatorNode();

 private:
  ros::NodeHandle pnh_;
  std::shared_ptr<VirtualBus> internal_;
  std::unique_ptr<CanTransport> outside_;
  std::unique_ptr<BusBridge> bridge_;
  BusConfig config_;
  std::unique_ptr<SimulatedChain> drives_;
  std::unique_ptr<SimWsgGripper> gripper_;
  SimulationRunner gripper_runner_;
  std::unique_ptr<ros_glue::SimulationServices> drive_services_;
  std::vector<ros::ServiceServer> gripper_services_;
};

}  // namespace shoring_can_driver
