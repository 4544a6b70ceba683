// The byte stream to the scanner, behind a small interface so that the driver runs against a
// fake in tests. TcpTransport is the real one (CoLa-A on TCP port 2111).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace shoring_lms100 {

class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Transport {
 public:
  enum class Receive { kData, kTimeout, kClosed };
  virtual ~Transport() = default;
  // Throws TransportError (refused, unreachable, timeout, bad address) naming host and port.
  virtual void connect(const std::string& host, uint16_t port, double timeout_s) = 0;
  virtual void close() = 0;
  virtual bool isOpen() const = 0;
  // Throws TransportError when the connection is gone.
  virtual void send(const std::string& bytes) = 0;
  // Appends what arrives within timeout_s to out.
  virtual Receive receive(std::string& out, double timeout_s) = 0;
};

class TcpTransport : public Transport {
 public:
  TcpTransport() = default;
  ~TcpTransport() override;
  TcpTransport(const TcpTransport&) = delete;
  TcpTransport& operator=(const TcpTransport&) = delete;
  // host: a numeric IPv4 address or a name resolved with getaddrinfo.
  void connect(const std::string& host, uint16_t port, double timeout_s) override;
  void close() override;
  bool isOpen() const override { return fd_ >= 0; }
  void send(const std::string& bytes) override;
  Receive receive(std::string& out, double timeout_s) override;

 private:
  int fd_ = -1;
  std::string peer_;
};

}  // namespace shoring_lms100
