#include "shoring_nav/log.h"

#include <iostream>
#include <mutex>

namespace shoring_nav {
namespace {
std::mutex g_sink_mutex;
LogSink g_sink;
}  // namespace

void setLogSink(LogSink sink) {
  std::lock_guard<std::mutex> lock(g_sink_mutex);
  g_sink = std::move(sink);
}

void log(LogLevel level, const std::string& message) {
  std::lock_guard<std::mutex> lock(g_sink_mutex);
  if (g_sink) {
    g_sink(level, message);
  } else if (level >= LogLevel::kWarn) {
    std::cerr << (level == LogLevel::kWarn ? "[warn] " : "[error] ") << message << std::endl;
  }
}

}  // namespace shoring_nav
