// Simulated WSG gripper on a VirtualBus: decodes command packets (rejecting bad CRCs with
// E_CHECKSUM_ERROR), needs homing after power-up (and can be told to fail it), moves its fingers at
// the commanded speed (call tick()), stops at a part placed between the fingers with the force
// limit, and replies E_CMD_PENDING then the final status, like the real one.
#pragma once

#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "shoring_can_driver/virtual_bus.h"
#include "shoring_can_driver/wsg.h"

namespace shoring_can_driver {

struct SimWsgOptions {
  double stroke_mm = 110.0;
  double max_force_n = 80.0;  // the WSG 50's rating
  double max_speed_mm_s = 420.0;
};

class SimWsgGripper {
 public:
  using Clock = std::chrono::steady_clock;
  SimWsgGripper(std::shared_ptr<VirtualBus> bus, uint32_t command_can_id, uint32_t reply_can_id,
                SimWsgOptions options = {});
  ~SimWsgGripper();

  void tick(Clock::time_point now);
  // A part of this width between the fingers (nullopt: none).
  void setPart(std::optional<double> width_mm);
  // The next `count` homing commands fail: with `status` (e.g. E_AXIS_BLOCKED) after the
  // pending reply, or, with E_TIMEOUT, without any reply (a gripper gone from the bus).
  void failHomings(int count, uint16_t status);

  double widthMm() const;
  double forceN() const;
  wsg::GraspingState graspingState() const;
  bool homed() const;

 private:
  enum class Motion { kNone, kHoming, kMove, kGrasp, kRelease };
  void onFrame(const CanFrame& frame);
  void handle(const wsg::Packet& packet);
  void reply(uint8_t id, uint16_t status, const std::vector<uint8_t>& params = {});
  void startMotion(uint8_t id, Motion motion, double target_mm, double speed_mm_s);
  void finish(uint16_t status);
  void flush();

  std::shared_ptr<VirtualBus> bus_;
  const uint32_t command_id_;
  const uint32_t reply_id_;
  const SimWsgOptions options_;
  int listener_id_ = -1;

  mutable std::mutex mutex_;
  std::vector<CanFrame> outbox_;
  wsg::PacketDecoder decoder_;
  bool homed_ = false;
  int homing_failures_ = 0;
  uint16_t homing_failure_status_ = wsg::E_AXIS_BLOCKED;
  double width_mm_ = 0.0;
  double force_n_ = 0.0;
  double force_limit_n_ = 40.0;
  std::optional<double> part_mm_;
  wsg::GraspingState grasping_ = wsg::GraspingState::kIdle;
  Motion motion_ = Motion::kNone;
  uint8_t motion_id_ = 0;
  double target_mm_ = 0.0;
  double speed_mm_s_ = 0.0;
  Clock::time_point last_tick_{};
};

}  // namespace shoring_can_driver
