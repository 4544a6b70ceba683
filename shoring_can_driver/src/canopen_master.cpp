#include "shoring_can_driver/canopen_master.h"

#include <algorithm>
#include <cstdio>

#include "shoring_can_driver/logging.h"

namespace shoring_can_driver {

using canopen::NmtCommand;
using canopen::NmtState;
namespace abort_code = canopen::abort_code;

namespace {

std::string objectName(uint8_t node, uint16_t index, uint8_t sub) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "node %u object 0x%04X/%u", node, index, sub);
  return buf;
}

CanFrame sdoFrame(uint8_t node, uint8_t command, uint16_t index, uint8_t sub,
                  const uint8_t* payload = nullptr, unsigned payload_length = 0) {
  CanFrame frame;
  frame.id = canopen::kSdoRxBase + node;
  frame.dlc = 8;
  frame.data[0] = command;
  frame.data[1] = uint8_t(index);
  frame.data[2] = uint8_t(index >> 8);
  frame.data[3] = sub;
  for (unsigned i = 0; i < payload_length && i < 4; ++i) frame.data[4 + i] = payload[i];
  return frame;
}

}  // namespace

SdoError::SdoError(uint8_t node_id, uint16_t object_index, uint8_t object_sub, uint32_t code,
                   const std::string& what)
    : std::runtime_error(what),
      node(node_id),
      index(object_index),
      sub(object_sub),
      abort_code(code) {}

CanopenMaster::CanopenMaster(CanTransport& transport) : transport_(transport) {}

CanopenMaster::~CanopenMaster() { stop(); }

void CanopenMaster::start() {
  if (running_.exchange(true)) return;
  if (!transport_.isOpen()) transport_.open();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    next_sync_ = Clock::now() + sync_period_;
    last_bus_state_ = transport_.state();
  }
  thread_ = std::thread(&CanopenMaster::receiveLoop, this);
}

void CanopenMaster::stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
}

void CanopenMaster::receiveLoop() {
  using std::chrono::microseconds;
  while (running_.load()) {
    Clock::time_point wake = Clock::now() + std::chrono::milliseconds(5);
    bool sync_on;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      sync_on = sync_period_.count() > 0;
      if (sync_on) wake = std::min(wake, next_sync_);
    }
    const auto wait = std::chrono::duration_cast<microseconds>(wake - Clock::now());
    CanFrame frame;
    if (transport_.receive(frame, std::max(wait, microseconds(0)))) {
      dispatch(frame);
      // Drain what is queued before looking at the timers.
      while (transport_.receive(frame, microseconds(0))) dispatch(frame);
    }
    const Clock::time_point now = Clock::now();
    bool sync_due = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (sync_period_.count() > 0 && now >= next_sync_) {
        sync_due = true;
        next_sync_ += sync_period_;
        if (next_sync_ < now) next_sync_ = now + sync_period_;  // skipped periods: resync
      }
    }
    if (sync_due) sendSync();
    bool beat = false;
    uint8_t beat_node = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (heartbeat_period_.count() > 0 && now >= next_heartbeat_) {
        beat = true;
        beat_node = heartbeat_node_;
        next_heartbeat_ = std::max(next_heartbeat_ + heartbeat_period_, now - heartbeat_period_);
      }
    }
    if (beat) {
      sendFrame(CanFrame(canopen::kHeartbeatBase + beat_node, {uint8_t(NmtState::kOperational)}));
    }
    checkHeartbeats(now);
    const BusState state = transport_.state();
    bool changed = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      changed = state != last_bus_state_;
      last_bus_state_ = state;
    }
    if (changed && state != BusState::kActive) {
      MasterEvent event{MasterEvent::Type::kBusError};
      event.bus_state = state;
      event.text = transport_.name() + " is " + busStateName(state);
      emit(event);
    }
  }
}

void CanopenMaster::emit(const MasterEvent& event) {
  std::vector<EventHandler> handlers;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    handlers = event_handlers_;
  }
  for (auto& handler : handlers) handler(event);
}

