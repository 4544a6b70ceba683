// Logging of the library through shoring_common's facade (component "shoring_can_driver"):
// it never calls ROS itself; a node installs shoring_common's rosout bridge, tests may capture
// messages with shoring_common::setLogSink.
#pragma once

#include "shoring_common/log.h"

namespace shoring_can_driver {
using shoring_common::LogLevel;
constexpr const char* kLogComponent = "shoring_can_driver";
}  // namespace shoring_can_driver

#define SCD_DEBUG(expr) SHORING_LOG_DEBUG(::shoring_can_driver::kLogComponent, expr)
#define SCD_INFO(expr) SHORING_LOG_INFO(::shoring_can_driver::kLogComponent, expr)
#define SCD_WARN(expr) SHORING_LOG_WARN(::shoring_can_driver::kLogComponent, expr)
#define SCD_ERROR(expr) SHORING_LOG_ERROR(::shoring_can_driver::kLogComponent, expr)
