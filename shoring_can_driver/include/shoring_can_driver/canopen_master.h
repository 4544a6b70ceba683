// CANopen master (CiA 301) on a CanTransport: NMT, SDO client (expedited and segmented
// transfers, aborts, timeouts), PDO configuration over SDO, SYNC producer, heartbeat
// consumer, EMCY decoding. One receive thread dispatches frames and runs the timers; SDO calls
// block the calling thread (never call them from an event or SYNC callback).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "shoring_can_driver/canopen.h"
#include "shoring_can_driver/transport.h"

namespace shoring_can_driver {

// An SDO transfer that failed: aborted by the server or the client (timeout), or broken.
class SdoError : public std::runtime_error {
 public:
  SdoError(uint8_t node, uint16_t index, uint8_t sub, uint32_t abort_code, const std::string& what);
  uint8_t node;
  uint16_t index;
  uint8_t sub;
  uint32_t abort_code;
};

struct MasterEvent {
  // kBootUp: the node sent its boot-up message (it has just (re)booted into pre-operational).
  // kNmtStateChanged: a heartbeat carried another NMT state than the node's last one.
  enum class Type {
    kBootUp,
    kNmtStateChanged,
    kHeartbeatTimeout,
    kHeartbeatResumed,
    kEmergency,
    kBusError
  };
  explicit MasterEvent(Type event_type) : type(event_type) {}
  Type type;
  uint8_t node = 0;
  canopen::NmtState nmt_state = canopen::NmtState::kUnknown;     // kNmtStateChanged, kBootUp
  canopen::NmtState nmt_previous = canopen::NmtState::kUnknown;  // kNmtStateChanged, kBootUp
  canopen::Emergency emergency;                                  // kEmergency
  BusState bus_state = BusState::kActive;                        // kBusError
  std::string text;                                              // human-readable cause
};

struct MasterStats {
  uint64_t frames_received = 0;
  uint64_t frames_sent = 0;
  uint64_t syncs_sent = 0;
  uint64_t sdo_transfers = 0;
  uint64_t sdo_aborts = 0;
  uint64_t sdo_timeouts = 0;
  uint64_t sdo_stray = 0;  // SDO answers that matched no request (late, or another object's)
};

class CanopenMaster {
 public:
  using Clock = std::chrono::steady_clock;
  using FrameHandler = std::function<void(const CanFrame&)>;
  using EventHandler = std::function<void(const MasterEvent&)>;

  explicit CanopenMaster(CanTransport& transport);
  ~CanopenMaster();
  CanopenMaster(const CanopenMaster&) = delete;
  CanopenMaster& operator=(const CanopenMaster&) = delete;

  // Opens the transport (if needed) and starts the receive thread.
  void start();
  void stop();
  bool running() const { return running_.load(); }
  CanTransport& transport() { return transport_; }

  // --- NMT ---
  bool sendNmt(canopen::NmtCommand command, uint8_t node_id);  // node 0: all nodes
  // Forgets earlier boot-ups of the node, so waitForBootUp() sees only the next one.
  void clearBootUp(uint8_t node_id);
  bool waitForBootUp(uint8_t node_id, std::chrono::milliseconds timeout);
  canopen::NmtState nmtState(uint8_t node_id) const;  // last heartbeat's state

  // --- SDO client (throw SdoError) ---
  // Every confirmation is matched to its request: an initiate answer or an abort must name the
  // requested index and sub-index, or it is dropped as a stray (a late answer to an earlier,
  // timed-out request is never taken for the next one); segments must alternate the toggle.
  std::vector<uint8_t> sdoUpload(uint8_t node_id, uint16_t index, uint8_t sub);
  void sdoDownload(uint8_t node_id, uint16_t index, uint8_t sub, const std::vector<uint8_t>& data);
  uint64_t uploadUnsigned(uint8_t node_id, uint16_t index, uint8_t sub);
  int64_t uploadSigned(uint8_t node_id, uint16_t index, uint8_t sub);
  std::string uploadString(uint8_t node_id, uint16_t index, uint8_t sub);
  void downloadValue(uint8_t node_id, uint16_t index, uint8_t sub, uint64_t value, unsigned bytes);
  void setSdoTimeout(std::chrono::milliseconds timeout) { sdo_timeout_ = timeout; }

