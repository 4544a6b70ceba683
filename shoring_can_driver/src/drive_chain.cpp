#include "shoring_can_driver/drive_chain.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "shoring_can_driver/logging.h"

namespace shoring_can_driver {

using canopen::NmtCommand;
using canopen::NmtState;
using cia402::State;
namespace obj = cia402::object;

namespace {
uint32_t key(uint16_t index, uint8_t sub) { return uint32_t(index) << 8 | sub; }
std::string nodeName(const DriveConfig& c) {
  return c.name + " (node " + std::to_string(c.node_id) + ")";
}
}  // namespace

// --- Cia402Drive -----------------------------------------------------------------------------

Cia402Drive::Cia402Drive(CanopenMaster& master, DriveConfig config)
    : master_(master), config_(std::move(config)) {}

void Cia402Drive::configure(std::chrono::milliseconds heartbeat, std::chrono::milliseconds cycle,
                            uint8_t master_node_id,
                            std::chrono::milliseconds master_heartbeat_timeout) {
  const uint8_t id = config_.node_id;
  master_.downloadValue(id, 0x1017, 0, uint64_t(heartbeat.count()), 2);
  if (master_heartbeat_timeout.count() > 0) {
    try {
      master_.downloadValue(
          id, 0x1016, 1,
          uint32_t(master_node_id) << 16 |
              uint32_t(std::min<int64_t>(master_heartbeat_timeout.count(), 0xFFFF)),
          4);
    } catch (const SdoError& e) {
      SCD_WARN(nodeName(config_) << " does not watch the master's heartbeat: " << e.what());
    }
  }
  for (const auto& pdo : config_.rpdos) master_.configureRpdo(id, pdo);
  for (const auto& pdo : config_.tpdos) master_.configureTpdo(id, pdo);
  master_.downloadValue(id, obj::kModesOfOperation, 0, uint8_t(config_.mode), 1);
  master_.downloadValue(id, obj::kQuickStopOptionCode, 0, uint16_t(config_.quick_stop_option_code),
                        2);
  // 0x60C2 belongs to interpolated position mode; a velocity-only drive has no such object.
  if (config_.mode == cia402::Mode::kInterpolatedPosition) {
    master_.downloadValue(id, obj::kIpTimePeriod, 1, uint64_t(cycle.count()), 1);
    master_.downloadValue(id, obj::kIpTimePeriod, 2, uint8_t(int8_t(-3)), 1);  // milliseconds
  }
  if (config_.mode == cia402::Mode::kProfilePosition) {
    master_.downloadValue(id, obj::kProfileVelocity, 0,
                          uint32_t(config_.units.toCounts(config_.max_velocity_rad_s)), 4);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  cycle_s_ = std::chrono::duration<double>(cycle).count();
  have_feedback_ = false;
  target_set_ = false;
  requested_ = State::kUnknown;
  quick_stop_ = false;
}

void Cia402Drive::subscribe() {
  for (const auto& pdo : config_.tpdos) {
    const uint32_t cob =
        pdo.cob_id ? pdo.cob_id : canopen::defaultTpdoCobId(pdo.number, config_.node_id);
    master_.onCobId(cob, [this, pdo](const CanFrame& frame) { onTpdo(pdo, frame); });
  }
}

void Cia402Drive::onTpdo(const canopen::PdoConfig& pdo, const CanFrame& frame) {
  const auto values = canopen::unpackPdo(pdo.mapping, frame.data.data(), frame.dlc);
  if (values.size() != pdo.mapping.size()) {
    SCD_WARN(nodeName(config_) << ": TPDO " << pdo.number << " has " << int(frame.dlc)
                               << " bytes, its mapping needs " << pdo.totalBits() / 8);
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  for (size_t i = 0; i < values.size(); ++i) {
    const auto& e = pdo.mapping[i];
    // Statusword and controlword are unsigned.
    feedback_[key(e.index, e.sub)] = e.index == obj::kStatusword ? (values[i] & 0xFFFF) : values[i];
    if (e.index == obj::kPositionActual) {
      have_feedback_ = true;
      if (!target_set_) {
        target_counts_ = int32_t(values[i]);
        target_set_ = true;
      }
    }
    if (e.index == obj::kVelocityActual) have_velocity_ = true;
  }
  feedback_count_++;
}

int64_t Cia402Drive::mirrored(uint16_t index, uint8_t sub) const {
  auto it = feedback_.find(key(index, sub));
  return it == feedback_.end() ? 0 : it->second;
}

State Cia402Drive::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!feedback_.count(key(obj::kStatusword, 0))) return State::kUnknown;
  return cia402::stateFromStatusword(uint16_t(mirrored(obj::kStatusword, 0)));
}

uint16_t Cia402Drive::statusword() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return uint16_t(mirrored(obj::kStatusword, 0));
}

