// The LMS100's telegrams this driver uses (LMS1xx telegram listing, CoLa-A):
//
//   sMN SetAccessMode 03 F4724744      -> sAN SetAccessMode 1          log in (authorized client)
//   sRN LMPscancfg                     -> sRA LMPscancfg FREQ SECTORS RES START STOP
//   sMN LMCstartmeas                   -> sAN LMCstartmeas 0
//   sRN STlms                          -> sRA STlms STATUS ...          7: ready for measurement
//   sMN Run                            -> sAN Run 1
//   sEN LMDscandata 1 / 0              -> sEA LMDscandata 1 / 0        start / stop the stream
//   (stream)                              sSN LMDscandata ...          one scan per telegram
//
// Angles are in 1/10000 degree in the scanner's frame (0 degrees to its right, 90 straight
// ahead, -45 .. 225 for the LMS100), frequencies in 1/100 Hz.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "shoring_lms100/cola.h"

namespace shoring_lms100 {

// Limits of the LMS1xx family, used to range-check every field.
constexpr int64_t kMinAngle = -450000;      // -45 deg
constexpr int64_t kMaxAngle = 2250000;      // 225 deg
constexpr int64_t kMaxFrequency = 10000;    // 100 Hz (the LMS100 runs at 25 or 50 Hz)
constexpr int64_t kMaxStep = 10000;         // 1 deg
constexpr std::size_t kMaxReadings = 1081;  // 270 deg at 0.25 deg
constexpr int64_t kMaxChannels = 4;         // DIST1, DIST2, RSSI1, RSSI2 per width

// The scanner's configuration (sRA LMPscancfg), first sector.
struct ScanConfig {
  uint32_t frequency_centi_hz = 0;   // 2500 = 25 Hz
  uint32_t resolution_ten_mdeg = 0;  // 1/10000 deg: 5000 = 0.5 deg
  int32_t start_angle_ten_mdeg = 0;  // -450000 = -45 deg
  int32_t stop_angle_ten_mdeg = 0;   // 2250000 = 225 deg
  uint32_t sectors = 1;

  double frequencyHz() const { return frequency_centi_hz / 100.0; }
  double resolutionDeg() const { return resolution_ten_mdeg / 10000.0; }
  double startAngleDeg() const { return start_angle_ten_mdeg / 10000.0; }
  double stopAngleDeg() const { return stop_angle_ten_mdeg / 10000.0; }
  // Readings per scan: (stop - start) / resolution + 1.
  std::size_t readings() const;
};

enum class Content { kDist1, kDist2, kRssi1, kRssi2 };
const char* contentName(Content content);  // "DIST1", ...

struct Channel {
  Content content = Content::kDist1;
  int bits = 16;  // 16 or 8
  float scale = 1.0f;
  float offset = 0.0f;
  int32_t start_angle_ten_mdeg = 0;
  uint32_t step_ten_mdeg = 0;
  std::vector<uint16_t> values;  // raw; distances in mm x scale
};

// One sSN LMDscandata telegram.
struct ScanTelegram {
  uint32_t version = 0;
  uint32_t device_number = 0;
  uint32_t serial_number = 0;
  uint32_t device_status = 0;  // 0 ok, 1 error, 2 pollution warning, 4 pollution error
  uint32_t telegram_counter = 0;
  uint32_t scan_counter = 0;
  uint32_t time_since_startup_us = 0;
  uint32_t time_of_transmission_us = 0;
  uint32_t scan_frequency_centi_hz = 0;
  uint32_t measurement_frequency_hundred_hz = 0;  // 100 Hz units (shot rate)
  std::vector<Channel> channels;                  // 16-bit, then 8-bit

  // The first channel of that content, or nullptr.
  const Channel* find(Content content) const;
};

// Each throws ParseError naming the field.
ScanConfig parseScanConfig(const std::string& body);  // "sRA LMPscancfg ..."
ScanTelegram parseScanData(const std::string& body);  // "sSN LMDscandata ..." (or sRA)
// "sAN SetAccessMode 1" -> true, "... 0" -> false.
bool parseAccessModeReply(const std::string& body);
// "sRA STlms 7 ..." -> 7.
uint32_t parseStatusReply(const std::string& body);
// The error code of an "sFA <code>" answer, or -1 when the body is no sFA.
int deviceErrorCode(const std::string& body);

// Builders (the simulator and the tests share them only for requests: answers in the tests are
// written out by hand from the listing).
std::string loginRequest();  // sMN SetAccessMode 03 F4724744
std::string scanConfigRequest();
std::string startMeasurementRequest();
std::string statusRequest();
std::string runRequest();
std::string scanDataRequest(bool start);

}  // namespace shoring_lms100
