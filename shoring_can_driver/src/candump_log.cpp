#include "shoring_can_driver/candump_log.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "shoring_can_driver/logging.h"
#include "shoring_can_driver/socketcan_transport.h"
#include "shoring_can_driver/udp_bus_transport.h"
#include "shoring_can_driver/virtual_bus.h"

namespace shoring_can_driver {
namespace {

uint32_t parseHex(const std::string& text, const std::string& what) {
  if (text.empty()) throw std::invalid_argument("empty " + what);
  if (text.size() > 8) throw std::invalid_argument(what + " '" + text + "' is longer than 32 bits");
  for (char c : text) {
    if (!isxdigit(static_cast<unsigned char>(c))) {
      throw std::invalid_argument(what + " '" + text + "' is not hexadecimal");
    }
  }
  return static_cast<uint32_t>(std::stoul(text, nullptr, 16));
}

double wallClockSeconds() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

}  // namespace

LoggedFrame parseCandumpLine(const std::string& line) {
  LoggedFrame logged;
  if (line.size() < 3 || line[0] != '(') {
    throw std::invalid_argument("expected '(seconds.micros) iface id#data', got '" + line + "'");
  }
  const size_t close = line.find(')');
  if (close == std::string::npos) throw std::invalid_argument("no ')' after the time stamp");
  try {
    size_t used = 0;
    logged.time_s = std::stod(line.substr(1, close - 1), &used);
    if (used != close - 1) throw std::invalid_argument("trailing characters");
  } catch (const std::exception&) {
    throw std::invalid_argument("bad time stamp '" + line.substr(1, close - 1) + "'");
  }
  // Seconds since the epoch (candump) or since the start; NaN, infinities, negative or
  // far-future stamps would break the pacing.
  if (!std::isfinite(logged.time_s) || logged.time_s < 0 || logged.time_s > kMaxLogTimeS) {
    throw std::invalid_argument("time stamp '" + line.substr(1, close - 1) +
                                "' is not a finite number of seconds in [0, 1e10]");
  }
  const size_t if_start = line.find_first_not_of(' ', close + 1);
  const size_t if_end = line.find(' ', if_start);
  if (if_start == std::string::npos || if_end == std::string::npos) {
    throw std::invalid_argument("missing interface or frame in '" + line + "'");
  }
  logged.interface = line.substr(if_start, if_end - if_start);
  std::string frame_text = line.substr(if_end + 1);
  while (!frame_text.empty() && isspace(static_cast<unsigned char>(frame_text.back()))) {
    frame_text.pop_back();
  }
  // python-can's writer: "<frame> R" (received) or "<frame> T" (transmitted).
  const size_t gap = frame_text.find_first_of(" \t");
  if (gap != std::string::npos) {
    const size_t column = frame_text.find_first_not_of(" \t", gap);
    const std::string direction = frame_text.substr(column);
    if (direction != "R" && direction != "T") {
      throw std::invalid_argument("'" + direction +
                                  "' after the frame is not a direction (R or T)");
    }
    logged.direction = direction[0];
    frame_text.erase(gap);
  }
  const size_t hash = frame_text.find('#');
  if (hash == std::string::npos)
    throw std::invalid_argument("no '#' in frame '" + frame_text + "'");
  if (frame_text.compare(hash, 2, "##") == 0) {
    throw std::invalid_argument("CAN FD frame '" + frame_text + "' is not supported");
  }
  const std::string id_text = frame_text.substr(0, hash);
  std::string data_text = frame_text.substr(hash + 1);
  CanFrame& frame = logged.frame;
  const uint32_t raw_id = parseHex(id_text, "CAN id");
  if (id_text.size() == 3) {
    if (raw_id > 0x7FF) throw std::invalid_argument("standard id '" + id_text + "' > 7FF");
    frame.id = raw_id;
  } else if (id_text.size() == 8) {
    if (raw_id & 0x20000000u) {
      frame.is_error = true;
      frame.id = raw_id & 0x1FFFFFFFu;
    } else {
      frame.is_extended = true;
      frame.id = raw_id & 0x1FFFFFFFu;
    }
  } else {
    throw std::invalid_argument("CAN id '" + id_text + "' must have 3 or 8 hex digits");
  }
  if (!data_text.empty() && (data_text[0] == 'R' || data_text[0] == 'r')) {
    frame.is_rtr = true;
    frame.dlc =
        data_text.size() > 1 ? static_cast<uint8_t>(parseHex(data_text.substr(1), "dlc")) : 0;
    if (frame.dlc > 8) throw std::invalid_argument("RTR length > 8");
    return logged;
  }
  std::string hex;
  for (char c : data_text) {
    if (c != '.') hex += c;
  }
  if (hex.size() % 2 != 0) throw std::invalid_argument("odd number of hex digits in data");
  if (hex.size() > 16) throw std::invalid_argument("more than 8 data bytes");
  frame.dlc = static_cast<uint8_t>(hex.size() / 2);
  for (unsigned i = 0; i < frame.dlc; ++i) {
    frame.data[i] = static_cast<uint8_t>(parseHex(hex.substr(2 * i, 2), "data byte"));
  }
  return logged;
}

std::string formatCandumpLine(const LoggedFrame& logged) {
  char stamp[48];
  std::snprintf(stamp, sizeof(stamp), "(%.6f) ", logged.time_s);
  std::string line = std::string(stamp) + logged.interface + " " + toString(logged.frame);
  if (logged.direction) line += std::string(" ") + logged.direction;
  return line;
}

std::vector<LoggedFrame> readCandumpLog(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw CanError("candump log '" + path + "' does not exist");
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw CanError("candump log '" + path + "' is not a regular file");
  }
  std::ifstream in(path);
  if (!in) throw CanError("candump log '" + path + "' cannot be opened");
  std::vector<LoggedFrame> frames;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.size() > 256) {
      throw CanError("candump log " + path + ":" + std::to_string(number) + ": a line of " +
                     std::to_string(line.size()) + " characters is no candump line");
    }
    if (line.empty() || line[0] == '#') continue;
    try {
      frames.push_back(parseCandumpLine(line));
    } catch (const std::invalid_argument& e) {
      throw CanError("candump log " + path + ":" + std::to_string(number) + ": " + e.what());
    }
  }
  if (frames.empty()) throw CanError("candump log '" + path + "' holds no frames");
  return frames;
}

