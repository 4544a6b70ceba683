#include "shoring_can_driver/ros/common.h"

#include <ros/package.h>

#include <fstream>
#include <sstream>

#include "shoring_can_driver/candump_log.h"
#include "shoring_can_driver/logging.h"
#include "shoring_common/ros_param.h"
#include "shoring_common/rosout_log.h"

namespace shoring_can_driver {
namespace ros_glue {

void bridgeLogging() { shoring_common::bridgeLogToRosout(); }

shoring_common::BusUri busParameter(ros::NodeHandle& pnh, const std::string& default_bus) {
  const std::string text = shoring_common::typedParam<std::string>(pnh, "bus", default_bus);
  try {
    return shoring_common::BusUri::parse(text);
  } catch (const shoring_common::BusUriError& e) {
    throw CanError(pnh.resolveName("bus") + ": " + e.what());
  }
}

std::unique_ptr<CanTransport> openBus(ros::NodeHandle& pnh, const shoring_common::BusUri& bus) {
  const std::string record = shoring_common::typedParam<std::string>(pnh, "record", "");
  const double speed = shoring_common::typedParam<double>(pnh, "replay_speed", 1.0);
  // Checked whatever the bus, so that a wrong speed stops the node before a replay would.
  if (speed != 0.0 && !(speed >= kMinReplaySpeed && speed <= kMaxReplaySpeed)) {
    throw CanError(pnh.resolveName("replay_speed") + " is " + shoring_common::numberText(speed) +
                   ": give 0 (as fast as possible) or a speed factor in [" +
                   shoring_common::numberText(kMinReplaySpeed) + ", " +
                   shoring_common::numberText(kMaxReplaySpeed) + "]");
  }
  auto transport = makeTransport(bus, record, speed);
  transport->open();
  ROS_INFO("%s: bus %s%s", ros::this_node::getName().c_str(), transport->name().c_str(),
           record.empty() ? "" : (", recording to " + record).c_str());
  return transport;
}

void applyBusOverrides(ros::NodeHandle& pnh, BusConfig& config) {
  // only when set; a text is refused, not taken for "not set"
  if (!pnh.hasParam("heartbeat_timeout_factor")) return;
  config.heartbeat_timeout_factor =
      shoring_common::numberParam(pnh, "heartbeat_timeout_factor", 0.0, 1.0, 1000.0);
}

CanIdPair canIdParameters(const ros::NodeHandle& pnh, const std::string& command_name,
                          const std::string& reply_name) {
  const CanIdPair ids{shoring_common::integerParam<uint32_t>(pnh, command_name, 0x300, 0, 0x7FF),
                      shoring_common::integerParam<uint32_t>(pnh, reply_name, 0x301, 0, 0x7FF)};
  if (ids.command == ids.reply) {
    throw CanError(pnh.resolveName(command_name) + " and " + pnh.resolveName(reply_name) +
                   " must be two different identifiers");
  }
  return ids;
}

BusConfig busConfigParameter(ros::NodeHandle& pnh, const std::string& default_file) {
  const std::string path = shoring_common::typedParam<std::string>(
      pnh, "bus_config", ros::package::getPath("shoring_can_driver") + "/config/" + default_file);
  try {
    return loadBusConfig(path);
  } catch (const ConfigError& e) {
    throw CanError(pnh.resolveName("bus_config") + ": " + e.what());
  }
}

void checkUrdfLimits(ros::NodeHandle& nh, ros::NodeHandle& pnh, const BusConfig& config,
                     const DriveJoints& drive_joints) {
  std::string urdf, source = "robot_description";
  if (!nh.getParam("robot_description", urdf) || urdf.empty()) {
    const std::string package = ros::package::getPath("shoring_description");
    source = shoring_common::typedParam<std::string>(
        pnh, "urdf_path", package.empty() ? "" : package + "/urdf/shoring_robot.urdf");
    std::ifstream file(source);
    if (source.empty() || !file) {
      throw CanError("no robot_description parameter and " + pnh.resolveName("urdf_path") + " '" +
                     source + "' cannot be read: the joint limits cannot be checked");
    }
    std::stringstream text;
    text << file.rdbuf();
    urdf = text.str();
  }
  try {
    checkLimitsAgainstUrdf(config, drive_joints, urdf, source);
  } catch (const ConfigError& e) {
    throw CanError(pnh.resolveName("bus_config") + ": " + e.what());
  }
}

ChainServices::ChainServices(ros::NodeHandle& nh, DriveChain& chain) : chain_(chain) {
  auto add = [&](const char* name, std::function<void()> action) {
    servers_.push_back(nh.advertiseService<Request, Response>(
        name, [this, name, action](Request&, Response& res) { return run(name, action, res); }));
  };
  add("init", [this] { chain_.init(); });
  add("recover", [this] { chain_.recover(); });
  add("halt", [this] { chain_.halt("halt service called"); });
  add("shutdown", [this] { chain_.shutdown(); });
}

bool ChainServices::run(const char* what, const std::function<void()>& action, Response& res) {
  try {
    action();
    res.success = true;
    res.message = std::string(what) + ": chain is " + chainStateName(chain_.state());
    ROS_INFO("%s", res.message.c_str());
  } catch (const std::exception& e) {
    res.success = false;
    res.message = std::string(what) + " failed: " + e.what();
    ROS_ERROR("%s", res.message.c_str());
  }
  return true;
}

diagnostic_msgs::DiagnosticArray chainDiagnostics(const std::string& node_name,
                                                  const DriveChain& chain,
                                                  const CanopenMaster& master) {
  using diagnostic_msgs::DiagnosticStatus;
  using diagnostic_msgs::KeyValue;
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  auto kv = [](const std::string& k, const std::string& v) {
    KeyValue pair;
    pair.key = k;
    pair.value = v;
    return pair;
  };
  DiagnosticStatus bus;
  bus.name = node_name + ": bus " + chain.config().name;
  bus.hardware_id = master.busState() == BusState::kClosed ? "closed" : "can";
  const ChainState state = chain.state();
  bus.level = state == ChainState::kReady || state == ChainState::kListening ? DiagnosticStatus::OK
              : state == ChainState::kFault ? DiagnosticStatus::ERROR
                                            : DiagnosticStatus::WARN;
  bus.message = chainStateName(state);
  if (!chain.faultCause().empty()) bus.message += ": " + chain.faultCause();
  const MasterStats stats = master.stats();
  bus.values.push_back(kv("bus state", busStateName(master.busState())));
  bus.values.push_back(kv("frames received", std::to_string(stats.frames_received)));
  bus.values.push_back(kv("frames sent", std::to_string(stats.frames_sent)));
  bus.values.push_back(kv("SYNCs sent", std::to_string(stats.syncs_sent)));
  bus.values.push_back(kv("SDO aborts", std::to_string(stats.sdo_aborts)));
  bus.values.push_back(kv("SDO timeouts", std::to_string(stats.sdo_timeouts)));
  array.status.push_back(bus);
  for (const JointReading& r : chain.readings()) {
    DiagnosticStatus joint;
    joint.name = node_name + ": " + r.name;
    joint.hardware_id = "CANopen node " + std::to_string(r.node_id);
    const bool faulted = r.state == cia402::State::kFault ||
                         r.state == cia402::State::kFaultReactionActive ||
                         (state != ChainState::kListening && !r.heartbeat_alive &&
                          state != ChainState::kUninitialized && state != ChainState::kShutdown);
    joint.level = faulted ? DiagnosticStatus::ERROR
                  : r.state == cia402::State::kOperationEnabled || state == ChainState::kListening
                      ? DiagnosticStatus::OK
                      : DiagnosticStatus::WARN;
    joint.message = cia402::stateName(r.state);
    joint.values.push_back(kv("NMT state", canopen::nmtStateName(r.nmt)));
    joint.values.push_back(kv("heartbeat", r.heartbeat_alive ? "alive" : "missing"));
    joint.values.push_back(kv("position_rad", std::to_string(r.position_rad)));
    array.status.push_back(joint);
  }
  return array;
}

SimulationServices::SimulationServices(ros::NodeHandle& pnh, SimulatedChain& sims,
                                       const BusConfig& config) {
  for (const auto& d : config.drives) {
    SimCia402Drive* sim = sims.find(d.name);
    servers_.push_back(
        pnh.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
            "sim/" + d.name + "/fault", [sim, name = d.name](auto&, auto& res) {
              sim->injectFault(0x8611);
              res.success = true;
              res.message = name + ": simulated following error (EMCY 0x8611)";
              return true;
            }));
    servers_.push_back(
        pnh.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
            "sim/" + d.name + "/disconnect", [sim, name = d.name](auto&, auto& res) {
              sim->setSilent(true);
              res.success = true;
              res.message = name + ": simulated drive is silent";
              return true;
            }));
    servers_.push_back(
        pnh.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
            "sim/" + d.name + "/reboot", [sim, name = d.name](auto&, auto& res) {
              sim->reboot();
              res.success = true;
              res.message = name + ": simulated drive rebooted (boot-up, pre-operational)";
              return true;
            }));
    servers_.push_back(
        pnh.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
            "sim/" + d.name + "/enter_preoperational", [sim, name = d.name](auto&, auto& res) {
              sim->enterPreOperational();
              res.success = true;
              res.message = name + ": simulated drive dropped to pre-operational";
              return true;
            }));
    servers_.push_back(
        pnh.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
            "sim/" + d.name + "/reconnect", [sim, name = d.name](auto&, auto& res) {
              sim->setSilent(false);
              res.success = true;
              res.message = name + ": simulated drive answers again";
              return true;
            }));
  }
}

