#include "shoring_can_driver/socketcan_transport.h"

#include <errno.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include "shoring_can_driver/logging.h"

namespace shoring_can_driver {

static_assert(can_error::kBusOff == CAN_ERR_BUSOFF, "error classes follow <linux/can/error.h>");
static_assert(can_error::kRestarted == CAN_ERR_RESTARTED, "error classes follow linux");
static_assert(can_error::kCtrlRxPassive == CAN_ERR_CRTL_RX_PASSIVE, "details follow linux");

SocketCanTransport::SocketCanTransport(std::string interface_name)
    : interface_(std::move(interface_name)) {}

SocketCanTransport::~SocketCanTransport() { close(); }

bool SocketCanTransport::kernelSupportsCan(std::string* reason) {
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    if (reason) {
      *reason = std::string("socket(PF_CAN, SOCK_RAW, CAN_RAW) failed: ") + strerror(errno) +
                " (the kernel has no AF_CAN / can_raw support)";
    }
    return false;
  }
  ::close(fd);
  return true;
}

void SocketCanTransport::open() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ >= 0) return;
  if (interface_.empty() || interface_.size() >= IFNAMSIZ) {
    throw CanError("socketcan: invalid interface name '" + interface_ + "'");
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    throw CanError("socketcan:" + interface_ + ": cannot create a CAN_RAW socket: " +
                   strerror(errno) + " (does the kernel have AF_CAN?)");
  }
  struct ifreq ifr {};
  strncpy(ifr.ifr_name, interface_.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    const std::string err = strerror(errno);
    ::close(fd);
    throw CanError("socketcan:" + interface_ + ": no such CAN interface (" + err + ")");
  }
  can_err_mask_t err_mask = CAN_ERR_MASK;  // every error class, bus-off and restart included
  ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask));
  struct sockaddr_can addr {};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<struct sockaddr*>(&addr), sizeof(addr)) < 0) {
    const std::string err = strerror(errno);
    ::close(fd);
    throw CanError("socketcan:" + interface_ + ": bind failed: " + err);
  }
  fd_ = fd;
  state_ = BusState::kActive;
  applyFilters();
  SCD_INFO("socketcan:" << interface_ << ": open");
}

void SocketCanTransport::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  state_ = BusState::kClosed;
}

bool SocketCanTransport::isOpen() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fd_ >= 0;
}

bool SocketCanTransport::send(const CanFrame& frame) {
  int fd;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fd = fd_;
  }
  if (fd < 0) return false;
  struct can_frame raw {};
  raw.can_id = frame.id & (frame.is_extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  if (frame.is_extended) raw.can_id |= CAN_EFF_FLAG;
  if (frame.is_rtr) raw.can_id |= CAN_RTR_FLAG;
  raw.can_dlc = frame.dlc;
  memcpy(raw.data, frame.data.data(), frame.dlc);
  const ssize_t n = ::write(fd, &raw, sizeof(raw));
  if (n != static_cast<ssize_t>(sizeof(raw))) {
    SCD_WARN(name() << ": write of " << toString(frame) << " failed: " << strerror(errno));
    return false;
  }
  return true;
}

bool SocketCanTransport::receive(CanFrame& frame, std::chrono::microseconds timeout) {
  int fd;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fd = fd_;
  }
  if (fd < 0) return false;
  struct pollfd pfd {};
  pfd.fd = fd;
  pfd.events = POLLIN;
  const int timeout_ms = static_cast<int>((timeout.count() + 999) / 1000);
  if (::poll(&pfd, 1, timeout_ms) <= 0 || !(pfd.revents & POLLIN)) return false;
  struct can_frame raw {};
  if (::read(fd, &raw, sizeof(raw)) != static_cast<ssize_t>(sizeof(raw))) return false;
  frame = CanFrame();
  frame.is_error = raw.can_id & CAN_ERR_FLAG;
  frame.is_extended = raw.can_id & CAN_EFF_FLAG;
  frame.is_rtr = raw.can_id & CAN_RTR_FLAG;
  frame.id = raw.can_id & (frame.is_error      ? CAN_ERR_MASK
                           : frame.is_extended ? CAN_EFF_MASK
                                               : CAN_SFF_MASK);
  frame.dlc = raw.can_dlc > 8 ? 8 : raw.can_dlc;
  memcpy(frame.data.data(), raw.data, frame.dlc);
  if (frame.is_error) state_ = busStateAfterError(frame, state_.load());
  return true;
}

void SocketCanTransport::setFilters(const std::vector<CanFilter>& filters) {
  std::lock_guard<std::mutex> lock(mutex_);
  filters_ = filters;
  applyFilters();
}

void SocketCanTransport::applyFilters() {
  if (fd_ < 0) return;
  std::vector<struct can_filter> raw;
  for (const CanFilter& f : filters_) raw.push_back({f.id, f.mask});
  if (raw.empty()) raw.push_back({0, 0});  // pass everything
  ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, raw.data(),
               static_cast<socklen_t>(raw.size() * sizeof(struct can_filter)));
}

BusState SocketCanTransport::state() const { return state_.load(); }

}  // namespace shoring_can_driver