bool Cia402Drive::hasFeedback() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return have_feedback_;
}

bool Cia402Drive::hasVelocityFeedback() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return have_velocity_;
}

uint64_t Cia402Drive::feedbackCount() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return feedback_count_;
}

int32_t Cia402Drive::positionCounts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return int32_t(mirrored(obj::kPositionActual, 0));
}

double Cia402Drive::positionRad() const { return config_.units.toSi(positionCounts()); }

double Cia402Drive::velocityRadS() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return have_velocity_ ? config_.units.toSi(mirrored(obj::kVelocityActual, 0)) : 0.0;
}

void Cia402Drive::requestState(State target) {
  std::lock_guard<std::mutex> lock(mutex_);
  requested_ = target;
  quick_stop_ = false;
}

void Cia402Drive::quickStop() {
  std::lock_guard<std::mutex> lock(mutex_);
  quick_stop_ = true;
  requested_ = State::kUnknown;
}

void Cia402Drive::setTarget(double value) {
  std::lock_guard<std::mutex> lock(mutex_);
  // The last line of defence, whatever the goal said: a non-finite set-point is refused (the
  // drive keeps its last target, and stands still in profile velocity mode), any other is
  // clamped to the configured limits before it can go on the bus.
  if (!std::isfinite(value)) {
    if (!refused_logged_) {
      SCD_ERROR(nodeName(config_) << ": non-finite set-point refused; holding the last target");
      refused_logged_ = true;
    }
    refused_setpoints_++;
    if (config_.mode == cia402::Mode::kProfileVelocity) target_counts_ = 0;
    return;
  }
  refused_logged_ = false;
  const auto now = std::chrono::steady_clock::now();
  if (config_.mode != cia402::Mode::kProfileVelocity) {
    value = std::clamp(value, config_.min_position_rad, config_.max_position_rad);
    // No faster than the speed limit (with a margin for late SYNCs) from the last set-point.
    if (cycle_s_ > 0 && target_set_) {
      const double elapsed_s = std::clamp(
          std::chrono::duration<double>(now - last_setpoint_time_).count(), cycle_s_, 3 * cycle_s_);
      const double step_rad = 1.25 * config_.max_velocity_rad_s * elapsed_s;
      const double last_rad = config_.units.toSi(target_counts_);
      value = std::clamp(value, last_rad - step_rad, last_rad + step_rad);
      value = std::clamp(value, config_.min_position_rad, config_.max_position_rad);
    }
  } else {
    value = std::clamp(value, -config_.max_velocity_rad_s, config_.max_velocity_rad_s);
  }
  target_counts_ = config_.units.toCounts(value);
  target_set_ = true;
  last_setpoint_time_ = now;
}

void Cia402Drive::holdPosition() {
  std::lock_guard<std::mutex> lock(mutex_);
  target_counts_ = config_.mode == cia402::Mode::kProfileVelocity
                       ? 0
                       : int32_t(mirrored(obj::kPositionActual, 0));
}

