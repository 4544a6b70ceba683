#include "shoring_can_driver/logging.h"

#include <iostream>
#include <mutex>

namespace shoring_can_driver {
namespace {

std::mutex& sinkMutex() {
  static std::mutex mutex;
  return mutex;
}

LogSink& sink() {
  static LogSink current = [](LogLevel level, const std::string& message) {
    if (level >= LogLevel::kWarn) {
      std::cerr << (level == LogLevel::kWarn ? "[WARN] " : "[ERROR] ") << message << std::endl;
    }
  };
  return current;
}

}  // namespace

void setLogSink(LogSink new_sink) {
  std::lock_guard<std::mutex> lock(sinkMutex());
  sink() = std::move(new_sink);
}

void logMessage(LogLevel level, const std::string& message) {
  LogSink current;
  {
    std::lock_guard<std::mutex> lock(sinkMutex());
    current = sink();
  }
  if (current) current(level, message);
}

}  // namespace shoring_can_driver
