#include "shoring_can_driver/sim_cia402_drive.h"

#include <algorithm>
#include <cmath>

namespace shoring_can_driver {

using canopen::NmtState;
namespace abort_code = canopen::abort_code;
namespace obj = cia402::object;
using cia402::Mode;
using cia402::State;

namespace {
const cia402::Transition* transitionNumber(int number) {
  for (const auto& t : cia402::transitionTable()) {
    if (t.number == number) return &t;
  }
  return nullptr;
}
}  // namespace

SimCia402Drive::SimCia402Drive(std::shared_ptr<VirtualBus> bus, uint8_t node_id,
                               SimDriveOptions options)
    : bus_(std::move(bus)), node_id_(node_id), options_(std::move(options)) {
  position_ = options_.initial_position;
  buildDictionary();
  listener_id_ = bus_->addListener([this](const CanFrame& frame) { onFrame(frame); });
}

SimCia402Drive::~SimCia402Drive() { bus_->removeListener(listener_id_); }

void SimCia402Drive::addEntry(uint16_t index, uint8_t sub, uint8_t size, bool r, bool w, bool m,
                              uint64_t value) {
  od_[key(index, sub)] = Entry{size, r, w, m, canopen::toLe(value, size)};
}

void SimCia402Drive::buildDictionary() {
  od_.clear();
  addEntry(0x1000, 0, 4, true, false, false, 0x00020192);  // CiA 402 servo drive
  addEntry(0x1001, 0, 1, true, false, true, 0);
  addEntry(0x1003, 0, 1, true, true, false, 0);
  addEntry(0x1003, 1, 4, true, false, false, 0);
  od_[key(0x1008, 0)] =
      Entry{0, true, false, false,
            std::vector<uint8_t>(options_.device_name.begin(), options_.device_name.end())};
  addEntry(0x1016, 0, 1, true, false, false, 1);
  addEntry(0x1016, 1, 4, true, true, false, 0);  // consumer: node id << 16 | time (ms)
  addEntry(0x1017, 0, 2, true, true, false, 0);
  addEntry(0x1018, 0, 1, true, false, false, 4);
  addEntry(0x1018, 1, 4, true, false, false, 0x000000D2);
  addEntry(0x1018, 2, 4, true, false, false, 0x00000402);
  addEntry(0x1018, 3, 4, true, false, false, 0x00010000);
  addEntry(0x1018, 4, 4, true, false, false, 1000u + node_id_);
  od_[key(0x2000, 0)] = Entry{0, true, true, false, {}};  // user data (domain, <= 256 bytes)
  for (unsigned n = 0; n < 4; ++n) {
    for (uint16_t comm : {uint16_t(0x1400 + n), uint16_t(0x1800 + n)}) {
      addEntry(comm, 0, 1, true, false, false, 2);
      addEntry(comm, 1, 4, true, true, false, 0);
      addEntry(comm, 2, 1, true, true, false, 255);
    }
    for (uint16_t map : {uint16_t(0x1600 + n), uint16_t(0x1A00 + n)}) {
      addEntry(map, 0, 1, true, true, false, 0);
      for (uint8_t s = 1; s <= 8; ++s) addEntry(map, s, 4, true, true, false, 0);
    }
  }
  addEntry(obj::kControlword, 0, 2, true, true, true, 0);
  addEntry(obj::kStatusword, 0, 2, true, false, true, 0);
  addEntry(obj::kQuickStopOptionCode, 0, 2, true, true, false, 2);
  addEntry(obj::kModesOfOperation, 0, 1, true, true, true, 0);
  addEntry(obj::kModesOfOperationDisplay, 0, 1, true, false, true, 0);
  addEntry(obj::kPositionActual, 0, 4, true, false, true, 0);
  addEntry(obj::kVelocityActual, 0, 4, true, false, true, 0);
  addEntry(obj::kTargetPosition, 0, 4, true, true, true, 0);
  addEntry(obj::kProfileVelocity, 0, 4, true, true, true, 0);
  if (options_.interpolated_position) {
    addEntry(obj::kIpDataRecord, 0, 1, true, false, false, 1);
    addEntry(obj::kIpDataRecord, 1, 4, true, true, true, 0);
    addEntry(obj::kIpTimePeriod, 0, 1, true, false, false, 2);
    addEntry(obj::kIpTimePeriod, 1, 1, true, true, false, 0);
    addEntry(obj::kIpTimePeriod, 2, 1, true, true, false, 0);
  }
  addEntry(obj::kTargetVelocity, 0, 4, true, true, true, 0);
  // 0x6502: bit 0 pp, bit 2 pv, bit 6 ip.
  addEntry(obj::kSupportedDriveModes, 0, 4, true, false, false,
           options_.interpolated_position ? 0x45 : 0x05);
  resetCommunication();
}

void SimCia402Drive::resetCommunication() {
  for (unsigned n = 0; n < 4; ++n) {
    for (bool rx : {true, false}) {
      const uint16_t comm = uint16_t((rx ? 0x1400 : 0x1800) + n);
      const uint16_t map = uint16_t((rx ? 0x1600 : 0x1A00) + n);
      const uint32_t cob = rx ? canopen::defaultRpdoCobId(n + 1, node_id_)
                              : canopen::defaultTpdoCobId(n + 1, node_id_);
      // TPDOs: RTR not allowed (bit 30) unless the master clears it.
      const uint32_t rtr = rx ? 0 : canopen::kPdoNoRtrBit;
      od_[key(comm, 1)].value =
          canopen::toLe(n == 0 ? cob | rtr : cob | rtr | canopen::kPdoInvalidBit, 4);
      od_[key(comm, 2)].value = {255};
      od_[key(map, 0)].value = {uint8_t(n == 0 ? 1 : 0)};
      const uint32_t first =
          n == 0 ? canopen::PdoEntry{rx ? obj::kControlword : obj::kStatusword, 0, 16}.encode() : 0;
      od_[key(map, 1)].value = canopen::toLe(first, 4);
      for (uint8_t s = 2; s <= 8; ++s) od_[key(map, s)].value = canopen::toLe(0, 4);
    }
  }
  od_[key(0x1017, 0)].value = canopen::toLe(0, 2);
  od_[key(0x1016, 1)].value = canopen::toLe(0, 4);
  consumer_armed_ = false;
  pending_rpdo_.clear();
  last_event_tpdo_.clear();
  sdo_mode_ = SdoMode::kIdle;
}

void SimCia402Drive::resetApplication() {
  state_ = State::kStart;
  take(transitionNumber(0));
  take(transitionNumber(1));
  controlword_ = 0;
  mode_ = 0;
  quick_stop_option_ = 2;
  velocity_ = 0;
  error_code_ = 0;
  error_register_ = 0;
  fault_reaction_pending_ = false;
  pp_target_latched_ = false;
  target_position_ = ip_target_ = int32_t(std::lround(position_));
  target_velocity_ = 0;
  if (options_.interpolated_position) {
    od_[key(obj::kIpTimePeriod, 1)].value = {0};
    od_[key(obj::kIpTimePeriod, 2)].value = {0};
  }
}

void SimCia402Drive::bootUp() {
  nmt_ = NmtState::kPreOperational;
  outbox_.push_back(CanFrame(canopen::kHeartbeatBase + node_id_, {0x00}));
  next_heartbeat_ = Clock::now();
}

void SimCia402Drive::powerOn() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    resetApplication();
    resetCommunication();
    bootUp();
  }
  flush();
}

