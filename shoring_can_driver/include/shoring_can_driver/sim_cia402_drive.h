// Simulated CiA 301/402 drive (a PowerBall joint or a wheel motor) on a VirtualBus: NMT with
// boot-up, an SDO server (expedited and segmented, with abort codes), heartbeat producer
// (0x1017), configurable PDOs (0x1400-0x1A03, changed with the standard's procedure), the
// CiA 402 state machine of cia402::transitionTable(), modes profile position, profile
// velocity and interpolated position, motion at limited speed per SYNC, EMCY with Fault on
// command, reboot and pre-operational on command, and remote (RTR) requests of the TPDOs whose
// COB-ID allows them (bit 30 clear; by default it is set: no RTR).
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "shoring_can_driver/canopen.h"
#include "shoring_can_driver/cia402.h"
#include "shoring_can_driver/virtual_bus.h"

namespace shoring_can_driver {

struct SimDriveOptions {
  std::string device_name = "PowerBall ERB (simulated)";
  int32_t initial_position = 0;   // counts
  int32_t max_velocity = 90000;   // counts/s (90 deg/s for milli-degrees)
  double default_cycle_s = 0.05;  // motion step per SYNC unless 0x60C2 says otherwise
  // false: a velocity drive without interpolated position mode (no 0x60C0-0x60C2, 0x6502
  // without ip); writing 0x60C2 is then aborted with "object does not exist".
  bool interpolated_position = true;
};

class SimCia402Drive {
 public:
  using Clock = std::chrono::steady_clock;

  SimCia402Drive(std::shared_ptr<VirtualBus> bus, uint8_t node_id, SimDriveOptions options = {});
  ~SimCia402Drive();

  // Power-up: sends the boot-up message and enters pre-operational.
  void powerOn();
  // Heartbeat producer; call often (a SimulationRunner does).
  void tick(Clock::time_point now);

  // Raises an EMCY with this error code and goes through transitions 13 and 14 to Fault.
  void injectFault(uint16_t emcy_code);
  // Stops answering anything and stops the heartbeat (a cut cable); false resumes.
  void setSilent(bool silent);
  // Reboots on its own (a brown-out or a watchdog reset): boot-up message, pre-operational,
  // CiA 402 Switch on disabled, the communication parameters back to their defaults.
  void reboot();
  // Drops to pre-operational on its own (as a drive does on a communication error with
  // 0x1029 = 0): no PDOs, heartbeats carrying 0x7F.
  void enterPreOperational();

  uint8_t nodeId() const { return node_id_; }
  cia402::State state() const;
  canopen::NmtState nmtState() const;
  int32_t position() const;
  int32_t velocity() const;
  cia402::Mode mode() const;
  uint64_t syncsSeen() const;
  // Transition numbers taken so far (in order), for tests.
  std::vector<int> transitionsTaken() const;

 private:
  struct Entry {
    uint8_t size;  // bytes; 0 for a variable-length domain or string
    bool readable;
    bool writable;
    bool mappable;
    std::vector<uint8_t> value;
  };
  static uint32_t key(uint16_t index, uint8_t sub) { return uint32_t(index) << 8 | sub; }

  void onFrame(const CanFrame& frame);
  void flush();  // sends the queued frames, outside the lock
  void handleNmt(const CanFrame& frame);
  void handleSdo(const CanFrame& frame);
  void handleSync();
  void handleRpdo(unsigned number, const CanFrame& frame);
  void handleRemoteRequest(const CanFrame& frame);
  void applyRpdo(unsigned number, const std::vector<uint8_t>& data);

  void resetApplication();
  void resetCommunication();
  void bootUp();
  void buildDictionary();
  void addEntry(uint16_t index, uint8_t sub, uint8_t size, bool r, bool w, bool m, uint64_t value);
  void refreshEntry(uint16_t index, uint8_t sub);
  uint32_t writeEntry(uint16_t index, uint8_t sub, const std::vector<uint8_t>& data);
  uint32_t checkPdoWrite(uint16_t index, uint8_t sub, uint64_t value);
  int64_t entryValue(uint16_t index, uint8_t sub) const;

  void raiseFault(uint16_t emcy_code);  // with the lock held
  void setControlword(uint16_t controlword);
  void take(const cia402::Transition* transition);
  void move(double dt_s);
  uint16_t statusword() const;
  double cycleSeconds() const;
  void sendSdoAbort(uint16_t index, uint8_t sub, uint32_t code);
  void sendSdo(const uint8_t bytes[8]);
  void sendTpdos(bool on_sync);
  std::vector<uint8_t> tpdoPayload(unsigned number);

  std::shared_ptr<VirtualBus> bus_;
  const uint8_t node_id_;
  const SimDriveOptions options_;
  int listener_id_ = -1;

  mutable std::mutex mutex_;
  std::vector<CanFrame> outbox_;
  std::map<uint32_t, Entry> od_;
  canopen::NmtState nmt_ = canopen::NmtState::kUnknown;  // powered off
  bool silent_ = false;
  cia402::State state_ = cia402::State::kStart;
  std::vector<int> transitions_taken_;
  uint16_t controlword_ = 0;
  int8_t mode_ = 0;
  int16_t quick_stop_option_ = 2;
  double position_ = 0.0;  // counts, fractional inside the simulation
  double velocity_ = 0.0;  // counts/s
  int32_t target_position_ = 0;
  int32_t ip_target_ = 0;
  int32_t target_velocity_ = 0;
  uint32_t profile_velocity_ = 0;
  bool pp_target_latched_ = false;
  uint16_t error_code_ = 0;
  uint8_t error_register_ = 0;
  bool fault_reaction_pending_ = false;
  uint64_t syncs_ = 0;
  std::map<unsigned, std::vector<uint8_t>> pending_rpdo_;
  std::map<unsigned, std::vector<uint8_t>> last_event_tpdo_;
  Clock::time_point next_heartbeat_{};
  Clock::time_point last_sync_{};
  Clock::time_point consumer_last_seen_{};  // heartbeat of the node watched by 0x1016
  bool consumer_armed_ = false;

  // SDO server segmented-transfer state.
  enum class SdoMode { kIdle, kUpload, kDownload } sdo_mode_ = SdoMode::kIdle;
  uint16_t sdo_index_ = 0;
  uint8_t sdo_sub_ = 0;
  std::vector<uint8_t> sdo_buffer_;
  size_t sdo_offset_ = 0;
  size_t sdo_expected_ = 0;
  bool sdo_toggle_ = false;
};

}  // namespace shoring_can_driver
