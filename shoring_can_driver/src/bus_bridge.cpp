#include "shoring_can_driver/bus_bridge.h"

namespace shoring_can_driver {

BusBridge::BusBridge(std::shared_ptr<VirtualBus> bus, CanTransport& outside)
    : bus_(std::move(bus)), outside_(outside) {}

BusBridge::~BusBridge() { stop(); }

void BusBridge::start() {
  if (running_.exchange(true)) return;
  if (!outside_.isOpen()) outside_.open();
  // In-process frames (from the simulators) go out...
  listener_id_ = bus_->addListener([this](const CanFrame& frame) {
    if (!frame.is_error) outside_.send(frame);
  });
  // ...and outside frames come in, as if sent by the bridge.
  thread_ = std::thread([this] {
    CanFrame frame;
    while (running_.load()) {
      if (outside_.receive(frame, std::chrono::milliseconds(5))) bus_->deliver(frame, listener_id_);
    }
  });
}

void BusBridge::stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
  bus_->removeListener(listener_id_);
}

}  // namespace shoring_can_driver