void CanopenMaster::dispatch(const CanFrame& frame) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.frames_received++;
  }
  if (frame.is_error) {
    MasterEvent event{MasterEvent::Type::kBusError};
    event.bus_state = busStateAfterError(frame, transport_.state());
    event.text = transport_.name() + ": " + describeErrorFrame(frame);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_bus_state_ = event.bus_state;
    }
    emit(event);
    return;
  }
  if (frame.is_extended || frame.is_rtr) return;
  const uint32_t id = frame.id;
  const uint32_t function = id & 0x780;
  const uint8_t node = uint8_t(id & 0x7F);

  if (function == canopen::kSdoTxBase && node != 0) {
    bool stray = true;
    {
      std::lock_guard<std::mutex> lock(sdo_mutex_);
      if (sdo_node_ == node && !sdo_response_) {
        // An abort names its object in every phase, an initiate answer the requested object;
        // a segment answer names none (the transfer checks its toggle bit). A short frame is
        // taken and reported by the transfer.
        const bool names_object = frame.dlc == 8 && (frame.data[0] == 0x80 || sdo_match_object_);
        const bool same_object =
            frame.dlc == 8 && uint16_t(canopen::readLe(frame.data.data() + 1, 2)) == sdo_index_ &&
            frame.data[3] == sdo_sub_;
        if (!names_object || same_object) {
          sdo_response_ = frame;
          sdo_cv_.notify_all();
          stray = false;
        }
      }
    }
    if (stray) {
      SCD_DEBUG("SDO answer " << toString(frame) << " matches no request: ignored");
      std::lock_guard<std::mutex> lock(mutex_);
      stats_.sdo_stray++;
    }
    return;
  }
  if (function == canopen::kHeartbeatBase && node != 0 && frame.dlc >= 1) {
    const NmtState state = NmtState(frame.data[0] & 0x7F);
    const NmtState now_state = state == NmtState::kBootUp ? NmtState::kPreOperational : state;
    bool resumed = false;
    NmtState previous;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto known = nmt_states_.find(node);
      previous = known == nmt_states_.end() ? NmtState::kUnknown : known->second;
      nmt_states_[node] = now_state;
      auto it = heartbeats_.find(node);
      if (it != heartbeats_.end()) {
        it->second.last_seen = Clock::now();
        resumed = it->second.lost;
        it->second.lost = false;
      }
      if (state == NmtState::kBootUp) bootups_[node]++;
    }
    if (state == NmtState::kBootUp) {
      bootup_cv_.notify_all();
      MasterEvent event{MasterEvent::Type::kBootUp};
      event.node = node;
      event.nmt_state = now_state;
      event.nmt_previous = previous;
      event.text = "node " + std::to_string(node) + " sent its boot-up message (it rebooted" +
                   (previous == NmtState::kUnknown
                        ? std::string(")")
                        : std::string(", was ") + canopen::nmtStateName(previous) + ")");
      emit(event);
    } else if (now_state != previous) {
      MasterEvent event{MasterEvent::Type::kNmtStateChanged};
      event.node = node;
      event.nmt_state = now_state;
      event.nmt_previous = previous;
      event.text = "heartbeat of node " + std::to_string(node) + ": NMT state " +
                   canopen::nmtStateName(now_state) + " (was " + canopen::nmtStateName(previous) +
                   ")";
      emit(event);
    }
    if (resumed) {
      MasterEvent event{MasterEvent::Type::kHeartbeatResumed};
      event.node = node;
      event.text = "heartbeat of node " + std::to_string(node) + " is back";
      emit(event);
    }
  } else if (function == canopen::kEmcyBase && node != 0 && frame.dlc == 8) {
    MasterEvent event{MasterEvent::Type::kEmergency};
    event.node = node;
    event.emergency.node_id = node;
    event.emergency.error_code = uint16_t(canopen::readLe(frame.data.data(), 2));
    event.emergency.error_register = frame.data[2];
    std::copy(frame.data.begin() + 3, frame.data.end(), event.emergency.manufacturer);
    event.text = event.emergency.describe();
    emit(event);
  }
  std::vector<FrameHandler> handlers;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = cob_handlers_.find(id);
    if (it != cob_handlers_.end()) handlers = it->second;
  }
  for (auto& handler : handlers) handler(frame);
}