void SimCia402Drive::flush() {
  std::vector<CanFrame> frames;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    frames.swap(outbox_);
  }
  for (const CanFrame& frame : frames) bus_->deliver(frame, listener_id_);
}

void SimCia402Drive::tick(Clock::time_point now) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (nmt_ == NmtState::kUnknown || silent_) return;
    if (fault_reaction_pending_) {
      fault_reaction_pending_ = false;
      take(transitionNumber(14));
    }
    // Heartbeat consumer (0x1016): armed by the first heartbeat, then a missing one is a
    // heartbeat error (EMCY 0x8130) that faults the drive, so it stops when the master dies.
    const uint32_t consumer = uint32_t(entryValue(0x1016, 1));
    const auto consumer_ms = std::chrono::milliseconds(consumer & 0xFFFF);
    if (consumer_armed_ && consumer_ms.count() > 0 && now - consumer_last_seen_ > consumer_ms) {
      consumer_armed_ = false;
      raiseFault(0x8130);
    }
    const auto period_ms = canopen::readLe(od_[key(0x1017, 0)].value.data(), 2);
    if (period_ms > 0 && now >= next_heartbeat_) {
      outbox_.push_back(CanFrame(canopen::kHeartbeatBase + node_id_, {uint8_t(nmt_)}));
      next_heartbeat_ = std::max(next_heartbeat_ + std::chrono::milliseconds(period_ms),
                                 now - std::chrono::milliseconds(period_ms));
    }
    sendTpdos(false);
  }
  flush();
}

