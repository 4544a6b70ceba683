#include "shoring_can_driver/udp_bus_transport.h"

#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <poll.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include <random>

#include "shoring_can_driver/canopen.h"
#include "shoring_can_driver/logging.h"

namespace shoring_can_driver {
namespace {

constexpr uint8_t kMagic[4] = {'S', 'C', 'D', 'U'};
constexpr uint8_t kVersion = 1;

uint64_t fnv1a(const std::string& text) {
  uint64_t hash = 1469598103934665603ull;
  for (unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  return hash;
}

}  // namespace

UdpBusTransport::UdpBusTransport(uint16_t port, const std::string& bus_name)
    : spec_(std::to_string(port) + (bus_name.empty() ? "" : "/" + bus_name)), port_(port) {
  if (port < 1024) {
    throw CanError("udp bus '" + spec_ + "': the port must be a number in 1024..65535");
  }
  bus_hash_ = fnv1a(bus_name);
  std::random_device random;
  sender_id_ = (uint64_t(random()) << 32) ^ random() ^ (uint64_t(getpid()) << 16);
}

UdpBusTransport::~UdpBusTransport() { close(); }

void UdpBusTransport::open() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ >= 0) return;
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) throw CanError(name() + ": socket failed: " + strerror(errno));
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  ::setsockopt(fd, SOL_SOCKET, SO_BROADCAST, &one, sizeof(one));
  const int buffer = 4 << 20;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &buffer, sizeof(buffer));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port_);
  addr.sin_addr.s_addr = htonl(INADDR_ANY);  // loopback broadcasts reach only wildcard binds
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) {
    const std::string err = strerror(errno);
    ::close(fd);
    throw CanError(name() + ": bind to UDP port " + std::to_string(port_) + " failed: " + err);
  }
  fd_ = fd;
  state_ = BusState::kActive;
}

void UdpBusTransport::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  state_ = BusState::kClosed;
}

bool UdpBusTransport::isOpen() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fd_ >= 0;
}

bool UdpBusTransport::send(const CanFrame& frame) {
  int fd;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fd = fd_;
  }
  if (fd < 0 || state_.load() == BusState::kBusOff) return false;
  // magic (4) | version (1) | bus hash (8) | sender (8) | flags (1) | id (4) | dlc (1) | data (8)
  uint8_t datagram[kDatagramSize] = {};
  memcpy(datagram, kMagic, 4);
  datagram[4] = kVersion;
  canopen::writeLe(datagram + 5, 8, bus_hash_);
  canopen::writeLe(datagram + 13, 8, sender_id_);
  datagram[21] =
      uint8_t((frame.is_extended ? 1 : 0) | (frame.is_rtr ? 2 : 0) | (frame.is_error ? 4 : 0));
  canopen::writeLe(datagram + 22, 4, frame.id);
  datagram[26] = frame.dlc;
  memcpy(datagram + 27, frame.data.data(), 8);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port_);
  to.sin_addr.s_addr = htonl(0x7FFFFFFF);  // 127.255.255.255
  const ssize_t n =
      ::sendto(fd, datagram, sizeof(datagram), 0, reinterpret_cast<sockaddr*>(&to), sizeof(to));
  if (n != ssize_t(sizeof(datagram))) {
    SCD_WARN(name() << ": sendto failed: " << strerror(errno));
    return false;
  }
  return true;
}

bool UdpBusTransport::receive(CanFrame& frame, std::chrono::microseconds timeout) {
  int fd;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fd = fd_;
  }
  if (fd < 0) return false;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    pollfd pfd{fd, POLLIN, 0};
    if (::poll(&pfd, 1, int(std::max<int64_t>(0, left.count()))) <= 0) return false;
    uint8_t datagram[kDatagramSize];
    sockaddr_in from{};
    socklen_t from_length = sizeof(from);
    const ssize_t n = ::recvfrom(fd, datagram, sizeof(datagram), 0,
                                 reinterpret_cast<sockaddr*>(&from), &from_length);
    const bool loopback = (ntohl(from.sin_addr.s_addr) >> 24) == 127;
    if (n == ssize_t(sizeof(datagram)) && loopback && memcmp(datagram, kMagic, 4) == 0 &&
        datagram[4] == kVersion && canopen::readLe(datagram + 5, 8) == bus_hash_ &&
        canopen::readLe(datagram + 13, 8) != sender_id_ && datagram[26] <= 8) {
      CanFrame f;
      f.is_extended = datagram[21] & 1;
      f.is_rtr = datagram[21] & 2;
      f.is_error = datagram[21] & 4;
      f.id = uint32_t(canopen::readLe(datagram + 22, 4));
      f.dlc = datagram[26];
      memcpy(f.data.data(), datagram + 27, 8);
      std::vector<CanFilter> filters;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        filters = filters_;
      }
      if (f.is_error) state_ = busStateAfterError(f, state_.load());
      if (passesFilters(f, filters)) {
        frame = f;
        return true;
      }
    }
    if (std::chrono::steady_clock::now() >= deadline) return false;
  }
}

void UdpBusTransport::setFilters(const std::vector<CanFilter>& filters) {
  std::lock_guard<std::mutex> lock(mutex_);
  filters_ = filters;
}

BusState UdpBusTransport::state() const { return state_.load(); }

void UdpBusTransport::recover() {
  close();
  open();
}

}  // namespace shoring_can_driver