BootRetry::BootRetry(ros::NodeHandle& nh, ros::NodeHandle& private_nh, DriveChain& chain,
                     std::string node_name)
    : chain_(chain), node_name_(std::move(node_name)) {
  // checked before the boot: NaN would switch the retries off, 1e300 make the timer throw
  const double retry_s =
      shoring_common::numberParam(private_nh, "init_retry_period_s", 2.0, 0.0, 3600.0);
  try {
    chain_.init();
  } catch (const std::exception& e) {
    pending_ = true;
    ROS_ERROR("%s: %s (retrying every ~init_retry_period_s)", node_name_.c_str(), e.what());
  }
  if (pending_ && retry_s > 0) {
    timer_ = nh.createTimer(ros::Duration(retry_s), &BootRetry::retry, this);
  }
}

void BootRetry::retry(const ros::TimerEvent&) {
  if (!pending_) return;
  if (chain_.state() != ChainState::kFault || chain_.faultCause().rfind("init:", 0) != 0) {
    pending_ = false;  // initialized (or faulted later) through the services meanwhile
    timer_.stop();
    return;
  }
  try {
    chain_.init();
    pending_ = false;
    timer_.stop();
    ROS_INFO("%s: initialized", node_name_.c_str());
  } catch (const std::exception& e) {
    ROS_WARN_THROTTLE(10.0, "%s: %s (retrying)", node_name_.c_str(), e.what());
  }
}

}  // namespace ros_glue
}  // namespace shoring_can_driver
