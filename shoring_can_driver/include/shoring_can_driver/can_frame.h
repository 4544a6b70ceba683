// A classic CAN 2.0 frame (11- or 29-bit identifier, up to 8 data bytes), and the error-frame
// classes of Linux's <linux/can/error.h>, so every transport reports bus errors the same way.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <string>

namespace shoring_can_driver {

struct CanFrame {
  uint32_t id = 0;  // 11-bit (standard) or 29-bit (extended) identifier; error class if is_error
  bool is_extended = false;
  bool is_rtr = false;
  bool is_error = false;
  uint8_t dlc = 0;
  std::array<uint8_t, 8> data{};

  CanFrame() = default;
  CanFrame(uint32_t can_id, std::initializer_list<uint8_t> bytes);
  static CanFrame withData(uint32_t can_id, const uint8_t* bytes, uint8_t length);

  bool operator==(const CanFrame& other) const;
  bool operator!=(const CanFrame& other) const { return !(*this == other); }
};

// Error classes (bits of the error frame's identifier) and details, as in <linux/can/error.h>.
namespace can_error {
constexpr uint32_t kTxTimeout = 0x001;
constexpr uint32_t kLostArbitration = 0x002;
constexpr uint32_t kController = 0x004;  // details in data[1]
constexpr uint32_t kProtocol = 0x008;
constexpr uint32_t kTransceiver = 0x010;
constexpr uint32_t kNoAck = 0x020;
constexpr uint32_t kBusOff = 0x040;
constexpr uint32_t kBusError = 0x080;
constexpr uint32_t kRestarted = 0x100;
constexpr uint32_t kAllClasses = 0x1FFFFFFF;
// data[1] of a controller error
constexpr uint8_t kCtrlRxOverflow = 0x01;
constexpr uint8_t kCtrlTxOverflow = 0x02;
constexpr uint8_t kCtrlRxWarning = 0x04;
constexpr uint8_t kCtrlTxWarning = 0x08;
constexpr uint8_t kCtrlRxPassive = 0x10;
constexpr uint8_t kCtrlTxPassive = 0x20;
constexpr uint8_t kCtrlActive = 0x40;
}  // namespace can_error

// Controller state as seen from error frames.
enum class BusState { kActive, kErrorPassive, kBusOff, kClosed };
const char* busStateName(BusState state);

// Builds an error frame of the given class (and controller detail byte).
CanFrame makeErrorFrame(uint32_t error_class, uint8_t controller_detail = 0);

// Bus state an error frame moves the controller to; `current` when it does not change it.
BusState busStateAfterError(const CanFrame& error_frame, BusState current);

// Human-readable description of an error frame ("bus-off", "controller: rx error-passive").
std::string describeErrorFrame(const CanFrame& error_frame);

// Number of bits a frame takes on the wire, with worst-case bit stuffing and the 3-bit
// interframe space (used for bus-load figures).
unsigned worstCaseFrameBits(const CanFrame& frame);

// "123#DEADBEEF" style (can-utils), for logs and test messages.
std::string toString(const CanFrame& frame);

}  // namespace shoring_can_driver
