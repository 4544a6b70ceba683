// One logging facade for the shoring libraries. A library never calls ROS to log: it calls
// shoring_common::log() (or the SHORING_LOG_* macros) with its component name; a node installs
// the rosout bridge (shoring_common/rosout_log.h), tests may install a sink that captures.
//
// Default sink: warnings and errors to stderr as "[WARN] [component] message"; debug and info
// are dropped. setLogSink({}) restores it.
#pragma once

#include <functional>
#include <sstream>
#include <string>

namespace shoring_common {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3 };
const char* logLevelName(LogLevel level);  // "DEBUG", "INFO", "WARN", "ERROR"

// component: who logs ("shoring_can_driver"); a rosout bridge makes it the logger name.
using LogSink =
    std::function<void(LogLevel level, const std::string& component, const std::string& message)>;

// Replaces the sink for every later message, of every component (thread-safe). An empty
// function restores the default sink.
void setLogSink(LogSink sink);
void log(LogLevel level, const std::string& component, const std::string& message);

// The default sink, for a sink that wants to pass messages on to it.
void stderrSink(LogLevel level, const std::string& component, const std::string& message);

}  // namespace shoring_common

// SHORING_LOG_WARN("shoring_can_driver", "node " << id << " lost");
#define SHORING_LOG(level, component, expr)                             \
  do {                                                                  \
    std::ostringstream shoring_log_stream_;                             \
    shoring_log_stream_ << expr;                                        \
    ::shoring_common::log(level, component, shoring_log_stream_.str()); \
  } while (0)
#define SHORING_LOG_DEBUG(component, expr) \
  SHORING_LOG(::shoring_common::LogLevel::kDebug, component, expr)
#define SHORING_LOG_INFO(component, expr) \
  SHORING_LOG(::shoring_common::LogLevel::kInfo, component, expr)
#define SHORING_LOG_WARN(component, expr) \
  SHORING_LOG(::shoring_common::LogLevel::kWarn, component, expr)
#define SHORING_LOG_ERROR(component, expr) \
  SHORING_LOG(::shoring_common::LogLevel::kError, component, expr)