void SimCia402Drive::injectFault(uint16_t emcy_code) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (nmt_ == NmtState::kUnknown) return;
    raiseFault(emcy_code);
  }
  flush();
}

void SimCia402Drive::raiseFault(uint16_t emcy_code) {
  error_code_ = emcy_code;
  error_register_ |= 0x01;                                      // generic error
  if ((emcy_code & 0xF000) == 0x2000) error_register_ |= 0x02;  // current
  if ((emcy_code & 0xF000) == 0x3000) error_register_ |= 0x04;  // voltage
  if ((emcy_code & 0xF000) == 0x4000) error_register_ |= 0x08;  // temperature
  if ((emcy_code & 0xFF00) == 0x8100) error_register_ |= 0x10;  // communication
  od_[key(0x1003, 0)].value = {1};
  od_[key(0x1003, 1)].value = canopen::toLe(emcy_code, 4);
  if (!silent_ && nmt_ != NmtState::kStopped) {
    outbox_.push_back(
        CanFrame(canopen::kEmcyBase + node_id_,
                 {uint8_t(emcy_code), uint8_t(emcy_code >> 8), error_register_, 0, 0, 0, 0, 0}));
  }
  if (state_ != State::kFault && state_ != State::kFaultReactionActive) {
    take(transitionNumber(13));
    velocity_ = 0;
    fault_reaction_pending_ = true;
  }
  sendTpdos(false);
}

void SimCia402Drive::reboot() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (nmt_ == NmtState::kUnknown) return;
    resetApplication();
    resetCommunication();
    bootUp();
  }
  flush();
}

void SimCia402Drive::enterPreOperational() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (nmt_ == NmtState::kUnknown) return;
  nmt_ = NmtState::kPreOperational;
  next_heartbeat_ = Clock::now();  // the next heartbeat says so at once
}

void SimCia402Drive::setSilent(bool silent) {
  std::lock_guard<std::mutex> lock(mutex_);
  silent_ = silent;
  next_heartbeat_ = Clock::now();
}

State SimCia402Drive::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}
NmtState SimCia402Drive::nmtState() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return nmt_;
}
int32_t SimCia402Drive::position() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return int32_t(std::lround(position_));
}
int32_t SimCia402Drive::velocity() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return int32_t(std::lround(velocity_));
}
Mode SimCia402Drive::mode() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return Mode(mode_);
}
uint64_t SimCia402Drive::syncsSeen() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return syncs_;
}
std::vector<int> SimCia402Drive::transitionsTaken() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return transitions_taken_;
}

void SimCia402Drive::onFrame(const CanFrame& frame) {
  if (frame.is_rtr) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (nmt_ == NmtState::kOperational && !silent_ && !frame.is_extended) {
        handleRemoteRequest(frame);
      }
    }
    flush();
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (nmt_ == NmtState::kUnknown || silent_ || frame.is_error || frame.is_extended) return;
    const uint32_t id = frame.id;
    const uint32_t consumer = uint32_t(entryValue(0x1016, 1));
    if ((consumer & 0xFFFF) != 0 && id == canopen::kHeartbeatBase + ((consumer >> 16) & 0x7F)) {
      consumer_last_seen_ = Clock::now();
      consumer_armed_ = true;
    }
    if (id == canopen::kNmtCobId) {
      handleNmt(frame);
    } else if (id == canopen::kSdoRxBase + node_id_) {
      if (nmt_ != NmtState::kStopped) handleSdo(frame);
    } else if (id == canopen::kSyncCobId) {
      if (nmt_ == NmtState::kOperational) handleSync();
    } else if (nmt_ == NmtState::kOperational) {
      for (unsigned n = 1; n <= 4; ++n) {
        const uint32_t cob = uint32_t(canopen::readLe(od_[key(0x1400 + n - 1, 1)].value.data(), 4));
        if (!(cob & canopen::kPdoInvalidBit) && (cob & 0x7FF) == id) handleRpdo(n, frame);
      }
    }
    if (nmt_ == NmtState::kOperational) sendTpdos(false);
  }
  flush();
}

