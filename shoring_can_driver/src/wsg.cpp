#include "shoring_can_driver/wsg.h"

#include <cmath>
#include <cstring>
#include <sstream>

#include "shoring_can_driver/logging.h"

namespace shoring_can_driver {
namespace wsg {

uint16_t crc16(const uint8_t* data, size_t length, uint16_t crc) {
  for (size_t i = 0; i < length; ++i) {
    crc ^= uint16_t(data[i]) << 8;
    for (int bit = 0; bit < 8; ++bit)
      crc = (crc & 0x8000) ? uint16_t((crc << 1) ^ 0x1021) : uint16_t(crc << 1);
  }
  return crc;
}

std::string statusName(uint16_t status) {
  static const char* kNames[] = {"E_SUCCESS",
                                 "E_NOT_AVAILABLE",
                                 "E_NO_SENSOR",
                                 "E_NOT_INITIALIZED",
                                 "E_ALREADY_RUNNING",
                                 "E_FEATURE_NOT_SUPPORTED",
                                 "E_INCONSISTENT_DATA",
                                 "E_TIMEOUT",
                                 "E_READ_ERROR",
                                 "E_WRITE_ERROR",
                                 "E_INSUFFICIENT_RESOURCES",
                                 "E_CHECKSUM_ERROR",
                                 "E_NO_PARAM_EXPECTED",
                                 "E_NOT_ENOUGH_PARAMS",
                                 "E_CMD_UNKNOWN",
                                 "E_CMD_FORMAT_ERROR",
                                 "E_ACCESS_DENIED",
                                 "E_ALREADY_OPEN",
                                 "E_CMD_FAILED",
                                 "E_CMD_ABORTED",
                                 "E_INVALID_HANDLE",
                                 "E_NOT_FOUND",
                                 "E_NOT_OPEN",
                                 "E_IO_ERROR",
                                 "E_INVALID_PARAMETER",
                                 "E_INDEX_OUT_OF_BOUNDS",
                                 "E_CMD_PENDING",
                                 "E_OVERRUN",
                                 "E_RANGE_ERROR",
                                 "E_AXIS_BLOCKED",
                                 "E_FILE_EXISTS"};
  if (status < sizeof(kNames) / sizeof(kNames[0])) return kNames[status];
  return "status " + std::to_string(status);
}

const char* graspingStateName(GraspingState state) {
  switch (state) {
    case GraspingState::kIdle:
      return "idle";
    case GraspingState::kGripping:
      return "gripping";
    case GraspingState::kNoPartFound:
      return "no part found";
    case GraspingState::kPartLost:
      return "part lost";
    case GraspingState::kHolding:
      return "holding";
    case GraspingState::kReleasing:
      return "releasing";
    case GraspingState::kPositioning:
      return "positioning";
    case GraspingState::kError:
      return "error";
  }
  return "unknown";
}

std::vector<uint8_t> encode(const Packet& packet) {
  std::vector<uint8_t> bytes(6 + packet.payload.size());
  bytes[0] = bytes[1] = bytes[2] = 0xAA;
  bytes[3] = packet.id;
  bytes[4] = uint8_t(packet.payload.size());
  bytes[5] = uint8_t(packet.payload.size() >> 8);
  std::copy(packet.payload.begin(), packet.payload.end(), bytes.begin() + 6);
  const uint16_t crc = crc16(bytes.data(), bytes.size());
  bytes.push_back(uint8_t(crc));
  bytes.push_back(uint8_t(crc >> 8));
  return bytes;
}

std::vector<CanFrame> toFrames(const Packet& packet, uint32_t can_id) {
  const std::vector<uint8_t> bytes = encode(packet);
  std::vector<CanFrame> frames;
  for (size_t offset = 0; offset < bytes.size(); offset += 8) {
    const size_t n = std::min<size_t>(8, bytes.size() - offset);
    frames.push_back(CanFrame::withData(can_id, bytes.data() + offset, uint8_t(n)));
  }
  return frames;
}

std::vector<Packet> PacketDecoder::feed(const uint8_t* data, size_t length) {
  buffer_.insert(buffer_.end(), data, data + length);
  std::vector<Packet> packets;
  while (true) {
    // Find the preamble.
    size_t start = 0;
    while (start + 3 <= buffer_.size() &&
           !(buffer_[start] == 0xAA && buffer_[start + 1] == 0xAA && buffer_[start + 2] == 0xAA)) {
      ++start;
    }
    if (start > 0)
      buffer_.erase(buffer_.begin(), buffer_.begin() + long(std::min(start, buffer_.size())));
    if (buffer_.size() < 6) break;
    const size_t size = size_t(buffer_[4]) | size_t(buffer_[5]) << 8;
    if (buffer_.size() < 6 + size + 2) break;
    const uint16_t expected = crc16(buffer_.data(), 6 + size);
    const uint16_t got = uint16_t(buffer_[6 + size] | buffer_[7 + size] << 8);
    if (expected != got) {
      crc_errors_++;
      std::ostringstream text;
      text << "WSG packet 0x" << std::hex << int(buffer_[3]) << ": CRC 0x" << got
           << " but the data give 0x" << expected;
      last_error_ = text.str();
      buffer_.erase(buffer_.begin(), buffer_.begin() + 3);  // resync after this preamble
      continue;
    }
    Packet packet;
    packet.id = buffer_[3];
    packet.payload.assign(buffer_.begin() + 6, buffer_.begin() + long(6 + size));
    packets.push_back(packet);
    buffer_.erase(buffer_.begin(), buffer_.begin() + long(8 + size));
  }
  return packets;
}

void appendFloat(std::vector<uint8_t>& out, float value) {
  uint8_t bytes[4];
  std::memcpy(bytes, &value, 4);  // IEEE 754, little-endian like the gripper
  out.insert(out.end(), bytes, bytes + 4);
}

float readFloat(const uint8_t* data) {
  float value;
  std::memcpy(&value, data, 4);
  return value;
}

// --- WsgGripper ------------------------------------------------------------------------------

WsgGripper::WsgGripper(CanopenMaster& master, uint32_t command_can_id, uint32_t reply_can_id,
                       GripperLimits limits)
    : master_(master), command_id_(command_can_id), reply_id_(reply_can_id), limits_(limits) {
  master_.onCobId(reply_id_, [this](const CanFrame& f) { onFrame(f); });
}

void WsgGripper::onFrame(const CanFrame& frame) {
  std::lock_guard<std::mutex> lock(mutex_);
  const uint64_t errors = decoder_.crcErrors();
  for (auto& p : decoder_.feed(frame.data.data(), frame.dlc)) replies_.push_back(std::move(p));
  if (decoder_.crcErrors() != errors) SCD_WARN(decoder_.lastError());
  cv_.notify_all();
}

Reply WsgGripper::execute(uint8_t id, const std::vector<uint8_t>& payload,
                          std::chrono::milliseconds timeout) {
  std::lock_guard<std::mutex> command_lock(command_mutex_);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    replies_.clear();
  }
  for (const CanFrame& f : toFrames({id, payload}, command_id_)) {
    if (!master_.sendFrame(f)) return Reply{E_WRITE_ERROR, {}};
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    for (size_t i = 0; i < replies_.size(); ++i) {
      const Packet p = replies_[i];
      if (p.id != id) continue;
      replies_.erase(replies_.begin() + long(i));
      if (p.payload.size() < 2) return Reply{E_CMD_FORMAT_ERROR, {}};
      const uint16_t status = uint16_t(p.payload[0] | p.payload[1] << 8);
      if (status == E_CMD_PENDING) {
        i = size_t(-1);  // keep waiting for the final reply
        continue;
      }
      return Reply{status, std::vector<uint8_t>(p.payload.begin() + 2, p.payload.end())};
    }
    if (cv_.wait_until(lock, deadline) == std::cv_status::timeout) return Reply{E_TIMEOUT, {}};
  }
}

Reply WsgGripper::require(uint8_t id, const std::vector<uint8_t>& payload, const char* what,
                          std::chrono::milliseconds timeout) {
  const Reply reply = execute(id, payload, timeout);
  if (!reply.ok()) {
    throw WsgError(reply.status, std::string("gripper ") + what +
                                     " failed: " + statusName(reply.status) +
                                     (reply.status == E_TIMEOUT ? " (no reply on the bus)" : ""));
  }
  return reply;
}

void WsgGripper::homing(std::chrono::milliseconds timeout) {
  require(command::kHoming, {0}, "homing", timeout);
}

void WsgGripper::setForceLimit(double force_n) {
  if (!(force_n > 0) || force_n > limits_.max_force_n) {
    std::ostringstream text;
    text << "gripper force " << force_n << " N is outside (0, " << limits_.max_force_n << "] N";
    throw WsgError(E_RANGE_ERROR, text.str());
  }
  std::vector<uint8_t> p;
  appendFloat(p, float(force_n));
  require(command::kSetForceLimit, p, "set force limit");
}

void WsgGripper::move(double width_mm, double speed_mm_s) {
  std::vector<uint8_t> p = {0x00};
  appendFloat(p, float(width_mm));
  appendFloat(p, float(speed_mm_s));
  require(command::kPrePosition, p, "move", std::chrono::seconds(10));
}

bool WsgGripper::grasp(double width_mm, double speed_mm_s) {
  std::vector<uint8_t> p;
  appendFloat(p, float(width_mm));
  appendFloat(p, float(speed_mm_s));
  const Reply reply = execute(command::kGrasp, p, std::chrono::seconds(10));
  if (reply.ok()) return true;
  if (reply.status == E_CMD_FAILED && graspingState() == GraspingState::kNoPartFound) return false;
  throw WsgError(reply.status, "gripper grasp failed: " + statusName(reply.status));
}

void WsgGripper::release(double width_mm, double speed_mm_s) {
  std::vector<uint8_t> p;
  appendFloat(p, float(width_mm));
  appendFloat(p, float(speed_mm_s));
  require(command::kRelease, p, "release", std::chrono::seconds(10));
}

void WsgGripper::stop() { require(command::kStop, {}, "stop"); }

double WsgGripper::openingWidthMm() {
  const Reply r = require(command::kGetOpeningWidth, {0, 0, 0}, "get opening width");
  if (r.params.size() < 4) throw WsgError(E_CMD_FORMAT_ERROR, "short opening-width reply");
  return readFloat(r.params.data());
}

double WsgGripper::forceN() {
  const Reply r = require(command::kGetForce, {0, 0, 0}, "get force");
  if (r.params.size() < 4) throw WsgError(E_CMD_FORMAT_ERROR, "short force reply");
  return readFloat(r.params.data());
}

GraspingState WsgGripper::graspingState() {
  const Reply reply =
      execute(command::kGetGraspingState, {0, 0, 0}, std::chrono::milliseconds(500));
  if (!reply.ok() || reply.params.empty()) {
    throw WsgError(reply.status, "gripper get grasping state failed: " + statusName(reply.status));
  }
  return GraspingState(reply.params[0]);
}

void WsgGripper::open() {
  if (graspingState() == GraspingState::kHolding) {
    release(limits_.open_width_mm, limits_.speed_mm_s);
  } else {
    move(limits_.open_width_mm, limits_.speed_mm_s);
  }
}

bool WsgGripper::close() { return graspWithForce(limits_.max_force_n); }

bool WsgGripper::graspWithForce(double force_n) {
  setForceLimit(force_n);
  return grasp(limits_.closed_width_mm, limits_.speed_mm_s);
}

}  // namespace wsg
}  // namespace shoring_can_driver
