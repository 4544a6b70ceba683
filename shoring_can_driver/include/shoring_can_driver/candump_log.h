// can-utils' candump log format ("(1436509052.249713) can0 123#DEADBEEF", written by
// `candump -l`, read by `canplayer`), with the optional direction column that python-can's
// log writer adds ("... 123#DEADBEEF R": received, "T": transmitted): a line parser and
// formatter, a writer, a replaying transport and a recording transport decorator.
#pragma once

#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "shoring_can_driver/transport.h"
#include "shoring_common/bus_uri.h"

namespace shoring_can_driver {

struct LoggedFrame {
  double time_s = 0.0;
  std::string interface;
  CanFrame frame;
  char direction = 0;  // 'R' received, 'T' transmitted, 0: not logged
};

// Time stamps are seconds in [0, kMaxLogTimeS] (candump's are since the epoch).
constexpr double kMaxLogTimeS = 1e10;
// A replay runs at 0 (as fast as possible) or a speed factor in [kMinReplaySpeed, kMaxReplaySpeed].
constexpr double kMinReplaySpeed = 1e-3;
constexpr double kMaxReplaySpeed = 1e6;

// Parses one log line; throws std::invalid_argument naming what is wrong (a time stamp that is
// not finite, negative or beyond kMaxLogTimeS included).
LoggedFrame parseCandumpLine(const std::string& line);
std::string formatCandumpLine(const LoggedFrame& logged);

// Reads a whole log; errors (CanError) name the file and line. Empty lines and '#' comments are
// skipped; a path that is not a regular file, or a log without a frame, is refused.
std::vector<LoggedFrame> readCandumpLog(const std::string& path);

class CandumpWriter {
 public:
  CandumpWriter(const std::string& path, std::string interface);
  // Time-stamped with the wall clock; direction 'R', 'T' or 0 (no column).
  void write(const CanFrame& frame, char direction = 0);
  void write(const CanFrame& frame, double time_s, char direction);
  void flush();

 private:
  std::mutex mutex_;
  std::ofstream out_;
  std::string interface_;
};

// Receives the frames of a log, paced by their time stamps (scaled by 1/speed; speed 0 means
// as fast as possible; another speed outside [kMinReplaySpeed, kMaxReplaySpeed] or a frame
// with a bad time stamp is refused with CanError). It cannot transmit: send() drops the frame.
class ReplayTransport : public CanTransport {
 public:
  explicit ReplayTransport(const std::string& path, double speed = 1.0);
  ReplayTransport(std::vector<LoggedFrame> frames, double speed, std::string source);

  void open() override;
  void close() override;
  bool isOpen() const override { return open_; }
  bool send(const CanFrame& frame) override;
  bool receive(CanFrame& frame, std::chrono::microseconds timeout) override;
  void setFilters(const std::vector<CanFilter>& filters) override { filters_ = filters; }
  BusState state() const override { return open_ ? state_ : BusState::kClosed; }
  bool canTransmit() const override { return false; }
  std::string name() const override { return "replay:" + source_; }

  bool finished() const;
  size_t size() const { return frames_.size(); }

 private:
  std::vector<LoggedFrame> frames_;
  double speed_;
  std::string source_;
  size_t next_ = 0;
  bool open_ = false;
  BusState state_ = BusState::kActive;
  std::vector<CanFilter> filters_;
  std::chrono::steady_clock::time_point start_;
  mutable std::mutex mutex_;
};

// Passes everything to the wrapped transport and logs both directions, as candump would see
// them on the interface, each line marked T (sent) or R (received) as python-can marks them;
// canplayer ignores the column.
class RecordingTransport : public CanTransport {
 public:
  RecordingTransport(std::unique_ptr<CanTransport> inner, const std::string& path);

  void open() override { inner_->open(); }
  void close() override {
    inner_->close();
    writer_.flush();
  }
  bool isOpen() const override { return inner_->isOpen(); }
  bool send(const CanFrame& frame) override;
  bool receive(CanFrame& frame, std::chrono::microseconds timeout) override;
  void setFilters(const std::vector<CanFilter>& filters) override { inner_->setFilters(filters); }
  BusState state() const override { return inner_->state(); }
  void recover() override { inner_->recover(); }
  bool canTransmit() const override { return inner_->canTransmit(); }
  std::string name() const override { return inner_->name(); }
  void flush() { writer_.flush(); }

 private:
  std::unique_ptr<CanTransport> inner_;
  CandumpWriter writer_;
};

// Makes a transport from a bus URI (shoring_common::BusUri): "socketcan:IFACE",
// "virtual:NAME", "udp:PORT/NAME" (a bus shared by the processes of this machine) or
// "replay:FILE". With a non-empty record_path the traffic is also written to that candump log.
std::unique_ptr<CanTransport> makeTransport(const shoring_common::BusUri& uri,
                                            const std::string& record_path = "",
                                            double replay_speed = 1.0);
// The same from the URI's text; throws CanError for text that does not parse.
std::unique_ptr<CanTransport> makeTransport(const std::string& uri,
                                            const std::string& record_path = "",
                                            double replay_speed = 1.0);

}  // namespace shoring_can_driver
