// The library logs through shoring_common's facade, component "shoring_lms100".
#pragma once

#include "shoring_common/log.h"

#define LMS_DEBUG(expr) SHORING_LOG_DEBUG("shoring_lms100", expr)
#define LMS_INFO(expr) SHORING_LOG_INFO("shoring_lms100", expr)
#define LMS_WARN(expr) SHORING_LOG_WARN("shoring_lms100", expr)
#define LMS_ERROR(expr) SHORING_LOG_ERROR("shoring_lms100", expr)
