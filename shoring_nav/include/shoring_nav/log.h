// Logging hook of the library: the library never talks to rosout itself; a node installs a
// sink that forwards to ROS_* macros, tests and the CLI keep the default (stderr, warn and up).
#pragma once

#include <functional>
#include <string>

namespace shoring_nav {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3 };

using LogSink = std::function<void(LogLevel, const std::string&)>;

// Installs a sink (thread-safe); an empty function restores the default stderr sink.
void setLogSink(LogSink sink);
void log(LogLevel level, const std::string& message);

}  // namespace shoring_nav
