// Linux SocketCAN raw socket (PF_CAN/CAN_RAW) with receive filters and error frames. Needs a
// kernel with AF_CAN; open() throws a CanError that says so where it is missing.
#pragma once

#include <atomic>
#include <mutex>
#include <string>
#include <vector>

#include "shoring_can_driver/transport.h"

namespace shoring_can_driver {

class SocketCanTransport : public CanTransport {
 public:
  explicit SocketCanTransport(std::string interface_name);
  ~SocketCanTransport() override;

  void open() override;
  void close() override;
  bool isOpen() const override;
  bool send(const CanFrame& frame) override;
  bool receive(CanFrame& frame, std::chrono::microseconds timeout) override;
  void setFilters(const std::vector<CanFilter>& filters) override;
  BusState state() const override;
  std::string name() const override { return "socketcan:" + interface_; }

  // Whether this kernel offers PF_CAN raw sockets; `reason` says why not.
  static bool kernelSupportsCan(std::string* reason);

 private:
  void applyFilters();

  std::string interface_;
  mutable std::mutex mutex_;
  int fd_ = -1;
  std::vector<CanFilter> filters_;
  std::atomic<BusState> state_{BusState::kClosed};
};

}  // namespace shoring_can_driver
