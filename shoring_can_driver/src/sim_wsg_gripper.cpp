#include "shoring_can_driver/sim_wsg_gripper.h"

#include <algorithm>
#include <cmath>

namespace shoring_can_driver {

using namespace wsg;

SimWsgGripper::SimWsgGripper(std::shared_ptr<VirtualBus> bus, uint32_t command_can_id,
                             uint32_t reply_can_id, SimWsgOptions options)
    : bus_(std::move(bus)),
      command_id_(command_can_id),
      reply_id_(reply_can_id),
      options_(options),
      width_mm_(options.stroke_mm / 2) {
  listener_id_ = bus_->addListener([this](const CanFrame& f) { onFrame(f); });
}

SimWsgGripper::~SimWsgGripper() { bus_->removeListener(listener_id_); }

void SimWsgGripper::flush() {
  std::vector<CanFrame> frames;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    frames.swap(outbox_);
  }
  for (const auto& f : frames) bus_->deliver(f, listener_id_);
}

void SimWsgGripper::onFrame(const CanFrame& frame) {
  if (frame.is_error || frame.id != command_id_) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const uint64_t crc_errors = decoder_.crcErrors();
    const auto packets = decoder_.feed(frame.data.data(), frame.dlc);
    if (decoder_.crcErrors() != crc_errors) reply(0x00, E_CHECKSUM_ERROR);
    for (const auto& p : packets) handle(p);
  }
  flush();
}

void SimWsgGripper::reply(uint8_t id, uint16_t status, const std::vector<uint8_t>& params) {
  Packet p{id, std::vector<uint8_t>(2 + params.size())};
  p.payload[0] = uint8_t(status);
  p.payload[1] = uint8_t(status >> 8);
  std::copy(params.begin(), params.end(), p.payload.begin() + 2);
  for (const auto& f : toFrames(p, reply_id_)) outbox_.push_back(f);
}

void SimWsgGripper::startMotion(uint8_t id, Motion motion, double target_mm, double speed_mm_s) {
  if (motion_ != Motion::kNone) return reply(id, E_ALREADY_RUNNING);
  if (motion != Motion::kHoming && !homed_) return reply(id, E_NOT_INITIALIZED);
  if (!(target_mm >= 0) || target_mm > options_.stroke_mm) return reply(id, E_RANGE_ERROR);
  if (!(speed_mm_s > 0) || speed_mm_s > options_.max_speed_mm_s) return reply(id, E_RANGE_ERROR);
  motion_ = motion;
  motion_id_ = id;
  target_mm_ = target_mm;
  speed_mm_s_ = speed_mm_s;
  last_tick_ = Clock::now();
  if (motion == Motion::kGrasp) grasping_ = GraspingState::kGripping;
  if (motion == Motion::kRelease) grasping_ = GraspingState::kReleasing;
  if (motion == Motion::kMove) grasping_ = GraspingState::kPositioning;
  if (motion != Motion::kGrasp) force_n_ = 0.0;
  reply(id, E_CMD_PENDING);
}

void SimWsgGripper::finish(uint16_t status) {
  reply(motion_id_, status);
  motion_ = Motion::kNone;
}