void CanopenMaster::checkHeartbeats(Clock::time_point now) {
  std::vector<MasterEvent> events;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [node, watch] : heartbeats_) {
      if (!watch.lost && now - watch.last_seen > watch.timeout) {
        watch.lost = true;
        nmt_states_[node] = NmtState::kUnknown;
        MasterEvent event{MasterEvent::Type::kHeartbeatTimeout};
        event.node = node;
        const double ms = std::chrono::duration<double, std::milli>(watch.timeout).count();
        event.text = "heartbeat of node " + std::to_string(node) + " lost (none for " +
                     std::to_string(int(ms)) + " ms)";
        events.push_back(event);
      }
    }
  }
  for (const auto& event : events) emit(event);
}

bool CanopenMaster::sendFrame(const CanFrame& frame) {
  const bool sent = transport_.send(frame);
  std::lock_guard<std::mutex> lock(mutex_);
  if (sent) stats_.frames_sent++;
  return sent;
}

bool CanopenMaster::sendNmt(NmtCommand command, uint8_t node_id) {
  SCD_DEBUG("NMT " << canopen::nmtCommandName(command) << " to node " << int(node_id));
  return sendFrame(CanFrame(canopen::kNmtCobId, {uint8_t(command), node_id}));
}

void CanopenMaster::clearBootUp(uint8_t node_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  bootups_[node_id] = 0;
}

bool CanopenMaster::waitForBootUp(uint8_t node_id, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return bootup_cv_.wait_for(lock, timeout, [&] { return bootups_[node_id] > 0; });
}

NmtState CanopenMaster::nmtState(uint8_t node_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = nmt_states_.find(node_id);
  return it == nmt_states_.end() ? NmtState::kUnknown : it->second;
}

// --- SDO ---------------------------------------------------------------------------------

CanFrame CanopenMaster::sdoExchange(uint8_t node, uint16_t index, uint8_t sub,
                                    const CanFrame& request, bool initiate) {
  {
    std::lock_guard<std::mutex> lock(sdo_mutex_);
    sdo_response_.reset();
    sdo_node_ = node;
    sdo_match_object_ = initiate;
    sdo_index_ = index;
    sdo_sub_ = sub;
  }
  if (!sendFrame(request)) {
    throw SdoError(node, index, sub, abort_code::kGeneral,
                   "SDO to " + objectName(node, index, sub) + ": cannot send on " +
                       transport_.name() + " (" + busStateName(transport_.state()) + ")");
  }
  std::unique_lock<std::mutex> lock(sdo_mutex_);
  if (!sdo_cv_.wait_for(lock, sdo_timeout_, [this] { return sdo_response_.has_value(); })) {
    sdo_node_ = -1;
    lock.unlock();
    {
      std::lock_guard<std::mutex> stats_lock(mutex_);
      stats_.sdo_timeouts++;
    }
    sdoAbort(node, index, sub, abort_code::kTimeout);
    throw SdoError(node, index, sub, abort_code::kTimeout,
                   "SDO to " + objectName(node, index, sub) + ": no answer within " +
                       std::to_string(sdo_timeout_.count()) +
                       " ms (SDO protocol timed out, abort 0x05040000)");
  }
  const CanFrame response = *sdo_response_;
  sdo_response_.reset();
  sdo_node_ = -1;  // answers from now on match no request
  lock.unlock();
  if (response.dlc < 8) {
    sdoAbort(node, index, sub, abort_code::kGeneral);
    throw SdoError(
        node, index, sub, abort_code::kGeneral,
        "SDO from " + objectName(node, index, sub) + ": short answer " + toString(response));
  }
  if (response.data[0] == 0x80) {
    const uint32_t code = uint32_t(canopen::readLe(response.data.data() + 4, 4));
    {
      std::lock_guard<std::mutex> stats_lock(mutex_);
      stats_.sdo_aborts++;
    }
    char hex[16];
    std::snprintf(hex, sizeof(hex), "0x%08X", code);
    throw SdoError(node, index, sub, code,
                   "SDO " + objectName(node, index, sub) + " aborted by the device: " + hex + " (" +
                       canopen::describeAbortCode(code) + ")");
  }
  return response;
}