void SimCia402Drive::handleNmt(const CanFrame& frame) {
  if (frame.dlc < 2 || (frame.data[1] != 0 && frame.data[1] != node_id_)) return;
  switch (canopen::NmtCommand(frame.data[0])) {
    case canopen::NmtCommand::kStart:
      nmt_ = NmtState::kOperational;
      break;
    case canopen::NmtCommand::kStop:
      nmt_ = NmtState::kStopped;
      break;
    case canopen::NmtCommand::kEnterPreOperational:
      nmt_ = NmtState::kPreOperational;
      break;
    case canopen::NmtCommand::kResetNode:
      resetApplication();
      resetCommunication();
      bootUp();
      break;
    case canopen::NmtCommand::kResetCommunication:
      resetCommunication();
      bootUp();
      break;
  }
}

void SimCia402Drive::sendSdo(const uint8_t bytes[8]) {
  outbox_.push_back(CanFrame::withData(canopen::kSdoTxBase + node_id_, bytes, 8));
}

void SimCia402Drive::sendSdoAbort(uint16_t index, uint8_t sub, uint32_t code) {
  uint8_t b[8] = {0x80, uint8_t(index), uint8_t(index >> 8), sub, 0, 0, 0, 0};
  canopen::writeLe(b + 4, 4, code);
  sendSdo(b);
  sdo_mode_ = SdoMode::kIdle;
}

void SimCia402Drive::handleSdo(const CanFrame& frame) {
  if (frame.dlc != 8) {
    sendSdoAbort(0, 0, abort_code::kGeneral);
    return;
  }
  const uint8_t cmd = frame.data[0];
  const uint8_t ccs = cmd >> 5;
  const uint16_t index = uint16_t(canopen::readLe(frame.data.data() + 1, 2));
  const uint8_t sub = frame.data[3];
  auto lookup = [&](uint16_t i, uint8_t s, uint32_t* code) -> Entry* {
    auto it = od_.find(key(i, s));
    if (it != od_.end()) return &it->second;
    auto any = od_.lower_bound(key(i, 0));
    *code = (any != od_.end() && (any->first >> 8) == i) ? abort_code::kNoSubIndex
                                                         : abort_code::kNoObject;
    return nullptr;
  };
  switch (ccs) {
    case 1: {  // initiate download
      uint32_t code = 0;
      Entry* entry = lookup(index, sub, &code);
      if (!entry) return sendSdoAbort(index, sub, code);
      if (!entry->writable) return sendSdoAbort(index, sub, abort_code::kReadOnly);
      if (cmd & 0x02) {
        // Expedited: with s = 1 the size is 4 - n; with s = 0 (CiA 301 allows it) the size
        // is unspecified and the object's own size counts (a domain takes all four bytes).
        unsigned n = (cmd & 0x01) ? 4 - ((cmd >> 2) & 3) : 4;
        if (!(cmd & 0x01) && entry->size > 0 && entry->size < 4) n = entry->size;
        std::vector<uint8_t> data(frame.data.begin() + 4, frame.data.begin() + 4 + n);
        if ((code = writeEntry(index, sub, data)) != 0) return sendSdoAbort(index, sub, code);
        sdo_mode_ = SdoMode::kIdle;
      } else {
        sdo_mode_ = SdoMode::kDownload;
        sdo_index_ = index;
        sdo_sub_ = sub;
        sdo_buffer_.clear();
        sdo_expected_ = (cmd & 0x01) ? canopen::readLe(frame.data.data() + 4, 4) : 0;
        sdo_toggle_ = false;
        if (sdo_expected_ > 256) return sendSdoAbort(index, sub, abort_code::kLengthTooHigh);
      }
      const uint8_t ok[8] = {0x60, uint8_t(index), uint8_t(index >> 8), sub, 0, 0, 0, 0};
      return sendSdo(ok);
    }
    case 0: {  // download segment
      if (sdo_mode_ != SdoMode::kDownload) {
        return sendSdoAbort(index, sub, abort_code::kCommandSpecifier);
      }
      const bool toggle = cmd & 0x10;
      if (toggle != sdo_toggle_) return sendSdoAbort(sdo_index_, sdo_sub_, abort_code::kToggleBit);
      const unsigned n = 7 - ((cmd >> 1) & 7);
      sdo_buffer_.insert(sdo_buffer_.end(), frame.data.begin() + 1, frame.data.begin() + 1 + n);
      if (sdo_buffer_.size() > 256) {
        return sendSdoAbort(sdo_index_, sdo_sub_, abort_code::kLengthTooHigh);
      }
      if (cmd & 0x01) {
        if (sdo_expected_ && sdo_buffer_.size() != sdo_expected_) {
          return sendSdoAbort(sdo_index_, sdo_sub_, abort_code::kLengthMismatch);
        }
        const uint32_t code = writeEntry(sdo_index_, sdo_sub_, sdo_buffer_);
        if (code) return sendSdoAbort(sdo_index_, sdo_sub_, code);
        sdo_mode_ = SdoMode::kIdle;
      }
      sdo_toggle_ = !sdo_toggle_;
      const uint8_t ok[8] = {uint8_t(0x20 | (toggle ? 0x10 : 0)), 0, 0, 0, 0, 0, 0, 0};
      return sendSdo(ok);
    }
    case 2: {  // initiate upload
      uint32_t code = 0;
      Entry* entry = lookup(index, sub, &code);
      if (!entry) return sendSdoAbort(index, sub, code);
      if (!entry->readable) return sendSdoAbort(index, sub, abort_code::kWriteOnly);
      refreshEntry(index, sub);
      const std::vector<uint8_t>& value = entry->value;
      if (value.size() <= 4 && !value.empty()) {
        uint8_t b[8] = {uint8_t(0x43 | ((4 - value.size()) << 2)),
                        uint8_t(index),
                        uint8_t(index >> 8),
                        sub,
                        0,
                        0,
                        0,
                        0};
        std::copy(value.begin(), value.end(), b + 4);
        sdo_mode_ = SdoMode::kIdle;
        return sendSdo(b);
      }
      sdo_mode_ = SdoMode::kUpload;
      sdo_index_ = index;
      sdo_sub_ = sub;
      sdo_buffer_ = value;
      sdo_offset_ = 0;
      sdo_toggle_ = false;
      uint8_t b[8] = {0x41, uint8_t(index), uint8_t(index >> 8), sub, 0, 0, 0, 0};
      canopen::writeLe(b + 4, 4, value.size());
      return sendSdo(b);
    }
    case 3: {  // upload segment
      if (sdo_mode_ != SdoMode::kUpload) {
        return sendSdoAbort(index, sub, abort_code::kCommandSpecifier);
      }
      const bool toggle = cmd & 0x10;
      if (toggle != sdo_toggle_) return sendSdoAbort(sdo_index_, sdo_sub_, abort_code::kToggleBit);
      const size_t n = std::min<size_t>(7, sdo_buffer_.size() - sdo_offset_);
      const bool last = sdo_offset_ + n >= sdo_buffer_.size();
      uint8_t b[8] = {
          uint8_t((toggle ? 0x10 : 0) | ((7 - n) << 1) | (last ? 1 : 0)), 0, 0, 0, 0, 0, 0, 0};
      std::copy(sdo_buffer_.begin() + sdo_offset_, sdo_buffer_.begin() + sdo_offset_ + n, b + 1);
      sdo_offset_ += n;
      sdo_toggle_ = !sdo_toggle_;
      if (last) sdo_mode_ = SdoMode::kIdle;
      return sendSdo(b);
    }
    case 4:  // abort from the client
      sdo_mode_ = SdoMode::kIdle;
      return;
    default:
      return sendSdoAbort(index, sub, abort_code::kCommandSpecifier);
  }
}

