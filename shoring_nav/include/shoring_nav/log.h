// Logging of the library through shoring_common's facade (component "shoring_nav"): the
// library never talks to rosout itself; a node installs shoring_common::bridgeLogToRosout(),
// tests and the CLI keep the default sink (stderr, warnings and errors) or install their own
// with shoring_common::setLogSink.
#pragma once

#include <string>

#include "shoring_common/log.h"

namespace shoring_nav {

using shoring_common::LogLevel;
constexpr const char* kLogComponent = "shoring_nav";

inline void log(LogLevel level, const std::string& message) {
  shoring_common::log(level, kLogComponent, message);
}

}  // namespace shoring_nav
