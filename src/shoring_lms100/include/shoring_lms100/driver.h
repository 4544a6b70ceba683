// The LMS100 session: connect, log in, read the scan configuration, start the measurement and
// the continuous scan output, then one ScanTelegram per scan. A timeout, a dropped connection
// or a refused request ends the session with a named error; run() reconnects on its own after
// reconnect_delay_s. A telegram that does not parse is skipped and counted.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>

#include "shoring_lms100/cola.h"
#include "shoring_lms100/telegrams.h"
#include "shoring_lms100/transport.h"

namespace shoring_lms100 {

// Why a session ended (or did not start).
enum class SessionError {
  kNone,
  kConnectFailed,   // TCP connect refused, unreachable or timed out
  kConnectionLost,  // the scanner closed the connection or a send failed
  kReplyTimeout,    // no answer to a request within reply_timeout_s
  kScanTimeout,     // no scan within scan_timeout_s while streaming
  kLoginRefused,    // SetAccessMode answered 0
  kDeviceError,     // an sFA answer
  kBadReply,        // an answer that does not parse
  kNotReady,        // STlms never reached 7 (ready for measurement)
};
const char* sessionErrorName(SessionError error);  // "connect_failed", ...

class SessionFailure : public std::runtime_error {
 public:
  SessionFailure(SessionError error, const std::string& message)
      : std::runtime_error(std::string(sessionErrorName(error)) + ": " + message), error_(error) {}
  SessionError error() const { return error_; }

 private:
  SessionError error_;
};

struct DriverOptions {
  std::string host;  // required: no default address
  uint16_t port = 2111;
  double connect_timeout_s = 3.0;
  double reply_timeout_s = 2.0;
  double scan_timeout_s = 1.0;  // no scan for this long: the session ends
  double reconnect_delay_s = 1.0;
  double ready_timeout_s = 10.0;  // STlms must reach 7 within this
  // Throws std::invalid_argument naming the option (host empty, a time not finite or <= 0).
  void check() const;
};

enum class DriverState { kDisconnected, kConnecting, kStreaming };
const char* driverStateName(DriverState state);

struct DriverCounters {
  uint64_t scans = 0;
  uint64_t malformed = 0;  // sSN LMDscandata telegrams that did not parse (skipped)
  uint64_t other_telegrams = 0;
  uint64_t sessions = 0;  // sessions that reached streaming
  uint64_t failures = 0;  // sessions that ended or failed to start
  uint64_t discarded_bytes = 0;
};

struct DriverStatus {
  DriverState state = DriverState::kDisconnected;
  SessionError last_error = SessionError::kNone;
  std::string last_error_message;
  std::string last_malformed;  // the last parse error
  ScanConfig config;
  DriverCounters counters;
};

class Lms100Driver {
 public:
  using ScanCallback = std::function<void(const ScanTelegram&, const ScanConfig&)>;
  // Asked for the port before every connect (instead of options.port); throws
  // std::runtime_error saying why when there is none yet (the session fails as connect_failed).
  using PortProvider = std::function<uint16_t()>;
  Lms100Driver(Transport& transport, DriverOptions options);

  void setScanCallback(ScanCallback callback) { on_scan_ = std::move(callback); }
  void setPortProvider(PortProvider provider) { port_provider_ = std::move(provider); }

  // One session: connect and start (throws SessionFailure), then stream until stop() or an
  // error (throws SessionFailure; returns normally after stop(), having sent sEN LMDscandata 0).
  void runSession();
  // Sessions until stop(), reconnect_delay_s apart; every failure is logged and counted.
  void run();
  void stop();
  bool stopping() const { return stop_; }

  DriverStatus status() const;

 private:
  void start();
  void stream();
  std::string request(const std::string& body, const std::string& answer_prefix);
  bool nextTelegram(std::string& body, double timeout_s);
  void fail(SessionError error, const std::string& message);
  void setState(DriverState state);

  Transport& transport_;
  DriverOptions options_;
  ScanCallback on_scan_;
  PortProvider port_provider_;
  uint16_t port_ = 0;  // the port of the current session
  TelegramReader reader_;
  std::atomic<bool> stop_{false};
  std::mutex wait_mutex_;
  std::condition_variable wait_cv_;
  mutable std::mutex status_mutex_;
  DriverStatus status_;
};

}  // namespace shoring_lms100