uint64_t Cia402Drive::refusedSetpoints() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return refused_setpoints_;
}

double Cia402Drive::targetRad() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return config_.units.toSi(target_counts_);
}

uint16_t Cia402Drive::nextControlword() {
  const State current = feedback_.count(key(obj::kStatusword, 0))
                            ? cia402::stateFromStatusword(uint16_t(mirrored(obj::kStatusword, 0)))
                            : State::kUnknown;
  uint16_t cw = last_controlword_ & cia402::control::kCommandMask;
  if (quick_stop_) {
    cw = cia402::controlwordFor(cia402::Command::kQuickStop);
  } else if (requested_ != State::kUnknown && current != State::kUnknown) {
    const auto path = cia402::pathTo(current, requested_);
    if (!path.empty()) {
      cw = cia402::controlwordFor(path.front().command);
      // Fault reset acts on the rising edge of bit 7.
      if (path.front().command == cia402::Command::kFaultReset && (last_controlword_ & 0x80))
        cw = 0;
    } else if (current == requested_ && current == State::kOperationEnabled) {
      cw = cia402::controlwordFor(cia402::Command::kEnableOperation);
    }
  }
  if (current == State::kOperationEnabled && (cw & 0x0F) == 0x0F &&
      (config_.mode == cia402::Mode::kInterpolatedPosition)) {
    cw |= cia402::control::kEnableIp;
  }
  return cw;
}

void Cia402Drive::writeRpdos() {
  std::vector<CanFrame> frames;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!have_feedback_) return;  // no set-point before the actual position is known
    const State current = cia402::stateFromStatusword(uint16_t(mirrored(obj::kStatusword, 0)));
    if (current != State::kOperationEnabled && config_.mode != cia402::Mode::kProfileVelocity) {
      target_counts_ = int32_t(mirrored(obj::kPositionActual, 0));  // enable without a jump
    }
    if (current != State::kOperationEnabled && config_.mode == cia402::Mode::kProfileVelocity) {
      target_counts_ = 0;
    }
    const uint16_t cw = nextControlword();
    last_controlword_ = cw;
    for (const auto& pdo : config_.rpdos) {
      std::vector<int64_t> values;
      for (const auto& e : pdo.mapping) {
        if (e.index == obj::kControlword) {
          values.push_back(cw);
        } else if ((e.index == obj::kIpDataRecord && e.sub == 1) ||
                   e.index == obj::kTargetPosition || e.index == obj::kTargetVelocity) {
          values.push_back(target_counts_);
        } else if (e.index == obj::kModesOfOperation) {
          values.push_back(int8_t(config_.mode));
        } else {
          values.push_back(0);
        }
      }
      uint8_t payload[8];
      uint8_t length;
      canopen::packPdo(pdo.mapping, values, payload, &length);
      const uint32_t cob =
          pdo.cob_id ? pdo.cob_id : canopen::defaultRpdoCobId(pdo.number, config_.node_id);
      frames.push_back(CanFrame::withData(cob, payload, length));
    }
  }
  for (const auto& f : frames) master_.sendFrame(f);
}

void Cia402Drive::forgetStatus() {
  std::lock_guard<std::mutex> lock(mutex_);
  feedback_.erase(key(obj::kStatusword, 0));
}

// --- DriveChain ------------------------------------------------------------------------------

const char* chainStateName(ChainState state) {
  switch (state) {
    case ChainState::kUninitialized:
      return "uninitialized";
    case ChainState::kBooting:
      return "booting";
    case ChainState::kReady:
      return "ready";
    case ChainState::kHalted:
      return "halted";
    case ChainState::kFault:
      return "fault";
    case ChainState::kShutdown:
      return "shut down";
    case ChainState::kListening:
      return "listening (replay)";
  }
  return "unknown";
}