int64_t SimCia402Drive::entryValue(uint16_t index, uint8_t sub) const {
  auto it = od_.find(key(index, sub));
  if (it == od_.end() || it->second.value.empty()) return 0;
  return int64_t(canopen::readLe(it->second.value.data(), unsigned(it->second.value.size())));
}

uint32_t SimCia402Drive::checkPdoWrite(uint16_t index, uint8_t sub, uint64_t value) {
  const bool comm = (index >= 0x1400 && index < 0x1404) || (index >= 0x1800 && index < 0x1804);
  const bool map = (index >= 0x1600 && index < 0x1604) || (index >= 0x1A00 && index < 0x1A04);
  if (comm && sub == 1) {
    const uint32_t old = uint32_t(entryValue(index, 1));
    const bool old_valid = !(old & canopen::kPdoInvalidBit);
    const bool new_valid = !(value & canopen::kPdoInvalidBit);
    if (old_valid && new_valid && (old & 0x7FF) != (value & 0x7FF)) {
      return abort_code::kValueRange;  // the COB-ID of a valid PDO cannot change
    }
    if (value & 0x20000000u) return abort_code::kValueRange;  // no 29-bit PDOs here
  }
  if (map) {
    const uint16_t comm_index = uint16_t(index - 0x200);
    const bool pdo_valid = !(entryValue(comm_index, 1) & canopen::kPdoInvalidBit);
    if (pdo_valid) return abort_code::kDeviceState;  // step 1 (invalidate) was skipped
    if (sub >= 1 && entryValue(index, 0) != 0) return abort_code::kDeviceState;  // step 2
    if (sub >= 1 && value != 0) {
      const auto entry = canopen::PdoEntry::decode(uint32_t(value));
      auto it = od_.find(key(entry.index, entry.sub));
      if (it == od_.end()) return abort_code::kNoObject;
      const bool rx = index < 0x1A00;
      if (!it->second.mappable || (rx && !it->second.writable) || (!rx && !it->second.readable) ||
          entry.bits != 8 * it->second.size) {
        return abort_code::kNotMappable;
      }
    }
    if (sub == 0) {
      if (value > 8) return abort_code::kValueRange;
      unsigned bits = 0;
      for (uint8_t s = 1; s <= value; ++s) {
        const auto entry = canopen::PdoEntry::decode(uint32_t(entryValue(index, s)));
        if (entry.bits == 0) return abort_code::kNotMappable;
        bits += entry.bits;
      }
      if (bits > 64) return abort_code::kPdoLength;
    }
  }
  return 0;
}

