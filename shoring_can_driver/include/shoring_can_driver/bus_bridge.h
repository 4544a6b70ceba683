// Connects an in-process VirtualBus (with its device simulators) to another transport (a UDP
// bus, SocketCAN vcan0, ...): frames go both ways, so simulated devices can sit on a bus that
// drivers in other processes use.
#pragma once

#include <atomic>
#include <memory>
#include <thread>

#include "shoring_can_driver/virtual_bus.h"

namespace shoring_can_driver {

class BusBridge {
 public:
  BusBridge(std::shared_ptr<VirtualBus> bus, CanTransport& outside);
  ~BusBridge();
  void start();
  void stop();

 private:
  std::shared_ptr<VirtualBus> bus_;
  CanTransport& outside_;
  int listener_id_ = -1;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace shoring_can_driver
