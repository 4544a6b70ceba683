#include "shoring_lms100/laser_scan.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace shoring_lms100 {

namespace {
constexpr double kTenMilliDegToRad = M_PI / 180.0 / 10000.0;
}

Echo parseEcho(const std::string& text) {
  if (text == "first") return Echo::kFirst;
  if (text == "second") return Echo::kSecond;
  throw std::invalid_argument("echo '" + text + "' is neither 'first' nor 'second'");
}

LaserScanData toLaserScan(const ScanTelegram& telegram, const ScanConfig& config,
                          const ScanLimits& limits) {
  const Content dist = limits.echo == Echo::kFirst ? Content::kDist1 : Content::kDist2;
  const Content rssi = limits.echo == Echo::kFirst ? Content::kRssi1 : Content::kRssi2;
  const Channel* distances = telegram.find(dist);
  if (distances == nullptr) {
    throw ParseError(ParseFailure::kUnknownContent,
                     std::string("the telegram has no ") + contentName(dist) +
                         " channel (configure the scanner's output for that echo)");
  }
  const std::size_t n = distances->values.size();
  if (n == 0) throw ParseError(ParseFailure::kWrongCount, "the scan has no readings");
  if (distances->step_ten_mdeg != config.resolution_ten_mdeg) {
    throw ParseError(ParseFailure::kWrongCount, "angular step " +
                                                    std::to_string(distances->step_ten_mdeg) +
                                                    " differs from the configured resolution " +
                                                    std::to_string(config.resolution_ten_mdeg));
  }
  const int64_t last =
      distances->start_angle_ten_mdeg + static_cast<int64_t>(distances->step_ten_mdeg) * (n - 1);
  if (distances->start_angle_ten_mdeg < config.start_angle_ten_mdeg ||
      last > config.stop_angle_ten_mdeg) {
    throw ParseError(
        ParseFailure::kWrongCount,
        std::to_string(n) + " readings from " + std::to_string(distances->start_angle_ten_mdeg) +
            " lie outside the configured " + std::to_string(config.start_angle_ten_mdeg) + ".." +
            std::to_string(config.stop_angle_ten_mdeg));
  }
  LaserScanData scan;
  // The scanner's 90 deg is straight ahead (the laser frame's x axis).
  scan.angle_min_rad = (distances->start_angle_ten_mdeg - 900000) * kTenMilliDegToRad;
  scan.angle_increment_rad = distances->step_ten_mdeg * kTenMilliDegToRad;
  scan.angle_max_rad = scan.angle_min_rad + scan.angle_increment_rad * (n - 1);
  const double frequency_hz = telegram.scan_frequency_centi_hz / 100.0;
  scan.scan_time_s = 1.0 / frequency_hz;
  scan.time_increment_s = (distances->step_ten_mdeg / 10000.0) / 360.0 / frequency_hz;
  scan.range_min_m = limits.range_min_m;
  scan.range_max_m = limits.range_max_m;
  scan.scan_counter = telegram.scan_counter;
  scan.ranges_m.reserve(n);
  const float inf = std::numeric_limits<float>::infinity();
  for (uint16_t raw : distances->values) {
    if (raw == 0) {
      scan.ranges_m.push_back(inf);  // no return (REP 117)
      continue;
    }
    const double range_m =
        (raw * static_cast<double>(distances->scale) + distances->offset) / 1000.0;
    scan.ranges_m.push_back(range_m > limits.range_max_m ? inf : static_cast<float>(range_m));
  }
  const Channel* intensities = telegram.find(rssi);
  if (intensities != nullptr) {
    if (intensities->values.size() != n) {
      throw ParseError(ParseFailure::kWrongCount, std::string(contentName(rssi)) + " has " +
                                                      std::to_string(intensities->values.size()) +
                                                      " readings, " + contentName(dist) + " " +
                                                      std::to_string(n));
    }
    scan.intensities.reserve(n);
    for (uint16_t raw : intensities->values) {
      scan.intensities.push_back(
          static_cast<float>(raw * static_cast<double>(intensities->scale) + intensities->offset));
    }
  }
  return scan;
}

}  // namespace shoring_lms100
