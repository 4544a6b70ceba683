// The session against a fake transport that answers as the LMS1xx telegram listing says, and
// the TCP transport against a loopback socket.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

#include "shoring_common/log.h"
#include "shoring_lms100/driver.h"

using namespace shoring_lms100;
using namespace std::chrono_literals;

namespace {

const std::string kScan =
    "sSN LMDscandata 1 1 89A27F 0 0 343 347 27477BA9 2747813B 0 0 0 0 0 9C4 168 0 1 "
    "DIST1 3F800000 00000000 FFF92230 1388 5 1F4 0 3E8 FFFF 2710 0 0 0 0 0 0";

// A scanner behind the Transport interface: answers requests from a handler, queues raw bytes,
// and drops the connection on command. Thread-safe (run() runs on its own thread).
class FakeScanner : public Transport {
 public:
  using Handler = std::function<std::vector<std::string>(const std::string& request)>;

  FakeScanner() {
    handler = [this](const std::string& request) -> std::vector<std::string> {
      if (request == "sMN SetAccessMode 03 F4724744") return {"sAN SetAccessMode 1"};
      if (request == "sRN LMPscancfg") return {"sRA LMPscancfg 9C4 1 1388 FFF92230 225510"};
      if (request == "sMN LMCstartmeas") return {"sAN LMCstartmeas 0"};
      if (request == "sRN STlms") {
        return {status_answers-- > 0 ? "sRA STlms 3 0" : "sRA STlms 7 0 8 00:00:00 8 01.01.2000"};
      }
      if (request == "sMN Run") return {"sAN Run 1"};
      if (request == "sEN LMDscandata 1") return {"sEA LMDscandata 1", kScan};
      if (request == "sEN LMDscandata 0") return {"sEA LMDscandata 0"};
      return {"sFA 1"};
    };
  }

  void connect(const std::string&, uint16_t port, double) override {
    std::lock_guard<std::mutex> lock(mutex_);
    ++connects_;
    last_port_ = port;
    if (refuse) throw TransportError("127.0.0.1:2111: connect: Connection refused");
    open_ = true;
    peer_closed_ = false;
    inbox_.clear();
  }
  void close() override {
    std::lock_guard<std::mutex> lock(mutex_);
    open_ = false;
  }
  bool isOpen() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    return open_;
  }
  void send(const std::string& bytes) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!open_ || peer_closed_) throw TransportError("send: Broken pipe");
    ASSERT_GE(bytes.size(), 2u);
    ASSERT_EQ(bytes.front(), kStx);
    ASSERT_EQ(bytes.back(), kEtx);
    const std::string body = bytes.substr(1, bytes.size() - 2);
    requests_.push_back(body);
    if (silent) return;
    for (const std::string& reply : handler(body)) inbox_ += frame(reply);
    cv_.notify_all();
  }
  Receive receive(std::string& out, double timeout_s) override {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                 [this] { return !inbox_.empty() || peer_closed_; });
    if (!inbox_.empty()) {
      out += inbox_;
      inbox_.clear();
      return Receive::kData;
    }
    return peer_closed_ ? Receive::kClosed : Receive::kTimeout;
  }

  void push(const std::string& raw) {
    std::lock_guard<std::mutex> lock(mutex_);
    inbox_ += raw;
    cv_.notify_all();
  }
  void dropConnection() {
    std::lock_guard<std::mutex> lock(mutex_);
    peer_closed_ = true;
    cv_.notify_all();
  }
  std::vector<std::string> requests() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return requests_;
  }
  int connects() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return connects_;
  }
  uint16_t lastPort() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_port_;
  }

  Handler handler;
  int status_answers = 0;  // STlms answers 3 (not ready) this many times first
  bool refuse = false;
  bool silent = false;

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::string inbox_;
  std::vector<std::string> requests_;
  bool open_ = false;
  bool peer_closed_ = false;
  int connects_ = 0;
  uint16_t last_port_ = 0;
};

