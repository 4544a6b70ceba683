#include "shoring_lms100/driver.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "shoring_lms100/logging.h"

namespace shoring_lms100 {

using Clock = std::chrono::steady_clock;

const char* sessionErrorName(SessionError error) {
  switch (error) {
    case SessionError::kNone:
      return "none";
    case SessionError::kConnectFailed:
      return "connect_failed";
    case SessionError::kConnectionLost:
      return "connection_lost";
    case SessionError::kReplyTimeout:
      return "reply_timeout";
    case SessionError::kScanTimeout:
      return "scan_timeout";
    case SessionError::kLoginRefused:
      return "login_refused";
    case SessionError::kDeviceError:
      return "device_error";
    case SessionError::kBadReply:
      return "bad_reply";
    case SessionError::kNotReady:
      return "not_ready";
  }
  return "unknown";
}

const char* driverStateName(DriverState state) {
  switch (state) {
    case DriverState::kDisconnected:
      return "disconnected";
    case DriverState::kConnecting:
      return "connecting";
    case DriverState::kStreaming:
      return "streaming";
  }
  return "unknown";
}

void DriverOptions::check() const {
  if (host.empty()) throw std::invalid_argument("host: no scanner address given");
  if (port == 0) throw std::invalid_argument("port: must be 1..65535");
  const std::pair<const char*, double> times[] = {{"connect_timeout_s", connect_timeout_s},
                                                  {"reply_timeout_s", reply_timeout_s},
                                                  {"scan_timeout_s", scan_timeout_s},
                                                  {"reconnect_delay_s", reconnect_delay_s},
                                                  {"ready_timeout_s", ready_timeout_s}};
  for (const auto& [name, value] : times) {
    if (!std::isfinite(value) || value <= 0.0 || value > 3600.0) {
      throw std::invalid_argument(std::string(name) + " is " + std::to_string(value) +
                                  ": give a finite time in (0, 3600] s");
    }
  }
}

Lms100Driver::Lms100Driver(Transport& transport, DriverOptions options)
    : transport_(transport), options_(std::move(options)) {
  options_.check();
  port_ = options_.port;
}

DriverStatus Lms100Driver::status() const {
  std::lock_guard<std::mutex> lock(status_mutex_);
  return status_;
}

void Lms100Driver::setState(DriverState state) {
  std::lock_guard<std::mutex> lock(status_mutex_);
  status_.state = state;
}

void Lms100Driver::fail(SessionError error, const std::string& message) {
  throw SessionFailure(error, options_.host + ":" + std::to_string(port_) + ": " + message);
}

bool Lms100Driver::nextTelegram(std::string& body, double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (true) {
    if (reader_.next(body)) return true;
    if (stop_) return false;
    const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (left <= 0) return false;
    std::string bytes;
    // short slices so that stop() is noticed
    switch (transport_.receive(bytes, std::min(left, 0.1))) {
      case Transport::Receive::kData: {
        reader_.feed(bytes);
        std::lock_guard<std::mutex> lock(status_mutex_);
        status_.counters.discarded_bytes = reader_.discardedBytes();
        break;
      }
      case Transport::Receive::kTimeout:
        break;
      case Transport::Receive::kClosed:
        fail(SessionError::kConnectionLost, "the scanner closed the connection");
    }
  }
}

std::string Lms100Driver::request(const std::string& body, const std::string& answer_prefix) {
  try {
    transport_.send(frame(body));
  } catch (const TransportError& e) {
    fail(SessionError::kConnectionLost, e.what());
  }
  const auto deadline = Clock::now() + std::chrono::duration<double>(options_.reply_timeout_s);
  std::string reply;
  while (true) {
    const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (stop_) fail(SessionError::kReplyTimeout, "stopped while waiting for '" + body + "'");
    if (left <= 0 || !nextTelegram(reply, left)) {
      if (stop_) continue;
      fail(SessionError::kReplyTimeout,
           "no answer to '" + body + "' within " + std::to_string(options_.reply_timeout_s) + " s");
    }
    if (reply.compare(0, answer_prefix.size(), answer_prefix) == 0) return reply;
    if (deviceErrorCode(reply) >= 0) {
      fail(SessionError::kDeviceError,
           "the scanner answered '" + reply.substr(0, 40) + "' to '" + body + "'");
    }
    // scan data still streaming from an earlier session, or another event: skip it
    std::lock_guard<std::mutex> lock(status_mutex_);
    ++status_.counters.other_telegrams;
  }
}

void Lms100Driver::start() {
  setState(DriverState::kConnecting);
  reader_.clear();
  if (port_provider_) {
    try {
      port_ = port_provider_();
    } catch (const std::exception& e) {
      fail(SessionError::kConnectFailed, std::string("no port: ") + e.what());
    }
    if (port_ == 0) fail(SessionError::kConnectFailed, "no port: the provider gave 0");
  }
  try {
    transport_.connect(options_.host, port_, options_.connect_timeout_s);
  } catch (const TransportError& e) {
    fail(SessionError::kConnectFailed, e.what());
  }
  ScanConfig config;
  try {
    if (!parseAccessModeReply(request(loginRequest(), "sAN SetAccessMode"))) {
      fail(SessionError::kLoginRefused, "SetAccessMode (authorized client) answered 0");
    }
    config = parseScanConfig(request(scanConfigRequest(), "sRA LMPscancfg"));
    request(startMeasurementRequest(), "sAN LMCstartmeas");
    const auto ready_deadline =
        Clock::now() + std::chrono::duration<double>(options_.ready_timeout_s);
    uint32_t state = 0;
    while ((state = parseStatusReply(request(statusRequest(), "sRA STlms"))) != 7) {
      if (Clock::now() > ready_deadline || stop_) {
        fail(SessionError::kNotReady, "STlms stayed at " + std::to_string(state) +
                                          ", not 7 (ready for measurement), for " +
                                          std::to_string(options_.ready_timeout_s) + " s");
      }
      std::unique_lock<std::mutex> lock(wait_mutex_);
      wait_cv_.wait_for(lock, std::chrono::milliseconds(200), [this] { return stop_.load(); });
    }
    request(runRequest(), "sAN Run");
    request(scanDataRequest(true), "sEA LMDscandata");
  } catch (const ParseError& e) {
    fail(SessionError::kBadReply, e.what());
  }
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    status_.config = config;
    status_.state = DriverState::kStreaming;
    ++status_.counters.sessions;
  }
  LMS_INFO("LMS100 at " << options_.host << ":" << port_ << " streaming: " << config.frequencyHz()
                        << " Hz, " << config.resolutionDeg() << " deg from "
                        << config.startAngleDeg() << " to " << config.stopAngleDeg() << " deg");
}

