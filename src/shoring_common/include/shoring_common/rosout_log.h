// The rosout bridge of shoring_common's logging facade, header-only so that the library stays
// free of ROS: a node (which links roscpp) calls bridgeLogToRosout() once after ros::init.
// Each component logs to the rosconsole logger "ros.<component>" (e.g. ros.shoring_can_driver),
// so `rosconsole set_logger_level /arm_driver ros.shoring_can_driver debug` works as for a
// package's own ROS_* messages.
#pragma once

#include <ros/console.h>

#include <map>
#include <mutex>
#include <string>
#include <utility>

#include "shoring_common/log.h"

namespace shoring_common {

inline ros::console::levels::Level rosconsoleLevel(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug:
      return ros::console::levels::Debug;
    case LogLevel::kInfo:
      return ros::console::levels::Info;
    case LogLevel::kWarn:
      return ros::console::levels::Warn;
    case LogLevel::kError:
      return ros::console::levels::Error;
  }
  return ros::console::levels::Error;
}

// Installs the sink that forwards every component's messages to rosconsole (and so rosout).
inline void bridgeLogToRosout() {
  setLogSink([](LogLevel level, const std::string& component, const std::string& message) {
    // One log location per logger and level, as the ROS_* macros keep one per call site;
    // rosconsole keeps them up to date when a logger's level changes.
    static std::mutex mutex;
    static std::map<std::pair<std::string, LogLevel>, ros::console::LogLocation> locations;
    ROSCONSOLE_AUTOINIT;
    const ros::console::levels::Level ros_level = rosconsoleLevel(level);
    std::lock_guard<std::mutex> lock(mutex);
    auto& loc = locations
                    .try_emplace({component, level},
                                 ros::console::LogLocation{false, false,
                                                           ros::console::levels::Count, nullptr})
                    .first->second;
    if (!loc.initialized_) {
      ros::console::initializeLogLocation(
          &loc, std::string(ROSCONSOLE_ROOT_LOGGER_NAME) + "." + component, ros_level);
    }
    if (loc.level_ != ros_level) {
      ros::console::setLogLocationLevel(&loc, ros_level);
      ros::console::checkLogLocationEnabled(&loc);
    }
    if (loc.logger_enabled_) {
      ros::console::print(nullptr, loc.logger_, loc.level_, __FILE__, __LINE__, component.c_str(),
                          "%s", message.c_str());
    }
  });
}

}  // namespace shoring_common