uint32_t SimCia402Drive::writeEntry(uint16_t index, uint8_t sub, const std::vector<uint8_t>& data) {
  auto it = od_.find(key(index, sub));
  if (it == od_.end()) return abort_code::kNoObject;
  Entry& entry = it->second;
  if (!entry.writable) return abort_code::kReadOnly;
  if (entry.size != 0 && data.size() != entry.size) {
    return data.size() > entry.size ? abort_code::kLengthTooHigh : abort_code::kLengthTooLow;
  }
  if (entry.size == 0 && data.size() > 256) return abort_code::kLengthTooHigh;
  const uint64_t value = entry.size ? canopen::readLe(data.data(), entry.size) : 0;
  if (const uint32_t code = checkPdoWrite(index, sub, value)) return code;
  if (index == obj::kModesOfOperation) {
    const int8_t m = int8_t(value);
    if (m != 1 && m != 3 && (m != 7 || !options_.interpolated_position)) {
      return abort_code::kValueRange;
    }
  }
  if (index == obj::kIpTimePeriod && sub == 2 && (int8_t(value) < -6 || int8_t(value) > 0)) {
    return abort_code::kValueRange;
  }
  entry.value = data;
  switch (index) {
    case obj::kControlword:
      setControlword(uint16_t(value));
      break;
    case obj::kModesOfOperation:
      mode_ = int8_t(value);
      break;
    case obj::kQuickStopOptionCode:
      quick_stop_option_ = int16_t(value);
      break;
    case obj::kTargetPosition:
      target_position_ = int32_t(value);
      break;
    case obj::kIpDataRecord:
      ip_target_ = int32_t(value);
      break;
    case obj::kTargetVelocity:
      target_velocity_ = int32_t(value);
      break;
    case obj::kProfileVelocity:
      profile_velocity_ = uint32_t(value);
      break;
    case 0x1017:
      next_heartbeat_ = Clock::now();
      break;
    default:
      break;
  }
  return 0;
}

void SimCia402Drive::refreshEntry(uint16_t index, uint8_t sub) {
  auto set = [&](uint64_t v) {
    Entry& e = od_[key(index, sub)];
    e.value = canopen::toLe(v, e.size);
  };
  switch (index) {
    case obj::kStatusword:
      return set(statusword());
    case obj::kControlword:
      return set(controlword_);
    case obj::kModesOfOperationDisplay:
      return set(uint8_t(mode_));
    case obj::kPositionActual:
      return set(uint32_t(int32_t(std::lround(position_))));
    case obj::kVelocityActual:
      return set(uint32_t(int32_t(std::lround(velocity_))));
    case 0x1001:
      return set(error_register_);
    default:
      return;
  }
}

