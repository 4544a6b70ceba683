// Schunk/Weiss WSG gripper command set over CAN. A packet is
//   preamble AA AA AA | command id (1) | payload size (2, LE) | payload | CRC-16 (2, LE)
// with the CRC-16-CCITT (polynomial 0x1021, initial 0xFFFF) over preamble, header and payload.
// On CAN the packet bytes go in 8-byte frames on one identifier per direction. Replies carry a
// 2-byte status code first; motion commands answer E_CMD_PENDING at once and again when done.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "shoring_can_driver/canopen_master.h"

namespace shoring_can_driver {
namespace wsg {

uint16_t crc16(const uint8_t* data, size_t length, uint16_t crc = 0xFFFF);

namespace command {
constexpr uint8_t kHoming = 0x20;
constexpr uint8_t kPrePosition = 0x21;  // move
constexpr uint8_t kStop = 0x22;
constexpr uint8_t kFastStop = 0x23;
constexpr uint8_t kAckFastStop = 0x24;
constexpr uint8_t kGrasp = 0x25;
constexpr uint8_t kRelease = 0x26;
constexpr uint8_t kSetForceLimit = 0x32;
constexpr uint8_t kGetForceLimit = 0x33;
constexpr uint8_t kGetSystemState = 0x40;
constexpr uint8_t kGetGraspingState = 0x41;
constexpr uint8_t kGetOpeningWidth = 0x43;
constexpr uint8_t kGetForce = 0x45;
}  // namespace command

enum Status : uint16_t {
  E_SUCCESS = 0,
  E_NOT_AVAILABLE = 1,
  E_NO_SENSOR = 2,
  E_NOT_INITIALIZED = 3,
  E_ALREADY_RUNNING = 4,
  E_FEATURE_NOT_SUPPORTED = 5,
  E_INCONSISTENT_DATA = 6,
  E_TIMEOUT = 7,
  E_READ_ERROR = 8,
  E_WRITE_ERROR = 9,
  E_INSUFFICIENT_RESOURCES = 10,
  E_CHECKSUM_ERROR = 11,
  E_NO_PARAM_EXPECTED = 12,
  E_NOT_ENOUGH_PARAMS = 13,
  E_CMD_UNKNOWN = 14,
  E_CMD_FORMAT_ERROR = 15,
  E_ACCESS_DENIED = 16,
  E_ALREADY_OPEN = 17,
  E_CMD_FAILED = 18,
  E_CMD_ABORTED = 19,
  E_INVALID_HANDLE = 20,
  E_NOT_FOUND = 21,
  E_NOT_OPEN = 22,
  E_IO_ERROR = 23,
  E_INVALID_PARAMETER = 24,
  E_INDEX_OUT_OF_BOUNDS = 25,
  E_CMD_PENDING = 26,
  E_OVERRUN = 27,
  E_RANGE_ERROR = 28,
  E_AXIS_BLOCKED = 29,
  E_FILE_EXISTS = 30,
};
std::string statusName(uint16_t status);

enum class GraspingState : uint8_t {
  kIdle = 0,
  kGripping = 1,
  kNoPartFound = 2,
  kPartLost = 3,
  kHolding = 4,
  kReleasing = 5,
  kPositioning = 6,
  kError = 7,
};
const char* graspingStateName(GraspingState state);

struct Packet {
  uint8_t id = 0;
  std::vector<uint8_t> payload;
  bool operator==(const Packet& o) const { return id == o.id && payload == o.payload; }
};

std::vector<uint8_t> encode(const Packet& packet);
std::vector<CanFrame> toFrames(const Packet& packet, uint32_t can_id);

// Reassembles packets from a byte stream (CAN frame payloads); skips bytes until a preamble,
// drops packets with a bad CRC (counted, with the last error's text).
class PacketDecoder {
 public:
  // Returns the packets completed by these bytes.
  std::vector<Packet> feed(const uint8_t* data, size_t length);
  uint64_t crcErrors() const { return crc_errors_; }
  const std::string& lastError() const { return last_error_; }

 private:
  std::vector<uint8_t> buffer_;
  uint64_t crc_errors_ = 0;
  std::string last_error_;
};

void appendFloat(std::vector<uint8_t>& out, float value);
float readFloat(const uint8_t* data);

struct Reply {
  uint16_t status = E_TIMEOUT;
  std::vector<uint8_t> params;  // after the status code
  bool ok() const { return status == E_SUCCESS; }
};

class WsgError : public std::runtime_error {
 public:
  WsgError(uint16_t status_code, const std::string& what)
      : std::runtime_error(what), status(status_code) {}
  uint16_t status;
};

struct GripperLimits {
  double max_force_n = 60.0;  // thesis 5.3.3
  double open_width_mm = 110.0;
  double closed_width_mm = 50.0;
  double speed_mm_s = 50.0;
};

// Host side of the command set, on the frame dispatch of a CanopenMaster (same stack as the
// arm). Blocking, one command at a time; never call from a master callback.
class WsgGripper {
 public:
  WsgGripper(CanopenMaster& master, uint32_t command_can_id, uint32_t reply_can_id,
             GripperLimits limits = {});

  // Sends a command and waits for its final reply (E_CMD_PENDING is skipped).
  Reply execute(uint8_t id, const std::vector<uint8_t>& payload, std::chrono::milliseconds timeout);

  // Throw WsgError naming the command and the status. Homing waits up to `timeout` for its
  // final reply (the WSG 50 takes a few seconds over its stroke).
  void homing(std::chrono::milliseconds timeout = std::chrono::seconds(10));
  void setForceLimit(double force_n);  // above max_force_n: WsgError E_RANGE_ERROR
  void move(double width_mm, double speed_mm_s);
  // Closes on a part; true when it holds one, false when the fingers met nothing.
  bool grasp(double width_mm, double speed_mm_s);
  void release(double width_mm, double speed_mm_s);
  void stop();
  double openingWidthMm();
  double forceN();
  GraspingState graspingState();

  // Thesis 5.3.3: open = 110 mm; close = 50 mm, stopping at the force limit on a block.
  void open();
  bool close();
  bool graspWithForce(double force_n);

  const GripperLimits& limits() const { return limits_; }

 private:
  void onFrame(const CanFrame& frame);
  Reply require(uint8_t id, const std::vector<uint8_t>& payload, const char* what,
                std::chrono::milliseconds timeout = std::chrono::milliseconds(500));

  CanopenMaster& master_;
  const uint32_t command_id_;
  const uint32_t reply_id_;
  const GripperLimits limits_;
  std::mutex command_mutex_;
  std::mutex mutex_;
  std::condition_variable cv_;
  PacketDecoder decoder_;
  std::vector<Packet> replies_;
};

}  // namespace wsg
}  // namespace shoring_can_driver
