// Runs the time-driven part of device simulators (heartbeats, fault reactions) in a thread.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace shoring_can_driver {

class SimulationRunner {
 public:
  using Clock = std::chrono::steady_clock;
  explicit SimulationRunner(std::chrono::microseconds period = std::chrono::milliseconds(2))
      : period_(period) {}
  ~SimulationRunner() { stop(); }

  void add(std::function<void(Clock::time_point)> tick) {
    std::lock_guard<std::mutex> lock(mutex_);
    ticks_.push_back(std::move(tick));
  }
  void start() {
    if (running_.exchange(true)) return;
    thread_ = std::thread([this] {
      while (running_.load()) {
        std::vector<std::function<void(Clock::time_point)>> ticks;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          ticks = ticks_;
        }
        const auto now = Clock::now();
        for (auto& tick : ticks) tick(now);
        std::this_thread::sleep_for(period_);
      }
    });
  }
  void stop() {
    if (!running_.exchange(false)) return;
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::chrono::microseconds period_;
  std::mutex mutex_;
  std::vector<std::function<void(Clock::time_point)>> ticks_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace shoring_can_driver