uint16_t SimCia402Drive::statusword() const {
  uint16_t sw = cia402::statuswordBits(state_) | cia402::status::kRemote;
  if (state_ == State::kReadyToSwitchOn || state_ == State::kSwitchedOn ||
      state_ == State::kOperationEnabled || state_ == State::kQuickStopActive) {
    sw |= cia402::status::kVoltageEnabled;
  }
  const double pos = position_;
  const Mode mode = Mode(mode_);
  if (mode == Mode::kInterpolatedPosition) {
    if (std::fabs(pos - ip_target_) < 0.5) sw |= cia402::status::kTargetReached;
    if (state_ == State::kOperationEnabled && (controlword_ & cia402::control::kEnableIp)) {
      sw |= cia402::status::kIpModeActive;
    }
  } else if (mode == Mode::kProfilePosition) {
    if (std::fabs(pos - target_position_) < 0.5) sw |= cia402::status::kTargetReached;
    if (pp_target_latched_ && (controlword_ & cia402::control::kNewSetPoint)) {
      sw |= cia402::status::kSetPointAcknowledge;
    }
  } else if (mode == Mode::kProfileVelocity) {
    if (std::fabs(velocity_ - target_velocity_) < 0.5) sw |= cia402::status::kTargetReached;
  }
  return sw;
}

void SimCia402Drive::take(const cia402::Transition* transition) {
  if (!transition) return;
  transitions_taken_.push_back(transition->number);
  state_ = transition->to;
  if (state_ == State::kOperationEnabled) {
    ip_target_ = int32_t(std::lround(position_));  // hold where it stands
    target_position_ = ip_target_;
    pp_target_latched_ = false;
  } else {
    velocity_ = 0;
  }
}

void SimCia402Drive::setControlword(uint16_t cw) {
  const uint16_t previous = controlword_;
  controlword_ = cw;
  const cia402::Command command = cia402::commandFromControlword(cw, previous);
  if (state_ == State::kFault && command == cia402::Command::kFaultReset) {
    error_code_ = 0;
    error_register_ = 0;
    od_[key(0x1003, 0)].value = {0};
    outbox_.push_back(CanFrame(canopen::kEmcyBase + node_id_, {0, 0, 0, 0, 0, 0, 0, 0}));
  }
  const cia402::Transition* t = cia402::findTransition(state_, command);
  if (t) {
    take(t);
    if (t->number == 3 && command == cia402::Command::kEnableOperation) {
      take(cia402::findTransition(state_, command));  // 3 then 4
    }
    if (t->number == 11 && quick_stop_option_ >= 0 && quick_stop_option_ <= 3) {
      take(transitionNumber(12));  // stopped: continue to Switch on disabled
    }
  }
  if (Mode(mode_) == Mode::kProfilePosition && state_ == State::kOperationEnabled &&
      (cw & cia402::control::kNewSetPoint) && !(previous & cia402::control::kNewSetPoint)) {
    pp_target_latched_ = true;
  }
}

double SimCia402Drive::cycleSeconds() const {
  const double units = double(entryValue(obj::kIpTimePeriod, 1));
  const int8_t power = int8_t(entryValue(obj::kIpTimePeriod, 2));
  if (units <= 0) return options_.default_cycle_s;
  return units * std::pow(10.0, power);
}

void SimCia402Drive::move(double dt) {
  if (state_ != State::kOperationEnabled || dt <= 0) {
    velocity_ = 0;
    return;
  }
  const double old = position_;
  auto stepToward = [&](double target, double speed) {
    const double max_step = speed * dt;
    const double delta = std::clamp(target - position_, -max_step, max_step);
    position_ += delta;
  };
  switch (Mode(mode_)) {
    case Mode::kInterpolatedPosition:
      if (controlword_ & cia402::control::kEnableIp) stepToward(ip_target_, options_.max_velocity);
      break;
    case Mode::kProfilePosition:
      if (pp_target_latched_) {
        const double v = profile_velocity_ > 0
                             ? std::min<double>(profile_velocity_, options_.max_velocity)
                             : options_.max_velocity;
        stepToward(target_position_, v);
      }
      break;
    case Mode::kProfileVelocity: {
      const double v =
          std::clamp<double>(target_velocity_, -options_.max_velocity, options_.max_velocity);
      position_ += v * dt;
      break;
    }
    default:
      break;
  }
  velocity_ = (position_ - old) / dt;
}

void SimCia402Drive::handleSync() {
  syncs_++;
  for (auto& [number, data] : pending_rpdo_) applyRpdo(number, data);
  pending_rpdo_.clear();
  if (fault_reaction_pending_) {
    fault_reaction_pending_ = false;
    take(transitionNumber(14));
  }
  // Position modes step by the interpolation period (what the drive interpolates over); a
  // velocity-mode motor turns in real time between SYNCs.
  const auto now = Clock::now();
  double dt = cycleSeconds();
  if (Mode(mode_) == Mode::kProfileVelocity && last_sync_ != Clock::time_point{}) {
    dt = std::clamp(std::chrono::duration<double>(now - last_sync_).count(), 0.0, 5 * dt);
  }
  last_sync_ = now;
  move(dt);
  sendTpdos(true);
}