  // --- PDO ---
  // Writes a PDO's communication and mapping parameters with the standard's procedure
  // (invalidate, clear mapping, write entries, set count, validate).
  void configureRpdo(uint8_t node_id, const canopen::PdoConfig& config);
  void configureTpdo(uint8_t node_id, const canopen::PdoConfig& config);
  bool sendFrame(const CanFrame& frame);
  // Called from the receive thread for every frame with that COB-ID (TPDOs, custom frames).
  void onCobId(uint32_t cob_id, FrameHandler handler);

  // --- SYNC ---
  // Period of the SYNC producer (0: off; sendSync() then sends one by hand).
  void setSyncPeriod(std::chrono::microseconds period);
  std::chrono::microseconds syncPeriod() const;
  // Runs before every SYNC, in the receive thread: write the synchronous RPDOs there.
  void addPreSyncHook(std::function<void()> hook);
  void addPostSyncHook(std::function<void()> hook);
  void sendSync();

  // --- Heartbeat producer of the master (drives that consume it stop when the master dies) ---
  void setHeartbeatProducer(uint8_t master_node_id, std::chrono::milliseconds period);

  // --- Heartbeat consumer ---
  // The node is lost when no heartbeat came for factor * producer_time.
  void consumeHeartbeat(uint8_t node_id, std::chrono::milliseconds producer_time, double factor);
  void stopConsumingHeartbeat(uint8_t node_id);
  bool heartbeatAlive(uint8_t node_id) const;

  // --- Events (boot-up, heartbeat lost/resumed, EMCY, bus errors), in the receive thread ---
  void onEvent(EventHandler handler);

  BusState busState() const { return transport_.state(); }
  MasterStats stats() const;

 private:
  struct HeartbeatWatch {
    Clock::duration timeout;
    Clock::time_point last_seen;
    bool lost = false;
  };

  void receiveLoop();
  void dispatch(const CanFrame& frame);
  void checkHeartbeats(Clock::time_point now);
  void emit(const MasterEvent& event);
  // Sends one SDO request and waits for the server's answer (aborts are thrown). With
  // `initiate` the answer must carry the requested index and sub-index; answers that do not
  // are counted in MasterStats::sdo_stray and ignored.
  CanFrame sdoExchange(uint8_t node_id, uint16_t index, uint8_t sub, const CanFrame& request,
                       bool initiate);
  void sdoAbort(uint8_t node_id, uint16_t index, uint8_t sub, uint32_t code);
  void configurePdo(uint8_t node_id, const canopen::PdoConfig& config, bool receive);

  CanTransport& transport_;
  std::atomic<bool> running_{false};
  std::thread thread_;

  mutable std::mutex mutex_;  // guards everything below but the SDO channels
  std::map<uint32_t, std::vector<FrameHandler>> cob_handlers_;
  std::vector<EventHandler> event_handlers_;
  std::vector<std::function<void()>> pre_sync_hooks_;
  std::vector<std::function<void()>> post_sync_hooks_;
  std::map<uint8_t, HeartbeatWatch> heartbeats_;
  std::map<uint8_t, canopen::NmtState> nmt_states_;
  std::map<uint8_t, int> bootups_;
  std::condition_variable bootup_cv_;
  std::chrono::microseconds sync_period_{0};
  uint8_t heartbeat_node_ = 0;
  std::chrono::milliseconds heartbeat_period_{0};
  Clock::time_point next_heartbeat_;
  Clock::time_point next_sync_;
  BusState last_bus_state_ = BusState::kActive;
  MasterStats stats_;

  std::mutex sdo_transfer_mutex_;  // one transfer at a time, like a single SDO client
  std::mutex sdo_mutex_;           // guards the response slot
  std::condition_variable sdo_cv_;
  int sdo_node_ = -1;  // server of the transfer in progress
  std::optional<CanFrame> sdo_response_;
  // What the awaited answer must name (initiate answers and aborts carry index/sub-index).
  bool sdo_match_object_ = false;
  uint16_t sdo_index_ = 0;
  uint8_t sdo_sub_ = 0;
  std::chrono::milliseconds sdo_timeout_{200};
};

}  // namespace shoring_can_driver