CandumpWriter::CandumpWriter(const std::string& path, std::string interface)
    : out_(path), interface_(std::move(interface)) {
  if (!out_) throw CanError("cannot write candump log '" + path + "'");
}

void CandumpWriter::write(const CanFrame& frame, char direction) {
  write(frame, wallClockSeconds(), direction);
}

void CandumpWriter::write(const CanFrame& frame, double time_s, char direction) {
  std::lock_guard<std::mutex> lock(mutex_);
  // One line at a time reaches the file, so a log stays readable up to the last frame even
  // when the process dies or another reads it while it grows.
  out_ << formatCandumpLine({time_s, interface_, frame, direction}) << '\n' << std::flush;
}

void CandumpWriter::flush() {
  std::lock_guard<std::mutex> lock(mutex_);
  out_.flush();
}

ReplayTransport::ReplayTransport(const std::string& path, double speed)
    : ReplayTransport(readCandumpLog(path), speed, path) {}

ReplayTransport::ReplayTransport(std::vector<LoggedFrame> frames, double speed, std::string source)
    : frames_(std::move(frames)), speed_(speed), source_(std::move(source)) {
  if (!std::isfinite(speed) || speed < 0 || (speed > 0 && speed < kMinReplaySpeed) ||
      speed > kMaxReplaySpeed) {
    throw CanError("replay of " + source_ + ": speed " + std::to_string(speed) +
                   " is not 0 (as fast as possible) or a finite factor in [0.001, 1000000]");
  }
  for (const auto& f : frames_) {
    if (!std::isfinite(f.time_s) || f.time_s < 0 || f.time_s > kMaxLogTimeS) {
      throw CanError("replay of " + source_ + ": a frame's time stamp is " +
                     std::to_string(f.time_s) + " s (not finite in [0, 1e10])");
    }
  }
}

void ReplayTransport::open() {
  std::lock_guard<std::mutex> lock(mutex_);
  open_ = true;
  next_ = 0;
  start_ = std::chrono::steady_clock::now();
}

void ReplayTransport::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  open_ = false;
}

bool ReplayTransport::send(const CanFrame& frame) {
  SCD_DEBUG(name() << ": replay is listen-only, not sending " << toString(frame));
  return false;
}

bool ReplayTransport::finished() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return next_ >= frames_.size();
}

bool ReplayTransport::receive(CanFrame& frame, std::chrono::microseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!open_) return false;
    if (next_ >= frames_.size()) {
      lock.unlock();
      std::this_thread::sleep_until(deadline);
      return false;
    }
    const LoggedFrame& logged = frames_[next_];
    if (speed_ > 0) {
      const double offset_s = (logged.time_s - frames_.front().time_s) / speed_;
      const auto due = start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(offset_s));
      if (due > deadline) {
        lock.unlock();
        std::this_thread::sleep_until(deadline);
        return false;
      }
      lock.unlock();
      std::this_thread::sleep_until(due);
      lock.lock();
      if (!open_ || next_ >= frames_.size()) return false;
    }
    const LoggedFrame& current = frames_[next_++];
    if (current.frame.is_error) state_ = busStateAfterError(current.frame, state_);
    if (!passesFilters(current.frame, filters_)) continue;
    frame = current.frame;
    return true;
  }
}

RecordingTransport::RecordingTransport(std::unique_ptr<CanTransport> inner, const std::string& path)
    : inner_(std::move(inner)), writer_(path, "can0") {}

bool RecordingTransport::send(const CanFrame& frame) {
  const bool sent = inner_->send(frame);
  if (sent) writer_.write(frame, 'T');
  return sent;
}

bool RecordingTransport::receive(CanFrame& frame, std::chrono::microseconds timeout) {
  if (!inner_->receive(frame, timeout)) return false;
  writer_.write(frame, 'R');
  return true;
}

std::unique_ptr<CanTransport> makeTransport(const shoring_common::BusUri& uri,
                                            const std::string& record_path, double replay_speed) {
  using Scheme = shoring_common::BusUri::Scheme;
  std::unique_ptr<CanTransport> transport;
  switch (uri.scheme) {
    case Scheme::kSocketCan:
      transport = std::make_unique<SocketCanTransport>(uri.interface);
      break;
    case Scheme::kVirtual:
      transport = std::make_unique<VirtualTransport>(VirtualBus::get(uri.name));
      break;
    case Scheme::kUdp:
      transport = std::make_unique<UdpBusTransport>(uri.port, uri.name);
      break;
    case Scheme::kReplay:
      transport = std::make_unique<ReplayTransport>(uri.path, replay_speed);
      break;
  }
  if (!record_path.empty()) {
    transport = std::make_unique<RecordingTransport>(std::move(transport), record_path);
  }
  return transport;
}

std::unique_ptr<CanTransport> makeTransport(const std::string& uri, const std::string& record_path,
                                            double replay_speed) {
  shoring_common::BusUri parsed;
  try {
    parsed = shoring_common::BusUri::parse(uri);
  } catch (const shoring_common::BusUriError& e) {
    throw CanError(e.what());
  }
  return makeTransport(parsed, record_path, replay_speed);
}

}  // namespace shoring_can_driver
