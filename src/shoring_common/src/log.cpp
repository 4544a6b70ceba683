#include "shoring_common/log.h"

#include <iostream>
#include <mutex>

namespace shoring_common {
namespace {

std::mutex& sinkMutex() {
  static std::mutex mutex;
  return mutex;
}

LogSink& currentSink() {
  static LogSink sink = stderrSink;
  return sink;
}

}  // namespace

const char* logLevelName(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug:
      return "DEBUG";
    case LogLevel::kInfo:
      return "INFO";
    case LogLevel::kWarn:
      return "WARN";
    case LogLevel::kError:
      return "ERROR";
  }
  return "?";
}

void stderrSink(LogLevel level, const std::string& component, const std::string& message) {
  if (level < LogLevel::kWarn) return;
  static std::mutex mutex;  // one line at a time
  std::lock_guard<std::mutex> lock(mutex);
  std::cerr << '[' << logLevelName(level) << "] [" << component << "] " << message << std::endl;
}

void setLogSink(LogSink sink) {
  std::lock_guard<std::mutex> lock(sinkMutex());
  currentSink() = sink ? std::move(sink) : LogSink(stderrSink);
}

void log(LogLevel level, const std::string& component, const std::string& message) {
  LogSink sink;
  {
    std::lock_guard<std::mutex> lock(sinkMutex());
    sink = currentSink();
  }
  sink(level, component, message);
}

}  // namespace shoring_common
