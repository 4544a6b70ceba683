// Logging hook of the library: it never calls ROS itself; a node installs a sink that
// forwards to rosout, tests may capture messages.
#pragma once

#include <functional>
#include <sstream>
#include <string>

namespace shoring_can_driver {

enum class LogLevel { kDebug, kInfo, kWarn, kError };

using LogSink = std::function<void(LogLevel, const std::string&)>;

// Replaces the sink (thread-safe). The default sink prints warnings and errors to stderr.
void setLogSink(LogSink sink);
void logMessage(LogLevel level, const std::string& message);

}  // namespace shoring_can_driver

#define SCD_LOG(level, expr)                                        \
  do {                                                              \
    std::ostringstream scd_log_stream_;                             \
    scd_log_stream_ << expr;                                        \
    ::shoring_can_driver::logMessage(level, scd_log_stream_.str()); \
  } while (0)
#define SCD_DEBUG(expr) SCD_LOG(::shoring_can_driver::LogLevel::kDebug, expr)
#define SCD_INFO(expr) SCD_LOG(::shoring_can_driver::LogLevel::kInfo, expr)
#define SCD_WARN(expr) SCD_LOG(::shoring_can_driver::LogLevel::kWarn, expr)
#define SCD_ERROR(expr) SCD_LOG(::shoring_can_driver::LogLevel::kError, expr)