void Lms100Driver::stream() {
  const ScanConfig config = status().config;
  std::string body;
  while (!stop_) {
    if (!nextTelegram(body, options_.scan_timeout_s)) {
      if (stop_) break;
      fail(SessionError::kScanTimeout,
           "no scan for " + std::to_string(options_.scan_timeout_s) + " s");
    }
    if (body.compare(0, 15, "sSN LMDscandata") != 0) {
      std::lock_guard<std::mutex> lock(status_mutex_);
      ++status_.counters.other_telegrams;
      continue;
    }
    ScanTelegram telegram;
    try {
      telegram = parseScanData(body);
    } catch (const ParseError& e) {
      uint64_t count = 0;
      {
        std::lock_guard<std::mutex> lock(status_mutex_);
        count = ++status_.counters.malformed;
        status_.last_malformed = e.what();
      }
      LMS_WARN("skipped a scan telegram that does not parse (" << count
                                                               << " so far): " << e.what());
      continue;
    }
    {
      std::lock_guard<std::mutex> lock(status_mutex_);
      ++status_.counters.scans;
    }
    if (on_scan_) on_scan_(telegram, config);
  }
  // stopped: end the stream politely, do not wait long for the answer
  try {
    transport_.send(frame(scanDataRequest(false)));
  } catch (const TransportError&) {
  }
}

void Lms100Driver::runSession() {
  try {
    start();
    stream();
  } catch (...) {
    transport_.close();
    setState(DriverState::kDisconnected);
    throw;
  }
  transport_.close();
  setState(DriverState::kDisconnected);
}

void Lms100Driver::run() {
  while (!stop_) {
    try {
      runSession();
    } catch (const SessionFailure& e) {
      {
        std::lock_guard<std::mutex> lock(status_mutex_);
        status_.last_error = e.error();
        status_.last_error_message = e.what();
        ++status_.counters.failures;
      }
      LMS_WARN(e.what() << "; reconnecting in " << options_.reconnect_delay_s << " s");
    }
    if (stop_) break;
    std::unique_lock<std::mutex> lock(wait_mutex_);
    wait_cv_.wait_for(lock, std::chrono::duration<double>(options_.reconnect_delay_s),
                      [this] { return stop_.load(); });
  }
}

void Lms100Driver::stop() {
  stop_ = true;
  wait_cv_.notify_all();
}

}  // namespace shoring_lms100
