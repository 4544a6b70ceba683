// In-process CAN bus: every frame sent by one attachment is delivered to all the others, in
// send order. Transports (queued, for masters) and listeners (called synchronously, for device
// simulators) can be attached. Buses are found by name, so "virtual:arm" in two places of one
// process means the same bus.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "shoring_can_driver/transport.h"

namespace shoring_can_driver {

class VirtualTransport;

class VirtualBus : public std::enable_shared_from_this<VirtualBus> {
 public:
  using Listener = std::function<void(const CanFrame&)>;

  explicit VirtualBus(std::string name);

  // The process-wide bus of that name (created on first use).
  static std::shared_ptr<VirtualBus> get(const std::string& name);

  const std::string& name() const { return name_; }

  // A listener gets every frame sent by anyone but itself (identified by the returned id).
  int addListener(Listener listener);
  void removeListener(int id);

  // Sends a frame from attachment `sender_id` (-1: from outside every attachment).
  void deliver(const CanFrame& frame, int sender_id);

  // Puts an error frame on every attachment and sets the bus state seen by transports.
  void injectError(const CanFrame& error_frame);
  BusState state() const { return state_.load(); }
  void setState(BusState state) { state_.store(state); }

  uint64_t framesDelivered() const { return frames_delivered_.load(); }
  uint64_t bitsDelivered() const { return bits_delivered_.load(); }

 private:
  friend class VirtualTransport;
  struct Attachment {
    int id;
    Listener listener;
  };
  std::string name_;
  std::mutex mutex_;
  std::vector<std::shared_ptr<Attachment>> attachments_;
  int next_id_ = 0;
  std::atomic<BusState> state_{BusState::kActive};
  std::atomic<uint64_t> frames_delivered_{0};
  std::atomic<uint64_t> bits_delivered_{0};
};

// Queued transport on a VirtualBus.
class VirtualTransport : public CanTransport {
 public:
  explicit VirtualTransport(std::shared_ptr<VirtualBus> bus, size_t queue_limit = 100000);
  ~VirtualTransport() override;

  void open() override;
  void close() override;
  bool isOpen() const override;
  bool send(const CanFrame& frame) override;
  bool receive(CanFrame& frame, std::chrono::microseconds timeout) override;
  void setFilters(const std::vector<CanFilter>& filters) override;
  BusState state() const override;
  void recover() override;
  std::string name() const override { return "virtual:" + bus_->name(); }

  VirtualBus& bus() { return *bus_; }

 private:
  void enqueue(const CanFrame& frame);

  std::shared_ptr<VirtualBus> bus_;
  size_t queue_limit_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<CanFrame> queue_;
  std::vector<CanFilter> filters_;
  int attachment_id_ = -1;
  bool open_ = false;
};

}  // namespace shoring_can_driver
