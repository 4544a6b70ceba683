// A scan telegram as a ROS-free LaserScan (angles in the laser's frame: 0 straight ahead,
// counter-clockwise positive; ranges in m). REP 117: a reading with no return (0) is +inf;
// readings are otherwise passed on as measured (below range_min_m they are the scanner's
// dazzle / too-close codes, which consumers drop as outside [range_min, range_max]).
#pragma once

#include <string>
#include <vector>

#include "shoring_lms100/telegrams.h"

namespace shoring_lms100 {

enum class Echo { kFirst, kSecond };
Echo parseEcho(const std::string& text);  // "first" | "second", else std::invalid_argument

struct LaserScanData {
  double angle_min_rad = 0.0;
  double angle_max_rad = 0.0;
  double angle_increment_rad = 0.0;
  double time_increment_s = 0.0;
  double scan_time_s = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;
  std::vector<float> ranges_m;
  std::vector<float> intensities;  // the echo's RSSI channel when present, else empty
  uint32_t scan_counter = 0;
};

struct ScanLimits {
  double range_min_m = 0.05;
  double range_max_m = 20.0;
  Echo echo = Echo::kFirst;
};

// Throws ParseError (kWrongCount: the distance channel's count or angles disagree with the
// configuration or the RSSI channel; kUnknownContent: the echo's distance channel is missing).
// Readings beyond range_max_m are +inf as well (no usable return).
LaserScanData toLaserScan(const ScanTelegram& telegram, const ScanConfig& config,
                          const ScanLimits& limits);

}  // namespace shoring_lms100
