#include "shoring_can_driver/virtual_bus.h"

#include <map>

#include "shoring_can_driver/logging.h"

namespace shoring_can_driver {

VirtualBus::VirtualBus(std::string name) : name_(std::move(name)) {}

std::shared_ptr<VirtualBus> VirtualBus::get(const std::string& name) {
  static std::mutex registry_mutex;
  static std::map<std::string, std::weak_ptr<VirtualBus>> registry;
  std::lock_guard<std::mutex> lock(registry_mutex);
  auto bus = registry[name].lock();
  if (!bus) {
    bus = std::make_shared<VirtualBus>(name);
    registry[name] = bus;
  }
  return bus;
}

int VirtualBus::addListener(Listener listener) {
  std::lock_guard<std::mutex> lock(mutex_);
  const int id = next_id_++;
  attachments_.push_back(std::make_shared<Attachment>(Attachment{id, std::move(listener)}));
  return id;
}

void VirtualBus::removeListener(int id) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = attachments_.begin(); it != attachments_.end(); ++it) {
    if ((*it)->id == id) {
      attachments_.erase(it);
      return;
    }
  }
}

void VirtualBus::deliver(const CanFrame& frame, int sender_id) {
  std::vector<std::shared_ptr<Attachment>> targets;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    targets = attachments_;
  }
  frames_delivered_++;
  bits_delivered_ += worstCaseFrameBits(frame);
  // Delivered outside the lock: a listener may send in reply.
  for (const auto& target : targets) {
    if (target->id != sender_id) target->listener(frame);
  }
}

void VirtualBus::injectError(const CanFrame& error_frame) {
  state_.store(busStateAfterError(error_frame, state_.load()));
  deliver(error_frame, -1);
}

VirtualTransport::VirtualTransport(std::shared_ptr<VirtualBus> bus, size_t queue_limit)
    : bus_(std::move(bus)), queue_limit_(queue_limit) {}

VirtualTransport::~VirtualTransport() { close(); }

void VirtualTransport::open() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (open_) return;
  attachment_id_ = bus_->addListener([this](const CanFrame& frame) { enqueue(frame); });
  open_ = true;
}

void VirtualTransport::close() {
  int id;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!open_) return;
    open_ = false;
    id = attachment_id_;
    queue_.clear();
  }
  bus_->removeListener(id);
  cv_.notify_all();
}

bool VirtualTransport::isOpen() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return open_;
}

bool VirtualTransport::send(const CanFrame& frame) {
  int id;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!open_) {
      SCD_WARN(name() << ": send on a closed transport dropped " << toString(frame));
      return false;
    }
    id = attachment_id_;
  }
  if (bus_->state() == BusState::kBusOff) return false;  // a bus-off controller is silent
  bus_->deliver(frame, id);
  return true;
}

void VirtualTransport::enqueue(const CanFrame& frame) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!open_ || !passesFilters(frame, filters_)) return;
    if (queue_.size() >= queue_limit_) {
      SCD_WARN(name() << ": receive queue full (" << queue_limit_ << " frames), dropping");
      return;
    }
    queue_.push_back(frame);
  }
  cv_.notify_one();
}

bool VirtualTransport::receive(CanFrame& frame, std::chrono::microseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!cv_.wait_for(lock, timeout, [this] { return !queue_.empty() || !open_; })) return false;
  if (queue_.empty()) return false;
  frame = queue_.front();
  queue_.pop_front();
  return true;
}

void VirtualTransport::setFilters(const std::vector<CanFilter>& filters) {
  std::lock_guard<std::mutex> lock(mutex_);
  filters_ = filters;
}

BusState VirtualTransport::state() const {
  if (!isOpen()) return BusState::kClosed;
  return bus_->state();
}

void VirtualTransport::recover() {
  close();
  if (bus_->state() == BusState::kBusOff) bus_->setState(BusState::kActive);
  open();
}

}  // namespace shoring_can_driver
