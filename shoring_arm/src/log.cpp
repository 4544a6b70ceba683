#include "shoring_arm/log.h"

#include <mutex>

namespace shoring_arm {
namespace {
std::mutex& handlerMutex() {
  static std::mutex mutex;
  return mutex;
}
LogHandler& handler() {
  static LogHandler instance;
  return instance;
}
}  // namespace

void setLogHandler(LogHandler new_handler) {
  std::lock_guard<std::mutex> lock(handlerMutex());
  handler() = std::move(new_handler);
}

void log(LogLevel level, const std::string& message) {
  std::lock_guard<std::mutex> lock(handlerMutex());
  if (handler()) handler()(level, message);
}

}  // namespace shoring_arm
