#include "shoring_can_driver/ros/device_simulator_node.h"

#include <std_srvs/Trigger.h>

#include "shoring_can_driver/candump_log.h"
#include "shoring_common/ros_param.h"

namespace shoring_can_driver {

DeviceSimulatorNode::DeviceSimulatorNode(ros::NodeHandle&, ros::NodeHandle& pnh) : pnh_(pnh) {
  if (!pnh_.hasParam("bus")) throw CanError("~bus is required (e.g. udp:47000/arm)");
  const shoring_common::BusUri bus = ros_glue::busParameter(pnh_, "");
  if (bus.isVirtual()) {
    throw CanError("~bus '" + bus.str() + "' is in-process: use the drivers' ~simulate instead");
  }
  // Every number checked before anything starts, as the drivers check theirs (arm_driver's
  // ~sim_speed_factor range; the gripper's 11-bit ids, two different ones; its stroke).
  const double speed_factor = shoring_common::numberParam(pnh_, "sim_speed_factor", 1.5, 0.1, 100);
  const ros_glue::CanIdPair gripper_ids =
      ros_glue::canIdParameters(pnh_, "gripper_command_can_id", "gripper_reply_can_id");
  const double part_width_mm =
      shoring_common::numberParam(pnh_, "sim_part_width_mm", 80.0, 0.0, 110.0);
  internal_ = std::make_shared<VirtualBus>(ros::this_node::getName());
  outside_ = makeTransport(bus);
  bridge_ = std::make_unique<BusBridge>(internal_, *outside_);
  bridge_->start();
  const std::string config_path = shoring_common::typedParam<std::string>(pnh_, "bus_config", "");
  if (!config_path.empty()) {
    config_ = loadBusConfig(config_path);
    drives_ = std::make_unique<SimulatedChain>(internal_, config_, speed_factor);
    drive_services_ = std::make_unique<ros_glue::SimulationServices>(pnh_, *drives_, config_);
    drives_->powerOn();
    ROS_INFO("device_simulator: %zu simulated drives of %s on %s", drives_->size(),
             config_path.c_str(), outside_->name().c_str());
  }
  if (shoring_common::typedParam<bool>(pnh_, "gripper", false)) {
    gripper_ = std::make_unique<SimWsgGripper>(internal_, gripper_ids.command, gripper_ids.reply);
    gripper_runner_.add([this](SimulationRunner::Clock::time_point now) { gripper_->tick(now); });
    gripper_runner_.start();
    using Req = std_srvs::Trigger::Request;
    using Res = std_srvs::Trigger::Response;
    gripper_services_.push_back(
        pnh_.advertiseService<Req, Res>("sim/insert_part", [this, part_width_mm](Req&, Res& res) {
          gripper_->setPart(part_width_mm);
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