DriveChain::DriveChain(CanopenMaster& master, BusConfig config)
    : master_(master), config_(std::move(config)) {
  for (const auto& d : config_.drives) {
    drives_.push_back(std::make_unique<Cia402Drive>(master_, d));
    drives_.back()->subscribe();
  }
  master_.onEvent([this](const MasterEvent& e) { onMasterEvent(e); });
  master_.addPreSyncHook([this] { preSync(); });
}

DriveChain::~DriveChain() { streaming_ = false; }

int DriveChain::indexOf(const std::string& name) const {
  for (size_t i = 0; i < drives_.size(); ++i) {
    if (drives_[i]->config().name == name) return int(i);
  }
  return -1;
}

void DriveChain::bootNode(Cia402Drive& drive) {
  const auto& c = drive.config();
  master_.stopConsumingHeartbeat(c.node_id);
  master_.clearBootUp(c.node_id);
  master_.sendNmt(NmtCommand::kResetNode, c.node_id);
  if (!master_.waitForBootUp(c.node_id, config_.boot_timeout)) {
    throw std::runtime_error(nodeName(c) + ": no boot-up message within " +
                             std::to_string(config_.boot_timeout.count()) +
                             " ms after NMT reset (is it powered and on " +
                             master_.transport().name() + "?)");
  }
  try {
    const uint64_t type = master_.uploadUnsigned(c.node_id, 0x1000, 0);
    if ((type & 0xFFFF) != 402) {
      throw std::runtime_error(nodeName(c) + ": device type 0x" + std::to_string(type) +
                               " is not a CiA 402 drive");
    }
    drive.configure(config_.heartbeat_producer, config_.sync_period, config_.master_node_id,
                    std::chrono::milliseconds(int64_t(double(config_.master_heartbeat.count()) *
                                                      config_.heartbeat_timeout_factor)));
  } catch (const SdoError& e) {
    throw std::runtime_error(nodeName(c) + ": configuration failed: " + e.what());
  }
  master_.consumeHeartbeat(c.node_id, config_.heartbeat_producer, config_.heartbeat_timeout_factor);
  master_.sendNmt(NmtCommand::kStart, c.node_id);
}