void CanopenMaster::sdoAbort(uint8_t node, uint16_t index, uint8_t sub, uint32_t code) {
  uint8_t payload[4];
  canopen::writeLe(payload, 4, code);
  sendFrame(sdoFrame(node, 0x80, index, sub, payload, 4));
}

std::vector<uint8_t> CanopenMaster::sdoUpload(uint8_t node, uint16_t index, uint8_t sub) {
  std::lock_guard<std::mutex> transfer(sdo_transfer_mutex_);
  const CanFrame initiate = sdoExchange(node, index, sub, sdoFrame(node, 0x40, index, sub), true);
  const uint8_t scs = initiate.data[0] >> 5;
  const uint16_t answered_index = uint16_t(canopen::readLe(initiate.data.data() + 1, 2));
  if (scs != 2 || answered_index != index || initiate.data[3] != sub) {
    sdoAbort(node, index, sub, abort_code::kCommandSpecifier);
    throw SdoError(node, index, sub, abort_code::kCommandSpecifier,
                   "SDO upload of " + objectName(node, index, sub) + ": unexpected answer " +
                       toString(initiate));
  }
  std::vector<uint8_t> data;
  const bool expedited = initiate.data[0] & 0x02;
  const bool size_indicated = initiate.data[0] & 0x01;
  if (expedited) {
    const unsigned n = size_indicated ? 4 - ((initiate.data[0] >> 2) & 0x03) : 4;
    data.assign(initiate.data.begin() + 4, initiate.data.begin() + 4 + n);
  } else {
    const uint32_t size =
        size_indicated ? uint32_t(canopen::readLe(initiate.data.data() + 4, 4)) : 0;
    bool toggle = false;
    while (true) {
      CanFrame request = sdoFrame(node, uint8_t(0x60 | (toggle ? 0x10 : 0)), 0, 0);
      for (int i = 1; i < 8; ++i) request.data[i] = 0;
      const CanFrame segment = sdoExchange(node, index, sub, request, false);
      if ((segment.data[0] >> 5) != 0) {
        sdoAbort(node, index, sub, abort_code::kCommandSpecifier);
        throw SdoError(node, index, sub, abort_code::kCommandSpecifier,
                       "SDO upload of " + objectName(node, index, sub) +
                           ": expected an upload segment, got " + toString(segment));
      }
      if (bool(segment.data[0] & 0x10) != toggle) {
        sdoAbort(node, index, sub, abort_code::kToggleBit);
        throw SdoError(
            node, index, sub, abort_code::kToggleBit,
            "SDO upload of " + objectName(node, index, sub) + ": toggle bit not alternated");
      }
      const unsigned n = 7 - ((segment.data[0] >> 1) & 0x07);
      data.insert(data.end(), segment.data.begin() + 1, segment.data.begin() + 1 + n);
      if (segment.data[0] & 0x01) break;
      toggle = !toggle;
      if (data.size() > (1u << 20)) {
        sdoAbort(node, index, sub, abort_code::kOutOfMemory);
        throw SdoError(node, index, sub, abort_code::kOutOfMemory, "SDO upload over 1 MiB");
      }
    }
    if (size_indicated && data.size() != size) {
      throw SdoError(node, index, sub, abort_code::kLengthMismatch,
                     "SDO upload of " + objectName(node, index, sub) + ": announced " +
                         std::to_string(size) + " bytes, received " + std::to_string(data.size()));
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  stats_.sdo_transfers++;
  return data;
}

void CanopenMaster::sdoDownload(uint8_t node, uint16_t index, uint8_t sub,
                                const std::vector<uint8_t>& data) {
  std::lock_guard<std::mutex> transfer(sdo_transfer_mutex_);
  auto expectAnswer = [&](const CanFrame& answer, uint8_t expected_scs) {
    if ((answer.data[0] >> 5) != expected_scs) {
      sdoAbort(node, index, sub, abort_code::kCommandSpecifier);
      throw SdoError(node, index, sub, abort_code::kCommandSpecifier,
                     "SDO download to " + objectName(node, index, sub) + ": unexpected answer " +
                         toString(answer));
    }
  };
  if (data.size() <= 4 && !data.empty()) {
    const uint8_t command = uint8_t(0x23 | ((4 - data.size()) << 2));
    expectAnswer(sdoExchange(node, index, sub,
                             sdoFrame(node, command, index, sub, data.data(), data.size()), true),
                 3);
  } else {
    uint8_t size[4];
    canopen::writeLe(size, 4, data.size());
    expectAnswer(sdoExchange(node, index, sub, sdoFrame(node, 0x21, index, sub, size, 4), true), 3);
    bool toggle = false;
    size_t offset = 0;
    do {
      const size_t n = std::min<size_t>(7, data.size() - offset);
      const bool last = offset + n >= data.size();
      CanFrame segment;
      segment.id = canopen::kSdoRxBase + node;
      segment.dlc = 8;
      segment.data[0] = uint8_t((toggle ? 0x10 : 0) | ((7 - n) << 1) | (last ? 1 : 0));
      std::copy(data.begin() + offset, data.begin() + offset + n, segment.data.begin() + 1);
      const CanFrame answer = sdoExchange(node, index, sub, segment, false);
      expectAnswer(answer, 1);
      if (bool(answer.data[0] & 0x10) != toggle) {
        sdoAbort(node, index, sub, abort_code::kToggleBit);
        throw SdoError(
            node, index, sub, abort_code::kToggleBit,
            "SDO download to " + objectName(node, index, sub) + ": toggle bit not alternated");
      }
      offset += n;
      toggle = !toggle;
    } while (offset < data.size());
  }
  std::lock_guard<std::mutex> lock(mutex_);
  stats_.sdo_transfers++;
}

uint64_t CanopenMaster::uploadUnsigned(uint8_t node, uint16_t index, uint8_t sub) {
  const auto data = sdoUpload(node, index, sub);
  if (data.empty() || data.size() > 8) {
    throw SdoError(node, index, sub, abort_code::kLengthMismatch,
                   objectName(node, index, sub) + ": " + std::to_string(data.size()) +
                       " bytes is not an integer");
  }
  return canopen::readLe(data.data(), unsigned(data.size()));
}

int64_t CanopenMaster::uploadSigned(uint8_t node, uint16_t index, uint8_t sub) {
  const auto data = sdoUpload(node, index, sub);
  if (data.empty() || data.size() > 8) {
    throw SdoError(node, index, sub, abort_code::kLengthMismatch,
                   objectName(node, index, sub) + " is not an integer");
  }
  return canopen::signExtend(canopen::readLe(data.data(), unsigned(data.size())),
                             unsigned(8 * data.size()));
}

std::string CanopenMaster::uploadString(uint8_t node, uint16_t index, uint8_t sub) {
  const auto data = sdoUpload(node, index, sub);
  std::string text(data.begin(), data.end());
  while (!text.empty() && text.back() == '\0') text.pop_back();
  return text;
}

void CanopenMaster::downloadValue(uint8_t node, uint16_t index, uint8_t sub, uint64_t value,
                                  unsigned bytes) {
  sdoDownload(node, index, sub, canopen::toLe(value, bytes));
}

// --- PDO ---------------------------------------------------------------------------------

void CanopenMaster::configurePdo(uint8_t node, const canopen::PdoConfig& config, bool receive) {
  if (config.number < 1 || config.number > 4) {
    throw std::invalid_argument("PDO number " + std::to_string(config.number) + " is outside 1..4");
  }
  if (config.totalBits() > 64) {
    throw std::invalid_argument("PDO " + std::to_string(config.number) + " of node " +
                                std::to_string(node) + " maps " +
                                std::to_string(config.totalBits()) + " bits (at most 64)");
  }
  const uint16_t comm = uint16_t((receive ? 0x1400 : 0x1800) + config.number - 1);
  const uint16_t map = uint16_t((receive ? 0x1600 : 0x1A00) + config.number - 1);
  const uint32_t can_id = config.cob_id ? config.cob_id
                          : receive     ? canopen::defaultRpdoCobId(config.number, node)
                                        : canopen::defaultTpdoCobId(config.number, node);
  // TPDOs are never requested remotely here: bit 30 marks RTR as not allowed.
  const uint32_t cob_id = receive ? can_id : can_id | canopen::kPdoNoRtrBit;
  downloadValue(node, comm, 1, cob_id | canopen::kPdoInvalidBit, 4);  // 1. invalidate
  downloadValue(node, comm, 2, config.transmission_type, 1);
  downloadValue(node, map, 0, 0, 1);  // 2. clear the mapping
  for (size_t i = 0; i < config.mapping.size(); ++i) {
    downloadValue(node, map, uint8_t(i + 1), config.mapping[i].encode(), 4);  // 3. entries
  }
  downloadValue(node, map, 0, config.mapping.size(), 1);                 // 4. number of entries
  if (!config.mapping.empty()) downloadValue(node, comm, 1, cob_id, 4);  // 5. validate
}

void CanopenMaster::configureRpdo(uint8_t node, const canopen::PdoConfig& config) {
  configurePdo(node, config, true);
}

void CanopenMaster::configureTpdo(uint8_t node, const canopen::PdoConfig& config) {
  configurePdo(node, config, false);
}

void CanopenMaster::onCobId(uint32_t cob_id, FrameHandler handler) {
  std::lock_guard<std::mutex> lock(mutex_);
  cob_handlers_[cob_id].push_back(std::move(handler));
}

// --- SYNC --------------------------------------------------------------------------------

void CanopenMaster::setSyncPeriod(std::chrono::microseconds period) {
  std::lock_guard<std::mutex> lock(mutex_);
  sync_period_ = period;
  next_sync_ = Clock::now() + period;
}

std::chrono::microseconds CanopenMaster::syncPeriod() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return sync_period_;
}

void CanopenMaster::addPreSyncHook(std::function<void()> hook) {
  std::lock_guard<std::mutex> lock(mutex_);
  pre_sync_hooks_.push_back(std::move(hook));
}

void CanopenMaster::addPostSyncHook(std::function<void()> hook) {
  std::lock_guard<std::mutex> lock(mutex_);
  post_sync_hooks_.push_back(std::move(hook));
}

void CanopenMaster::sendSync() {
  std::vector<std::function<void()>> pre, post;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pre = pre_sync_hooks_;
    post = post_sync_hooks_;
  }
  for (auto& hook : pre) hook();
  CanFrame sync;
  sync.id = canopen::kSyncCobId;
  if (sendFrame(sync)) {
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.syncs_sent++;
  }
  for (auto& hook : post) hook();
}

