#include "shoring_lms100/transport.h"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

namespace shoring_lms100 {

namespace {

int toMilliseconds(double timeout_s) {
  if (!std::isfinite(timeout_s) || timeout_s <= 0) return 0;
  return static_cast<int>(std::min(timeout_s * 1000.0, 3.6e6));
}

}  // namespace

TcpTransport::~TcpTransport() { close(); }

void TcpTransport::connect(const std::string& host, uint16_t port, double timeout_s) {
  close();
  peer_ = host + ":" + std::to_string(port);
  if (host.empty()) throw TransportError("no host given");
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found);
  if (rc != 0 || found == nullptr) {
    throw TransportError(peer_ + ": cannot resolve the host: " + gai_strerror(rc));
  }
  const int fd = ::socket(found->ai_family, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) {
    freeaddrinfo(found);
    throw TransportError(peer_ + ": socket: " + std::strerror(errno));
  }
  int result = ::connect(fd, found->ai_addr, found->ai_addrlen);
  freeaddrinfo(found);
  if (result != 0 && errno == EINPROGRESS) {
    pollfd p{fd, POLLOUT, 0};
    result = ::poll(&p, 1, toMilliseconds(timeout_s));
    if (result == 0) {
      ::close(fd);
      throw TransportError(peer_ + ": connect timed out after " + std::to_string(timeout_s) + " s");
    }
    int error = 0;
    socklen_t length = sizeof error;
    getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &length);
    if (result < 0 || error != 0) {
      ::close(fd);
      throw TransportError(peer_ + ": connect: " + std::strerror(result < 0 ? errno : error));
    }
  } else if (result != 0) {
    const int error = errno;
    ::close(fd);
    throw TransportError(peer_ + ": connect: " + std::strerror(error));
  }
  int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  fd_ = fd;
}

void TcpTransport::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

void TcpTransport::send(const std::string& bytes) {
  if (fd_ < 0) throw TransportError(peer_ + ": not connected");
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 1000) <= 0) throw TransportError(peer_ + ": send timed out");
      continue;
    }
    throw TransportError(peer_ + ": send: " + std::strerror(errno));
  }
}

Transport::Receive TcpTransport::receive(std::string& out, double timeout_s) {
  if (fd_ < 0) return Receive::kClosed;
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, toMilliseconds(timeout_s));
  if (ready == 0) return Receive::kTimeout;
  if (ready < 0) return errno == EINTR ? Receive::kTimeout : Receive::kClosed;
  char buffer[16384];
  const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
  if (n > 0) {
    out.append(buffer, static_cast<std::size_t>(n));
    return Receive::kData;
  }
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
    return Receive::kTimeout;
  }
  return Receive::kClosed;  // orderly shutdown (0) or an error
}

}  // namespace shoring_lms100
