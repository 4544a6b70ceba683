// The small transport interface every CAN user in this package talks to. Implementations:
// SocketCanTransport (Linux raw socket), VirtualTransport (in-process bus for tests and
// simulation), ReplayTransport (plays a candump log back) and RecordingTransport (decorator
// that writes the traffic to a candump log).
#pragma once

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "shoring_can_driver/can_frame.h"

namespace shoring_can_driver {

class CanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Receive filter with SocketCAN's semantics: a frame passes if (frame.id & mask) == (id & mask).
struct CanFilter {
  uint32_t id = 0;
  uint32_t mask = 0;
};

class CanTransport {
 public:
  virtual ~CanTransport() = default;

  // Opens (or reopens) the interface; throws CanError naming the problem.
  virtual void open() = 0;
  virtual void close() = 0;
  virtual bool isOpen() const = 0;

  // Queues a frame for transmission; false (with a logged reason) when it cannot be sent.
  virtual bool send(const CanFrame& frame) = 0;

  // Waits up to `timeout` for a frame (data or error frame). False on timeout or when closed.
  virtual bool receive(CanFrame& frame, std::chrono::microseconds timeout) = 0;

  // Frames that match none of the filters are dropped; an empty list passes everything.
  // Error frames are always delivered.
  virtual void setFilters(const std::vector<CanFilter>& filters) = 0;

  virtual BusState state() const = 0;

  // Brings a bus-off controller back (closes and reopens the interface).
  virtual void recover() {
    close();
    open();
  }

  // Whether send() reaches a bus (false for a log replay: the driver must only listen).
  virtual bool canTransmit() const { return true; }

  virtual std::string name() const = 0;
};

bool passesFilters(const CanFrame& frame, const std::vector<CanFilter>& filters);

}  // namespace shoring_can_driver