bool DriveChain::waitAll(State target, std::chrono::milliseconds timeout, std::string* laggard) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  // Only feedback from two SYNC cycles after the request counts: the state cached before it may
  // be stale (a drive that faulted since its last TPDO).
  std::vector<uint64_t> fresh_after;
  for (const auto& d : drives_) {
    fresh_after.push_back(d->feedbackCount() + 2 * d->config().tpdos.size());
  }
  while (true) {
    std::string waiting;
    for (size_t i = 0; i < drives_.size(); ++i) {
      const auto& d = drives_[i];
      if (d->feedbackCount() < fresh_after[i]) {
        waiting = nodeName(d->config()) + " sent no fresh TPDO";
        break;
      }
      if (d->state() != target) {
        waiting = nodeName(d->config()) + " is in '" + cia402::stateName(d->state()) + "'";
        break;
      }
    }
    if (waiting.empty()) return true;
    if (std::chrono::steady_clock::now() > deadline) {
      if (laggard) *laggard = waiting;
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

void DriveChain::enableAll() {
  for (auto& d : drives_) {
    d->holdPosition();
    d->requestState(State::kOperationEnabled);
  }
  std::string laggard;
  if (!waitAll(State::kOperationEnabled, config_.state_timeout, &laggard)) {
    throw std::runtime_error("enabling failed: " + laggard + " after " +
                             std::to_string(config_.state_timeout.count()) + " ms");
  }
}

void DriveChain::init() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = ChainState::kBooting;
    fault_cause_.clear();
  }
  try {
    if (!master_.transport().canTransmit()) {
      throw std::runtime_error(master_.transport().name() + " cannot transmit: use listen()");
    }
    master_.setSdoTimeout(config_.sdo_timeout);
    if (config_.master_heartbeat.count() > 0) {
      master_.setHeartbeatProducer(config_.master_node_id, config_.master_heartbeat);
    }
    for (auto& d : drives_) bootNode(*d);
    streaming_ = true;
    master_.setSyncPeriod(
        std::chrono::duration_cast<std::chrono::microseconds>(config_.sync_period));
    enableAll();
  } catch (const std::exception& e) {
    for (auto& d : drives_) d->quickStop();
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = ChainState::kFault;
    fault_cause_ = std::string("init: ") + e.what();
    throw std::runtime_error(fault_cause_);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  state_ = ChainState::kReady;
  SCD_INFO(config_.name << ": " << drives_.size() << " drives enabled, SYNC every "
                        << config_.sync_period.count() << " ms");
}

void DriveChain::listen() {
  std::lock_guard<std::mutex> lock(mutex_);
  state_ = ChainState::kListening;
}

void DriveChain::recover() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (state_ == ChainState::kListening)
      throw std::runtime_error("listen-only: nothing to recover");
    if (state_ == ChainState::kUninitialized || state_ == ChainState::kShutdown) {
      throw std::runtime_error(std::string("chain is ") + chainStateName(state_) + ": call init");
    }
  }
  try {
    if (master_.busState() == BusState::kBusOff) {
      SCD_WARN(config_.name << ": recovering " << master_.transport().name() << " from bus-off");
      master_.transport().recover();
    }
    for (auto& d : drives_) {
      const uint8_t id = d->config().node_id;
      if (!master_.heartbeatAlive(id) || master_.nmtState(id) != NmtState::kOperational) {
        SCD_WARN(nodeName(d->config())
                 << " is " << canopen::nmtStateName(master_.nmtState(id)) << ": rebooting it");
        bootNode(*d);
      }
    }
    streaming_ = true;
    master_.setSyncPeriod(
        std::chrono::duration_cast<std::chrono::microseconds>(config_.sync_period));
    enableAll();
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = ChainState::kFault;
    fault_cause_ = std::string("recover failed: ") + e.what();
    throw std::runtime_error(fault_cause_);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  state_ = ChainState::kReady;
  fault_cause_.clear();
  SCD_INFO(config_.name << ": recovered");
}

void DriveChain::halt(const std::string& why) {
  for (auto& d : drives_) d->quickStop();
  std::vector<FaultListener> listeners;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (state_ == ChainState::kReady) state_ = ChainState::kHalted;
    listeners = fault_listeners_;
  }
  for (auto& l : listeners) l("halted: " + why);
}

void DriveChain::shutdown() {
  std::vector<FaultListener> listeners;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    listeners = fault_listeners_;
  }
  for (auto& l : listeners) l("driver shut down");
  for (auto& d : drives_) d->requestState(State::kSwitchOnDisabled);
  std::string laggard;
  if (!waitAll(State::kSwitchOnDisabled, config_.state_timeout, &laggard)) {
    SCD_WARN(config_.name << ": shutdown: " << laggard);
  }
  {
    // Before NMT stop: the drives' "stopped" heartbeats are then no fault.
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = ChainState::kShutdown;
  }
  streaming_ = false;
  master_.setSyncPeriod(std::chrono::microseconds(0));
  for (auto& d : drives_) master_.stopConsumingHeartbeat(d->config().node_id);
  master_.sendNmt(NmtCommand::kStop, 0);
}

ChainState DriveChain::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

std::string DriveChain::faultCause() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fault_cause_;
}

std::vector<JointReading> DriveChain::readings() const {
  std::vector<JointReading> out;
  for (const auto& d : drives_) {
    const uint8_t id = d->config().node_id;
    out.push_back({d->config().name, id, d->positionRad(), d->velocityRadS(), d->state(),
                   master_.nmtState(id), master_.heartbeatAlive(id), d->hasFeedback()});
  }
  return out;
}

