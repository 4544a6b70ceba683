// Logging hook of the shoring_arm library: the library never calls ROS; a node installs a
// handler that forwards to rosout, a CLI one that writes to stderr.
#pragma once

#include <functional>
#include <string>

namespace shoring_arm {

enum class LogLevel { kDebug, kInfo, kWarn, kError };

using LogHandler = std::function<void(LogLevel, const std::string&)>;

// Installs the handler for all later messages (nullptr: drop them). Default: drop.
void setLogHandler(LogHandler handler);
void log(LogLevel level, const std::string& message);

}  // namespace shoring_arm