DriverOptions fastOptions() {
  DriverOptions o;
  o.host = "127.0.0.1";
  o.reply_timeout_s = 0.3;
  o.scan_timeout_s = 0.5;
  o.reconnect_delay_s = 0.05;
  o.connect_timeout_s = 0.3;
  o.ready_timeout_s = 5.0;
  return o;
}

// Waits up to 20 s (generous: the machine is shared) for a condition.
bool waitFor(const std::function<bool()>& condition) {
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return condition();
}

SessionError sessionError(Lms100Driver& driver) {
  try {
    driver.runSession();
  } catch (const SessionFailure& e) {
    return e.error();
  }
  return SessionError::kNone;
}

struct QuietLog {
  QuietLog() {
    shoring_common::setLogSink(
        [](shoring_common::LogLevel, const std::string&, const std::string&) {});
  }
  ~QuietLog() { shoring_common::setLogSink({}); }
};

}  // namespace

TEST(Options, RejectBadValues) {
  FakeScanner scanner;
  DriverOptions o = fastOptions();
  o.host = "";
  EXPECT_THROW(Lms100Driver(scanner, o), std::invalid_argument);
  o = fastOptions();
  o.scan_timeout_s = std::nan("");
  EXPECT_THROW(Lms100Driver(scanner, o), std::invalid_argument);
  o = fastOptions();
  o.reconnect_delay_s = 0.0;
  EXPECT_THROW(Lms100Driver(scanner, o), std::invalid_argument);
}

TEST(Session, StartsInTheListingsOrderAndStreams) {
  QuietLog quiet;
  FakeScanner scanner;
  scanner.status_answers = 2;  // not ready twice
  Lms100Driver driver(scanner, fastOptions());
  std::vector<uint32_t> counters;
  driver.setScanCallback([&](const ScanTelegram& t, const ScanConfig& c) {
    EXPECT_EQ(c.readings(), 541u);
    counters.push_back(t.scan_counter);
    if (counters.size() == 2) driver.stop();
  });
  std::thread pusher([&] {
    waitFor([&] { return driver.status().state == DriverState::kStreaming; });
    scanner.push(frame(kScan));
  });
  driver.runSession();  // returns after stop()
  pusher.join();
  EXPECT_EQ(counters.size(), 2u);
  const std::vector<std::string> expected = {"sMN SetAccessMode 03 F4724744",
                                             "sRN LMPscancfg",
                                             "sMN LMCstartmeas",
                                             "sRN STlms",
                                             "sRN STlms",
                                             "sRN STlms",
                                             "sMN Run",
                                             "sEN LMDscandata 1",
                                             "sEN LMDscandata 0"};
  EXPECT_EQ(scanner.requests(), expected);
  EXPECT_EQ(driver.status().state, DriverState::kDisconnected);
  EXPECT_EQ(driver.status().counters.scans, 2u);
  EXPECT_FALSE(scanner.isOpen());
}