void SimWsgGripper::handle(const Packet& p) {
  const size_t n = p.payload.size();
  switch (p.id) {
    case command::kHoming:
      if (n != 1) return reply(p.id, E_CMD_FORMAT_ERROR);
      if (homing_failures_ > 0) {
        --homing_failures_;
        if (homing_failure_status_ == E_TIMEOUT) return;  // silent
        reply(p.id, E_CMD_PENDING);
        return reply(p.id, homing_failure_status_);
      }
      return startMotion(p.id, Motion::kHoming, options_.stroke_mm, 100.0);
    case command::kPrePosition:
      if (n != 9) return reply(p.id, E_CMD_FORMAT_ERROR);
      return startMotion(p.id, Motion::kMove, readFloat(&p.payload[1]), readFloat(&p.payload[5]));
    case command::kGrasp:
      if (n != 8) return reply(p.id, E_CMD_FORMAT_ERROR);
      return startMotion(p.id, Motion::kGrasp, readFloat(&p.payload[0]), readFloat(&p.payload[4]));
    case command::kRelease:
      if (n != 8) return reply(p.id, E_CMD_FORMAT_ERROR);
      if (grasping_ != GraspingState::kHolding) return reply(p.id, E_ACCESS_DENIED);
      return startMotion(p.id, Motion::kRelease, readFloat(&p.payload[0]),
                         readFloat(&p.payload[4]));
    case command::kStop:
    case command::kFastStop:
      if (motion_ != Motion::kNone) finish(E_CMD_ABORTED);
      grasping_ = grasping_ == GraspingState::kHolding ? grasping_ : GraspingState::kIdle;
      return reply(p.id, E_SUCCESS);
    case command::kSetForceLimit: {
      if (n != 4) return reply(p.id, E_CMD_FORMAT_ERROR);
      const float force = readFloat(&p.payload[0]);
      if (!(force > 0) || force > options_.max_force_n) return reply(p.id, E_RANGE_ERROR);
      force_limit_n_ = force;
      return reply(p.id, E_SUCCESS);
    }
    case command::kGetForceLimit: {
      std::vector<uint8_t> out;
      appendFloat(out, float(force_limit_n_));
      return reply(p.id, E_SUCCESS, out);
    }
    case command::kGetSystemState: {
      const uint32_t flags = (homed_ ? 1u : 0u) | (motion_ != Motion::kNone ? 2u : 0u);
      return reply(p.id, E_SUCCESS, {uint8_t(flags), 0, 0, 0});
    }
    case command::kGetGraspingState:
      return reply(p.id, E_SUCCESS, {uint8_t(grasping_)});
    case command::kGetOpeningWidth: {
      std::vector<uint8_t> out;
      appendFloat(out, float(width_mm_));
      return reply(p.id, E_SUCCESS, out);
    }
    case command::kGetForce: {
      std::vector<uint8_t> out;
      appendFloat(out, float(force_n_));
      return reply(p.id, E_SUCCESS, out);
    }
    default:
      return reply(p.id, E_CMD_UNKNOWN);
  }
}

void SimWsgGripper::tick(Clock::time_point now) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (motion_ == Motion::kNone) {
      last_tick_ = now;
    } else {
      const double dt = std::chrono::duration<double>(now - last_tick_).count();
      last_tick_ = now;
      const double step = speed_mm_s_ * dt;
      const double before = width_mm_;
      width_mm_ += std::clamp(target_mm_ - width_mm_, -step, step);
      // Closing onto a part: the fingers stop at it and press with the force limit.
      if (part_mm_ && width_mm_ < *part_mm_ && before >= *part_mm_ - 1e-9 &&
          (motion_ == Motion::kGrasp || motion_ == Motion::kMove)) {
        width_mm_ = *part_mm_;
        if (motion_ == Motion::kGrasp) {
          force_n_ = force_limit_n_;
          grasping_ = GraspingState::kHolding;
          finish(E_SUCCESS);
        } else {
          grasping_ = GraspingState::kIdle;
          finish(E_AXIS_BLOCKED);
        }
      } else if (std::fabs(width_mm_ - target_mm_) < 1e-9) {
        switch (motion_) {
          case Motion::kHoming:
            homed_ = true;
            grasping_ = GraspingState::kIdle;
            finish(E_SUCCESS);
            break;
          case Motion::kGrasp:
            grasping_ = GraspingState::kNoPartFound;
            finish(E_CMD_FAILED);
            break;
          default:
            grasping_ = GraspingState::kIdle;
            finish(E_SUCCESS);
            break;
        }
      }
    }
  }
  flush();
}

void SimWsgGripper::setPart(std::optional<double> width_mm) {
  std::lock_guard<std::mutex> lock(mutex_);
  part_mm_ = width_mm;
  if (!width_mm && grasping_ == GraspingState::kHolding) {
    grasping_ = GraspingState::kPartLost;
    force_n_ = 0.0;
  }
}

void SimWsgGripper::failHomings(int count, uint16_t status) {
  std::lock_guard<std::mutex> lock(mutex_);
  homing_failures_ = std::max(0, count);
  homing_failure_status_ = status;
}

double SimWsgGripper::widthMm() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return width_mm_;
}
double SimWsgGripper::forceN() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return force_n_;
}
GraspingState SimWsgGripper::graspingState() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return grasping_;
}
bool SimWsgGripper::homed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return homed_;
}

}  // namespace shoring_can_driver
