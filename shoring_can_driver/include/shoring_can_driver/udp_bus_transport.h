// A CAN bus shared by processes of one machine: every frame is a UDP datagram broadcast on the
// loopback network (127.255.255.255:PORT), received by every transport bound to that port and
// bus name. "udp:PORT/NAME" lets a device simulator and the drivers run as separate nodes, as
// they would on a real bus; datagrams from other hosts or other bus names are dropped.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "shoring_can_driver/transport.h"

namespace shoring_can_driver {

class UdpBusTransport : public CanTransport {
 public:
  // The bus "udp:PORT/NAME" (parse the text with shoring_common::BusUri); NAME may be empty.
  UdpBusTransport(uint16_t port, const std::string& bus_name);
  ~UdpBusTransport() override;

  void open() override;
  void close() override;
  bool isOpen() const override;
  bool send(const CanFrame& frame) override;
  bool receive(CanFrame& frame, std::chrono::microseconds timeout) override;
  void setFilters(const std::vector<CanFilter>& filters) override;
  BusState state() const override;
  void recover() override;
  std::string name() const override { return "udp:" + spec_; }

  static constexpr size_t kDatagramSize = 35;

 private:
  std::string spec_;
  uint16_t port_ = 0;
  uint64_t bus_hash_ = 0;
  uint64_t sender_id_ = 0;
  mutable std::mutex mutex_;
  int fd_ = -1;
  std::vector<CanFilter> filters_;
  std::atomic<BusState> state_{BusState::kClosed};
};

}  // namespace shoring_can_driver