TEST(Session, NamedStartFailures) {
  QuietLog quiet;
  {
    FakeScanner scanner;
    scanner.refuse = true;
    Lms100Driver driver(scanner, fastOptions());
    EXPECT_EQ(sessionError(driver), SessionError::kConnectFailed);
  }
  {
    FakeScanner scanner;
    scanner.silent = true;
    Lms100Driver driver(scanner, fastOptions());
    EXPECT_EQ(sessionError(driver), SessionError::kReplyTimeout);
    EXPECT_FALSE(scanner.isOpen());
  }
  {
    FakeScanner scanner;
    auto normal = scanner.handler;
    scanner.handler = [normal](const std::string& r) -> std::vector<std::string> {
      if (r == "sMN SetAccessMode 03 F4724744") return {"sAN SetAccessMode 0"};
      return normal(r);
    };
    Lms100Driver driver(scanner, fastOptions());
    EXPECT_EQ(sessionError(driver), SessionError::kLoginRefused);
  }
  {
    FakeScanner scanner;
    auto normal = scanner.handler;
    scanner.handler = [normal](const std::string& r) -> std::vector<std::string> {
      if (r == "sRN LMPscancfg") return {"sFA 2"};
      return normal(r);
    };
    Lms100Driver driver(scanner, fastOptions());
    EXPECT_EQ(sessionError(driver), SessionError::kDeviceError);
  }
  {
    FakeScanner scanner;
    auto normal = scanner.handler;
    scanner.handler = [normal](const std::string& r) -> std::vector<std::string> {
      if (r == "sRN LMPscancfg") return {"sRA LMPscancfg 9C4 1 1388 FFF92230"};
      return normal(r);
    };
    Lms100Driver driver(scanner, fastOptions());
    EXPECT_EQ(sessionError(driver), SessionError::kBadReply);
  }
  {
    FakeScanner scanner;
    scanner.status_answers = 1000000;
    DriverOptions o = fastOptions();
    o.ready_timeout_s = 0.5;
    Lms100Driver driver(scanner, o);
    EXPECT_EQ(sessionError(driver), SessionError::kNotReady);
  }
}

TEST(Session, SkipsStaleScanDataWhileWaitingForAnAnswer) {
  QuietLog quiet;
  FakeScanner scanner;
  auto normal = scanner.handler;
  // scan data of an earlier session still arrives before each answer
  scanner.handler = [normal](const std::string& r) {
    std::vector<std::string> replies = {kScan};
    for (const auto& reply : normal(r)) replies.push_back(reply);
    return replies;
  };
  Lms100Driver driver(scanner, fastOptions());
  driver.setScanCallback([&](const ScanTelegram&, const ScanConfig&) { driver.stop(); });
  driver.runSession();
  EXPECT_GE(driver.status().counters.other_telegrams, 6u);
  EXPECT_EQ(driver.status().counters.scans, 1u);
}

TEST(Session, MalformedTelegramIsSkippedAndCounted) {
  QuietLog quiet;
  FakeScanner scanner;
  auto normal = scanner.handler;
  scanner.handler = [normal](const std::string& r) -> std::vector<std::string> {
    if (r == "sEN LMDscandata 1") {
      return {"sEA LMDscandata 1", "sSN LMDscandata 1 1 89A27F 0 0 3G3", kScan};
    }
    return normal(r);
  };
  Lms100Driver driver(scanner, fastOptions());
  int scans = 0;
  driver.setScanCallback([&](const ScanTelegram&, const ScanConfig&) {
    ++scans;
    driver.stop();
  });
  driver.runSession();
  EXPECT_EQ(scans, 1);
  const DriverStatus status = driver.status();
  EXPECT_EQ(status.counters.malformed, 1u);
  EXPECT_NE(status.last_malformed.find("bad_number"), std::string::npos) << status.last_malformed;
}

TEST(Session, ScanTimeoutAndDroppedConnection) {
  QuietLog quiet;
  {
    FakeScanner scanner;
    auto normal = scanner.handler;
    scanner.handler = [normal](const std::string& r) -> std::vector<std::string> {
      if (r == "sEN LMDscandata 1") return {"sEA LMDscandata 1"};  // then nothing
      return normal(r);
    };
    Lms100Driver driver(scanner, fastOptions());
    EXPECT_EQ(sessionError(driver), SessionError::kScanTimeout);
  }
  {
    FakeScanner scanner;
    Lms100Driver driver(scanner, fastOptions());
    driver.setScanCallback(
        [&](const ScanTelegram&, const ScanConfig&) { scanner.dropConnection(); });
    EXPECT_EQ(sessionError(driver), SessionError::kConnectionLost);
  }
}