// --- Heartbeat ---------------------------------------------------------------------------

void CanopenMaster::setHeartbeatProducer(uint8_t master_node_id, std::chrono::milliseconds period) {
  std::lock_guard<std::mutex> lock(mutex_);
  heartbeat_node_ = master_node_id;
  heartbeat_period_ = period;
  next_heartbeat_ = Clock::now();
}

void CanopenMaster::consumeHeartbeat(uint8_t node, std::chrono::milliseconds producer_time,
                                     double factor) {
  std::lock_guard<std::mutex> lock(mutex_);
  HeartbeatWatch watch;
  watch.timeout = std::chrono::duration_cast<Clock::duration>(producer_time * factor);
  watch.last_seen = Clock::now();
  heartbeats_[node] = watch;
}

void CanopenMaster::stopConsumingHeartbeat(uint8_t node) {
  std::lock_guard<std::mutex> lock(mutex_);
  heartbeats_.erase(node);
}

bool CanopenMaster::heartbeatAlive(uint8_t node) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = heartbeats_.find(node);
  return it != heartbeats_.end() && !it->second.lost;
}

void CanopenMaster::onEvent(EventHandler handler) {
  std::lock_guard<std::mutex> lock(mutex_);
  event_handlers_.push_back(std::move(handler));
}

MasterStats CanopenMaster::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace shoring_can_driver
