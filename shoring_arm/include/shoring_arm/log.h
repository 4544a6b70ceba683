// Logging of the shoring_arm library through shoring_common's facade (component
// "shoring_arm"): the library never calls ROS; the arm_planner node installs
// shoring_common::bridgeLogToRosout(), a CLI or a test keeps the default sink (warnings and
// errors to stderr) or installs its own with shoring_common::setLogSink.
#pragma once

#include <string>

#include "shoring_common/log.h"

namespace shoring_arm {

using shoring_common::LogLevel;
constexpr const char* kLogComponent = "shoring_arm";

inline void log(LogLevel level, const std::string& message) {
  shoring_common::log(level, kLogComponent, message);
}

}  // namespace shoring_arm
