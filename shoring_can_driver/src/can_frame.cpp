#include "shoring_can_driver/can_frame.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "shoring_can_driver/transport.h"

namespace shoring_can_driver {

CanFrame::CanFrame(uint32_t can_id, std::initializer_list<uint8_t> bytes) : id(can_id) {
  if (bytes.size() > 8) throw std::invalid_argument("CAN frame with more than 8 data bytes");
  dlc = static_cast<uint8_t>(bytes.size());
  std::copy(bytes.begin(), bytes.end(), data.begin());
  is_extended = can_id > 0x7FF;
}

CanFrame CanFrame::withData(uint32_t can_id, const uint8_t* bytes, uint8_t length) {
  if (length > 8) throw std::invalid_argument("CAN frame with more than 8 data bytes");
  CanFrame frame;
  frame.id = can_id;
  frame.is_extended = can_id > 0x7FF;
  frame.dlc = length;
  std::copy(bytes, bytes + length, frame.data.begin());
  return frame;
}

bool CanFrame::operator==(const CanFrame& other) const {
  if (id != other.id || is_extended != other.is_extended || is_rtr != other.is_rtr ||
      is_error != other.is_error || dlc != other.dlc) {
    return false;
  }
  if (is_rtr) return true;
  return std::equal(data.begin(), data.begin() + dlc, other.data.begin());
}

const char* busStateName(BusState state) {
  switch (state) {
    case BusState::kActive:
      return "error-active";
    case BusState::kErrorPassive:
      return "error-passive";
    case BusState::kBusOff:
      return "bus-off";
    case BusState::kClosed:
      return "closed";
  }
  return "unknown";
}

CanFrame makeErrorFrame(uint32_t error_class, uint8_t controller_detail) {
  CanFrame frame;
  frame.id = error_class;
  frame.is_error = true;
  frame.dlc = 8;
  frame.data[1] = controller_detail;
  return frame;
}

BusState busStateAfterError(const CanFrame& frame, BusState current) {
  if (!frame.is_error) return current;
  if (frame.id & can_error::kBusOff) return BusState::kBusOff;
  if (frame.id & can_error::kRestarted) return BusState::kActive;
  if (frame.id & can_error::kController) {
    const uint8_t detail = frame.data[1];
    if (detail & (can_error::kCtrlRxPassive | can_error::kCtrlTxPassive)) {
      return BusState::kErrorPassive;
    }
    if (detail & can_error::kCtrlActive) return BusState::kActive;
  }
  return current;
}

std::string describeErrorFrame(const CanFrame& frame) {
  if (!frame.is_error) return "not an error frame";
  std::string text;
  auto add = [&text](const std::string& part) { text += (text.empty() ? "" : ", ") + part; };
  if (frame.id & can_error::kTxTimeout) add("tx timeout");
  if (frame.id & can_error::kLostArbitration) add("lost arbitration");
  if (frame.id & can_error::kController) {
    const uint8_t d = frame.data[1];
    std::string ctrl = "controller:";
    if (d & can_error::kCtrlRxOverflow) ctrl += " rx overflow";
    if (d & can_error::kCtrlTxOverflow) ctrl += " tx overflow";
    if (d & can_error::kCtrlRxWarning) ctrl += " rx warning";
    if (d & can_error::kCtrlTxWarning) ctrl += " tx warning";
    if (d & can_error::kCtrlRxPassive) ctrl += " rx error-passive";
    if (d & can_error::kCtrlTxPassive) ctrl += " tx error-passive";
    if (d & can_error::kCtrlActive) ctrl += " back to error-active";
    add(ctrl);
  }
  if (frame.id & can_error::kProtocol) add("protocol violation");
  if (frame.id & can_error::kTransceiver) add("transceiver");
  if (frame.id & can_error::kNoAck) add("no ack (no other node on the bus?)");
  if (frame.id & can_error::kBusOff) add("bus-off");
  if (frame.id & can_error::kBusError) add("bus error");
  if (frame.id & can_error::kRestarted) add("controller restarted");
  return text.empty() ? "unclassified error frame" : text;
}

unsigned worstCaseFrameBits(const CanFrame& frame) {
  const unsigned data_bits = frame.is_rtr ? 0 : 8u * frame.dlc;
  // Bits under bit stuffing: SOF to the end of the CRC sequence.
  const unsigned stuffed = (frame.is_extended ? 54u : 34u) + data_bits;
  const unsigned stuff_bits = (stuffed - 1) / 4;
  // CRC delimiter, ACK slot and delimiter, end of frame, interframe space.
  return stuffed + stuff_bits + 1 + 2 + 7 + 3;
}

std::string toString(const CanFrame& frame) {
  char buf[64];
  int n;
  if (frame.is_error) {
    n = std::snprintf(buf, sizeof(buf), "%08X#", frame.id | 0x20000000u);
  } else if (frame.is_extended) {
    n = std::snprintf(buf, sizeof(buf), "%08X#", frame.id);
  } else {
    n = std::snprintf(buf, sizeof(buf), "%03X#", frame.id);
  }
  std::string text(buf, n);
  if (frame.is_rtr) {
    text += "R";
    if (frame.dlc) text += std::to_string(frame.dlc);
    return text;
  }
  for (unsigned i = 0; i < frame.dlc; ++i) {
    std::snprintf(buf, sizeof(buf), "%02X", frame.data[i]);
    text += buf;
  }
  return text;
}

bool passesFilters(const CanFrame& frame, const std::vector<CanFilter>& filters) {
  if (filters.empty() || frame.is_error) return true;
  for (const CanFilter& f : filters) {
    if ((frame.id & f.mask) == (f.id & f.mask)) return true;
  }
  return false;
}

}  // namespace shoring_can_driver
