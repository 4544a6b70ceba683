// The drives of one bus as one chain: boot (NMT reset, boot-up, configuration over SDO, NMT
// start), CiA 402 enabling through the RPDO controlword on SYNC, set-points streamed on SYNC,
// feedback from the TPDOs, and the safety reaction: a lost heartbeat, an EMCY, a bus-off, a
// drive in Fault, a boot-up message or a heartbeat whose NMT state is not Operational (a drive
// that rebooted or dropped to pre-operational or stopped) quick-stops every drive of the chain;
// recover() brings it back.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "shoring_can_driver/bus_config.h"
#include "shoring_can_driver/canopen_master.h"

namespace shoring_can_driver {

// Master-side view of one CiA 402 drive. Thread-safe.
class Cia402Drive {
 public:
  Cia402Drive(CanopenMaster& master, DriveConfig config);

  const DriveConfig& config() const { return config_; }
  // Writes heartbeat time, PDOs, mode, interpolation period and quick stop option over SDO.
  // With master_heartbeat_timeout > 0 the drive also consumes the master's heartbeat (0x1016).
  void configure(std::chrono::milliseconds heartbeat, std::chrono::milliseconds cycle,
                 uint8_t master_node_id = 0,
                 std::chrono::milliseconds master_heartbeat_timeout = std::chrono::milliseconds(0));
  // Listens to the drive's TPDOs (also used alone for a listen-only replay).
  void subscribe();

  cia402::State state() const;
  uint16_t statusword() const;
  bool hasFeedback() const;
  bool hasVelocityFeedback() const;  // 0x606C is mapped and has arrived
  uint64_t feedbackCount() const;
  double positionRad() const;
  double velocityRadS() const;
  int32_t positionCounts() const;

  // Target state reached by stepping through the 402 table, one command per SYNC.
  void requestState(cia402::State target);
  void quickStop();
  // Position (rad) or, in profile velocity mode, velocity (rad/s) set-point, clamped to the
  // configured limits (a position also to 1.25 x the speed limit from the last set-point);
  // a non-finite one is refused (counted, logged once).
  void setTarget(double value);
  uint64_t refusedSetpoints() const;
  void holdPosition();
  double targetRad() const;

  // Pre-SYNC: next controlword and the RPDOs.
  void writeRpdos();
  // The drive rebooted: its CiA 402 state is unknown until its next statusword (the last
  // position stays as the best estimate).
  void forgetStatus();

 private:
  void onTpdo(const canopen::PdoConfig& pdo, const CanFrame& frame);
  uint16_t nextControlword();
  int64_t mirrored(uint16_t index, uint8_t sub) const;

  CanopenMaster& master_;
  const DriveConfig config_;
  mutable std::mutex mutex_;
  std::map<uint32_t, int64_t> feedback_;  // (index << 8 | sub) -> value from the TPDOs
  uint64_t feedback_count_ = 0;
  bool have_feedback_ = false;
  bool have_velocity_ = false;
  cia402::State requested_ = cia402::State::kUnknown;  // kUnknown: no request
  bool quick_stop_ = false;
  uint16_t last_controlword_ = 0;
  int32_t target_counts_ = 0;
  bool target_set_ = false;
  uint64_t refused_setpoints_ = 0;
  double cycle_s_ = 0.0;  // SYNC period once configured (0: no speed clamp yet)
  std::chrono::steady_clock::time_point last_setpoint_time_{};
  bool refused_logged_ = false;
};

enum class ChainState { kUninitialized, kBooting, kReady, kHalted, kFault, kShutdown, kListening };
const char* chainStateName(ChainState state);

struct JointReading {
  std::string name;
  uint8_t node_id;
  double position_rad;
  double velocity_rad_s;
  cia402::State state;
  canopen::NmtState nmt;
  bool heartbeat_alive;
  bool has_feedback;
};

class DriveChain {
 public:
  // Gets the targets (rad or rad/s, one per drive, pre-filled with the current targets) for a
  // SYNC at `sync_time`; return false to leave them.
  using SetpointSource =
      std::function<bool(std::chrono::steady_clock::time_point sync_time, std::vector<double>&)>;
  using FaultListener = std::function<void(const std::string& cause)>;

  DriveChain(CanopenMaster& master, BusConfig config);
  ~DriveChain();

  const BusConfig& config() const { return config_; }
  size_t size() const { return drives_.size(); }
  Cia402Drive& drive(size_t i) { return *drives_[i]; }
  const Cia402Drive& drive(size_t i) const { return *drives_[i]; }
  int indexOf(const std::string& name) const;

  // Boots and enables the chain; throws std::runtime_error naming the node and step that failed.
  void init();
  // Listen-only (replayed log): decode the TPDOs, send nothing.
  void listen();
  // After a fault or halt: bus recovery, reboot of lost nodes, fault reset, enable.
  void recover();
  // Quick stop of every drive (stays halted until recover()).
  void halt(const std::string& why);
  // Disable the drives, stop SYNC, NMT stop.
  void shutdown();

  ChainState state() const;
  std::string faultCause() const;
  std::vector<JointReading> readings() const;

  void setSetpointSource(SetpointSource source);
  void addFaultListener(FaultListener listener);

 private:
  void onMasterEvent(const MasterEvent& event);
  void preSync();
  void fault(const std::string& cause);
  void bootNode(Cia402Drive& drive);
  void enableAll();
  bool waitAll(cia402::State target, std::chrono::milliseconds timeout, std::string* laggard);

  CanopenMaster& master_;
  const BusConfig config_;
  std::vector<std::unique_ptr<Cia402Drive>> drives_;
  mutable std::mutex mutex_;
  ChainState state_ = ChainState::kUninitialized;
  std::string fault_cause_;
  SetpointSource setpoints_;
  std::vector<FaultListener> fault_listeners_;
  std::atomic<bool> streaming_{false};
};

}  // namespace shoring_can_driver