void SimCia402Drive::handleRpdo(unsigned number, const CanFrame& frame) {
  std::vector<uint8_t> data(frame.data.begin(), frame.data.begin() + frame.dlc);
  const auto type = entryValue(0x1400 + number - 1, 2);
  if (type <= 240) {
    pending_rpdo_[number] = data;  // applied at the next SYNC
  } else {
    applyRpdo(number, data);
  }
}

void SimCia402Drive::applyRpdo(unsigned number, const std::vector<uint8_t>& data) {
  const uint16_t map = uint16_t(0x1600 + number - 1);
  const auto count = entryValue(map, 0);
  size_t offset = 0;
  std::vector<std::pair<canopen::PdoEntry, std::vector<uint8_t>>> writes;
  for (uint8_t s = 1; s <= count; ++s) {
    const auto entry = canopen::PdoEntry::decode(uint32_t(entryValue(map, s)));
    const size_t bytes = entry.bits / 8;
    if (offset + bytes > data.size()) {
      // PDO shorter than its mapping: not processed (CiA 301 EMCY 0x8210).
      outbox_.push_back(
          CanFrame(canopen::kEmcyBase + node_id_, {0x10, 0x82, error_register_, 0, 0, 0, 0, 0}));
      return;
    }
    writes.push_back({entry, {data.begin() + offset, data.begin() + offset + bytes}});
    offset += bytes;
  }
  for (const auto& [entry, bytes] : writes) writeEntry(entry.index, entry.sub, bytes);
}

std::vector<uint8_t> SimCia402Drive::tpdoPayload(unsigned n) {
  const uint16_t map = uint16_t(0x1A00 + n - 1);
  const auto count = entryValue(map, 0);
  std::vector<uint8_t> payload;
  for (uint8_t s = 1; s <= count; ++s) {
    const auto entry = canopen::PdoEntry::decode(uint32_t(entryValue(map, s)));
    refreshEntry(entry.index, entry.sub);
    const auto& value = od_[key(entry.index, entry.sub)].value;
    payload.insert(payload.end(), value.begin(), value.begin() + entry.bits / 8);
  }
  return payload;
}

void SimCia402Drive::handleRemoteRequest(const CanFrame& frame) {
  // CiA 301: a TPDO answers a remote request only where bit 30 of its COB-ID ("RTR allowed"
  // = 0) allows it; otherwise the request is not answered. Node guarding is not offered.
  for (unsigned n = 1; n <= 4; ++n) {
    const uint32_t cob = uint32_t(entryValue(0x1800 + n - 1, 1));
    if ((cob & canopen::kPdoInvalidBit) || (cob & 0x7FF) != frame.id) continue;
    if (cob & canopen::kPdoNoRtrBit) return;
    if (entryValue(0x1A00 + n - 1, 0) == 0) return;
    const auto payload = tpdoPayload(n);
    outbox_.push_back(CanFrame::withData(cob & 0x7FF, payload.data(), uint8_t(payload.size())));
    return;
  }
}

void SimCia402Drive::sendTpdos(bool on_sync) {
  if (nmt_ != NmtState::kOperational || silent_) return;
  for (unsigned n = 1; n <= 4; ++n) {
    const uint16_t comm = uint16_t(0x1800 + n - 1);
    const uint16_t map = uint16_t(0x1A00 + n - 1);
    const uint32_t cob = uint32_t(entryValue(comm, 1));
    const auto count = entryValue(map, 0);
    if ((cob & canopen::kPdoInvalidBit) || count == 0) continue;
    const auto type = entryValue(comm, 2);
    const bool synchronous = type <= 240;
    if (synchronous != on_sync) continue;
    if (synchronous && type > 1 && syncs_ % type != 0) continue;
    const std::vector<uint8_t> payload = tpdoPayload(n);
    if (!synchronous) {
      auto& last = last_event_tpdo_[n];
      if (last == payload) continue;  // event-driven: only on change
      last = payload;
    }
    outbox_.push_back(CanFrame::withData(cob & 0x7FF, payload.data(), uint8_t(payload.size())));
  }
}

}  // namespace shoring_can_driver