TEST(Run, ReconnectsAfterTheConnectionDrops) {
  QuietLog quiet;
  FakeScanner scanner;
  Lms100Driver driver(scanner, fastOptions());
  std::atomic<int> scans{0};
  driver.setScanCallback([&](const ScanTelegram&, const ScanConfig&) {
    if (++scans == 1) scanner.dropConnection();
  });
  std::thread runner([&] { driver.run(); });
  EXPECT_TRUE(waitFor([&] { return scans.load() >= 2; }));
  driver.stop();
  runner.join();
  const DriverStatus status = driver.status();
  EXPECT_GE(status.counters.sessions, 2u);
  EXPECT_GE(status.counters.failures, 1u);
  EXPECT_EQ(status.last_error, SessionError::kConnectionLost);
  EXPECT_GE(scanner.connects(), 2);
}

TEST(Run, KeepsTryingWhileTheScannerRefuses) {
  QuietLog quiet;
  FakeScanner scanner;
  scanner.refuse = true;
  Lms100Driver driver(scanner, fastOptions());
  std::thread runner([&] { driver.run(); });
  EXPECT_TRUE(waitFor([&] { return scanner.connects() >= 3; }));
  EXPECT_EQ(driver.status().last_error, SessionError::kConnectFailed);
  driver.stop();
  runner.join();  // stop() ends the reconnect wait at once
}

TEST(Run, AsksThePortProviderBeforeEveryConnect) {
  QuietLog quiet;
  FakeScanner scanner;
  Lms100Driver driver(scanner, fastOptions());
  std::atomic<int> asked{0};
  driver.setPortProvider([&]() -> uint16_t {
    if (++asked < 3) throw std::runtime_error("/lms100_simulator/bound_port is not set");
    return 21999;
  });
  std::atomic<int> scans{0};
  driver.setScanCallback([&](const ScanTelegram&, const ScanConfig&) { ++scans; });
  std::thread runner([&] { driver.run(); });
  EXPECT_TRUE(waitFor([&] { return scans.load() >= 1; }));
  driver.stop();
  runner.join();
  EXPECT_EQ(scanner.lastPort(), 21999);
  EXPECT_EQ(scanner.connects(), 1);  // no connect without a port
  const DriverStatus status = driver.status();
  EXPECT_EQ(status.last_error, SessionError::kConnectFailed);
  EXPECT_NE(status.last_error_message.find("bound_port is not set"), std::string::npos);
  EXPECT_EQ(status.counters.failures, 2u);
}

TEST(Tcp, ConnectRefusedSendAndReceive) {
  const int listener = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(listener, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  ASSERT_EQ(::bind(listener, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  socklen_t length = sizeof address;
  ASSERT_EQ(::getsockname(listener, reinterpret_cast<sockaddr*>(&address), &length), 0);
  const uint16_t port = ntohs(address.sin_port);

  TcpTransport tcp;
  // bound but not listening: refused
  EXPECT_THROW(tcp.connect("127.0.0.1", port, 2.0), TransportError);
  ASSERT_EQ(::listen(listener, 1), 0);
  tcp.connect("127.0.0.1", port, 5.0);
  ASSERT_TRUE(tcp.isOpen());
  const int peer = ::accept(listener, nullptr, nullptr);
  ASSERT_GE(peer, 0);
  tcp.send(frame("sRN LMPscancfg"));
  char buffer[64];
  const ssize_t n = ::recv(peer, buffer, sizeof buffer, 0);
  EXPECT_EQ(std::string(buffer, n > 0 ? n : 0), frame("sRN LMPscancfg"));
  std::string received;
  EXPECT_EQ(tcp.receive(received, 0.05), Transport::Receive::kTimeout);
  ASSERT_EQ(::send(peer, "\x02sAN Run 1\x03", 11, 0), 11);
  EXPECT_EQ(tcp.receive(received, 10.0), Transport::Receive::kData);
  EXPECT_EQ(received, frame("sAN Run 1"));
  ::close(peer);
  EXPECT_EQ(tcp.receive(received, 10.0), Transport::Receive::kClosed);
  tcp.close();
  EXPECT_FALSE(tcp.isOpen());
  ::close(listener);
}