void DriveChain::setSetpointSource(SetpointSource source) {
  std::lock_guard<std::mutex> lock(mutex_);
  setpoints_ = std::move(source);
}

void DriveChain::addFaultListener(FaultListener listener) {
  std::lock_guard<std::mutex> lock(mutex_);
  fault_listeners_.push_back(std::move(listener));
}

void DriveChain::fault(const std::string& cause) {
  for (auto& d : drives_) d->quickStop();
  std::vector<FaultListener> listeners;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (state_ == ChainState::kFault || state_ == ChainState::kListening ||
        state_ == ChainState::kShutdown || state_ == ChainState::kUninitialized) {
      if (state_ == ChainState::kFault && fault_cause_.empty()) fault_cause_ = cause;
      return;
    }
    state_ = ChainState::kFault;
    fault_cause_ = cause;
    listeners = fault_listeners_;
  }
  SCD_ERROR(config_.name << ": " << cause << " -> quick stop of every drive");
  for (auto& l : listeners) l(cause);
}

void DriveChain::onMasterEvent(const MasterEvent& event) {
  auto ours = [this](uint8_t node) -> const DriveConfig* {
    for (const auto& d : drives_) {
      if (d->config().node_id == node) return &d->config();
    }
    return nullptr;
  };
  auto running = [this] {
    const ChainState s = state();
    return s == ChainState::kReady || s == ChainState::kHalted;
  };
  switch (event.type) {
    case MasterEvent::Type::kBootUp:
      // Expected while booting or recovering (the chain resets the node itself); once
      // running, the drive has rebooted on its own: it is in pre-operational, disabled.
      for (auto& d : drives_) {
        if (d->config().node_id == event.node) d->forgetStatus();
      }
      if (const DriveConfig* c = ours(event.node)) {
        if (running()) fault(nodeName(*c) + ": boot-up message: the drive rebooted");
      }
      break;
    case MasterEvent::Type::kNmtStateChanged:
      if (const DriveConfig* c = ours(event.node)) {
        if (event.nmt_state != NmtState::kOperational && running()) {
          fault(nodeName(*c) + ": left Operational: its heartbeat says " +
                canopen::nmtStateName(event.nmt_state));
        }
      }
      break;
    case MasterEvent::Type::kHeartbeatTimeout:
      if (const DriveConfig* c = ours(event.node)) fault(nodeName(*c) + ": " + event.text);
      break;
    case MasterEvent::Type::kEmergency:
      if (const DriveConfig* c = ours(event.node)) {
        if (event.emergency.error_code != 0) fault(c->name + ": " + event.text);
      }
      break;
    case MasterEvent::Type::kBusError:
      if (event.bus_state == BusState::kBusOff) {
        fault(event.text);
      } else {
        SCD_WARN(config_.name << ": " << event.text);
      }
      break;
    default:
      break;
  }
}

void DriveChain::preSync() {
  if (!streaming_.load()) return;
  // A drive that reports Fault on its own (without EMCY) stops the chain as well.
  const ChainState now_state = state();
  if (now_state == ChainState::kReady || now_state == ChainState::kHalted) {
    for (const auto& d : drives_) {
      const State s = d->state();
      if (s == State::kFault || s == State::kFaultReactionActive) {
        fault(nodeName(d->config()) + " entered '" + cia402::stateName(s) + "'");
        break;
      }
    }
  }
  SetpointSource source;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (state_ == ChainState::kReady) source = setpoints_;
  }
  if (source) {
    std::vector<double> targets;
    for (const auto& d : drives_) targets.push_back(d->targetRad());
    const auto sync_time = std::chrono::steady_clock::now();
    if (source(sync_time, targets)) {
      for (size_t i = 0; i < drives_.size() && i < targets.size(); ++i)
        drives_[i]->setTarget(targets[i]);
    }
  }
  for (auto& d : drives_) d->writeRpdos();
}

}  // namespace shoring_can_driver
