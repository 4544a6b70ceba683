#include "shoring_can_driver/ros/device_simulator_node.h"

#include <std_srvs/Trigger.h>

#include "shoring_can_driver/candump_log.h"

namespace shoring_can_driver {

DeviceSimulatorNode::DeviceSimulatorNode(ros::NodeHandle&, ros::NodeHandle& pnh) : pnh_(pnh) {
  if (!pnh_.hasParam("bus")) throw CanError("~bus is required (e.g. udp:47000/arm)");
  const shoring_common::BusUri bus = ros_glue::busParameter(pnh_, "");
  if (bus.isVirtual()) {
    throw CanError("~bus '" + bus.str() + "' is in-process: use the drivers' ~simulate instead");
  }
  internal_ = std::make_shared<VirtualBus>(ros::this_node::getName());
  outside_ = makeTransport(bus);
  bridge_ = std::make_unique<BusBridge>(internal_, *outside_);
  bridge_->start();
  const std::string config_path = pnh_.param<std::string>("bus_config", "");
  if (!config_path.empty()) {
    config_ = loadBusConfig(config_path);
    drives_ =
        std::make_unique<SimulatedChain>(internal_, config_, pnh_.param("sim_speed_factor", 1.5));
    drive_services_ = std::make_unique<ros_glue::SimulationServices>(pnh_, *drives_, config_);
    drives_->powerOn();
    ROS_INFO("device_simulator: %zu simulated drives of %s on %s", drives_->size(),
             config_path.c_str(), outside_->name().c_str());
  }
  if (pnh_.param("gripper", false)) {
    gripper_ = std::make_unique<SimWsgGripper>(
        internal_, uint32_t(pnh_.param("gripper_command_can_id", 0x300)),
        uint32_t(pnh_.param("gripper_reply_can_id", 0x301)));
    gripper_runner_.add([this](SimulationRunner::Clock::time_point now) { gripper_->tick(now); });
    gripper_runner_.start();
    using Req = std_srvs::Trigger::Request;
    using Res = std_srvs::Trigger::Response;
    gripper_services_.push_back(
        pnh_.advertiseService<Req, Res>("sim/insert_part", [this](Req&, Res& res) {
          gripper_->setPart(pnh_.param("sim_part_width_mm", 80.0));
          res.success = true;
          return true;
        }));
    gripper_services_.push_back(
        pnh_.advertiseService<Req, Res>("sim/remove_part", [this](Req&, Res& res) {
          gripper_->setPart(std::nullopt);
          res.success = true;
          return true;
        }));
    ROS_INFO("device_simulator: simulated WSG gripper on %s", outside_->name().c_str());
  }
  if (!drives_ && !gripper_)
    ROS_WARN("device_simulator: nothing to simulate (~bus_config, ~gripper)");
}

DeviceSimulatorNode::~DeviceSimulatorNode() {
  gripper_runner_.stop();
  if (bridge_) bridge_->stop();
}

}  // namespace shoring_can_driver
