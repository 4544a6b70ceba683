// The parser on telegrams written out by hand from the LMS1xx telegram listing (CoLa-A ASCII):
// sSN LMDscandata, field by field:
//   version, device number, serial number, device status (2), telegram counter, scan counter,
//   time since start-up (us), time of transmission (us), digital inputs (2), digital outputs (2),
//   reserved, scan frequency (1/100 Hz), measurement frequency (100 Hz), number of encoders
//   [position, speed each], number of 16-bit channels [content, scale factor (IEEE 754 hex),
//   scale factor offset, start angle (1/10000 deg), step (1/10000 deg), number of data, data],
//   number of 8-bit channels [the same], position flag, device name flag, comment flag,
//   time stamp flag, event flag.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "shoring_lms100/cola.h"
#include "shoring_lms100/laser_scan.h"
#include "shoring_lms100/telegrams.h"

using namespace shoring_lms100;

namespace {

// 25 Hz (9C4), 36 kHz shots (168), one DIST1 channel: scale 1.0 (3F800000), offset 0, from
// -45 deg (FFF92230) in 0.5 deg steps (1388), 5 readings: 500 mm, no return, 1000 mm, 65535 mm,
// 10000 mm; no 8-bit channel; no position, name, comment, time or event block.
const std::string kHead =
    "sSN LMDscandata 1 1 89A27F 0 0 343 347 27477BA9 2747813B 0 0 0 0 0 9C4 168 0";
const std::string kDist1 = "DIST1 3F800000 00000000 FFF92230 1388 5 1F4 0 3E8 FFFF 2710";
const std::string kTail = "0 0 0 0 0";
const std::string kScan = kHead + " 1 " + kDist1 + " 0 " + kTail;

// The scan configuration answer: 25 Hz, 1 sector, 0.5 deg, -45 .. 225 deg.
const std::string kConfig = "sRA LMPscancfg 9C4 1 1388 FFF92230 225510";

ParseFailure failureOf(const std::string& body) {
  try {
    parseScanData(body);
  } catch (const ParseError& e) {
    return e.failure();
  }
  ADD_FAILURE() << "parsed: " << body;
  return ParseFailure::kEmpty;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST(Framing, FrameAndSplit) {
  EXPECT_EQ(frame("sRN LMPscancfg"), std::string("\x02sRN LMPscancfg\x03"));
  const auto fields = splitFields("sEN LMDscandata 1");
  ASSERT_EQ(fields.size(), 3u);
  EXPECT_EQ(fields[2], "1");
  EXPECT_TRUE(splitFields("").empty());
  // a double space gives an empty field, which fails where a number is expected
  EXPECT_EQ(splitFields("a  b").size(), 3u);
}

TEST(Framing, ReaderCutsTelegramsAcrossChunksAndDropsGarbage) {
  TelegramReader reader;
  std::string body;
  reader.feed(std::string("xx\x02sAN Run 1\x03\x02sEA LMD"));
  ASSERT_TRUE(reader.next(body));
  EXPECT_EQ(body, "sAN Run 1");
  EXPECT_FALSE(reader.next(body));
  reader.feed(std::string("scandata 1\x03"));
  ASSERT_TRUE(reader.next(body));
  EXPECT_EQ(body, "sEA LMDscandata 1");
  EXPECT_EQ(reader.discardedBytes(), 2u);
  // a telegram that never ends is dropped at the next STX
  reader.feed(std::string("\x02sSN LMDsc\x02sAN Run 1\x03"));
  ASSERT_TRUE(reader.next(body));
  EXPECT_EQ(body, "sAN Run 1");
}

TEST(Framing, ReaderDropsOversizedTelegram) {
  TelegramReader reader(16);
  std::string body;
  reader.feed("\x02" + std::string(40, 'A') + "\x03\x02sAN Run 1\x03");
  ASSERT_TRUE(reader.next(body));
  EXPECT_EQ(body, "sAN Run 1");
  EXPECT_EQ(reader.overflows(), 1u);
  EXPECT_FALSE(reader.next(body));
}

TEST(ScanConfig, ParsesTheListingExample) {
  const ScanConfig c = parseScanConfig(kConfig);
  EXPECT_EQ(c.frequency_centi_hz, 2500u);
  EXPECT_DOUBLE_EQ(c.frequencyHz(), 25.0);
  EXPECT_DOUBLE_EQ(c.resolutionDeg(), 0.5);
  EXPECT_DOUBLE_EQ(c.startAngleDeg(), -45.0);
  EXPECT_DOUBLE_EQ(c.stopAngleDeg(), 225.0);
  EXPECT_EQ(c.readings(), 541u);
  // 50 Hz at 0.5 deg, decimal fields with a sign
  const ScanConfig d = parseScanConfig("sRA LMPscancfg +5000 +1 +5000 -450000 +2250000");
  EXPECT_DOUBLE_EQ(d.frequencyHz(), 50.0);
  EXPECT_EQ(d.readings(), 541u);
  // 0.25 deg: 1081 readings
  EXPECT_EQ(parseScanConfig("sRA LMPscancfg 9C4 1 9C4 FFF92230 225510").readings(), 1081u);
}

TEST(ScanConfig, RejectsBadAnswers) {
  auto failure = [](const std::string& body) {
    try {
      parseScanConfig(body);
    } catch (const ParseError& e) {
      return e.failure();
    }
    return ParseFailure::kEmpty;
  };
  EXPECT_EQ(failure("sRA LMPscancfg 9C4 1 1388 FFF92230"), ParseFailure::kTruncated);
  EXPECT_EQ(failure("sRA LMPscancfg 0 1 1388 FFF92230 225510"), ParseFailure::kOutOfRange);
  EXPECT_EQ(failure("sRA LMPscancfg 9C4 1 1388 225510 FFF92230"), ParseFailure::kOutOfRange);
  EXPECT_EQ(failure("sRA LMPscancfg 9C4 1 1388 FFF92230 225510 0"), ParseFailure::kWrongCount);
  EXPECT_EQ(failure("sRA LMPscancfg 9C4 1 0 FFF92230 225510"), ParseFailure::kOutOfRange);
  EXPECT_EQ(failure("sRA LMPscancfg 9C4 1 3E8 FFF92230 225510"), ParseFailure::kCountTooLarge);
  EXPECT_EQ(failure("sRA LMPscancfX 9C4 1 1388 FFF92230 225510"), ParseFailure::kWrongCommand);
  EXPECT_EQ(failure("sFA 2"), ParseFailure::kDeviceError);
  EXPECT_EQ(failure(""), ParseFailure::kEmpty);
}

TEST(ScanData, ParsesEveryField) {
  const ScanTelegram t = parseScanData(kScan);
  EXPECT_EQ(t.version, 1u);
  EXPECT_EQ(t.device_number, 1u);
  EXPECT_EQ(t.serial_number, 0x89A27Fu);
  EXPECT_EQ(t.device_status, 0u);
  EXPECT_EQ(t.telegram_counter, 0x343u);
  EXPECT_EQ(t.scan_counter, 0x347u);
  EXPECT_EQ(t.time_since_startup_us, 0x27477BA9u);
  EXPECT_EQ(t.time_of_transmission_us, 0x2747813Bu);
  EXPECT_EQ(t.scan_frequency_centi_hz, 2500u);
  EXPECT_EQ(t.measurement_frequency_hundred_hz, 360u);
  ASSERT_EQ(t.channels.size(), 1u);
  const Channel& c = t.channels[0];
  EXPECT_EQ(c.content, Content::kDist1);
  EXPECT_EQ(c.bits, 16);
  EXPECT_FLOAT_EQ(c.scale, 1.0f);
  EXPECT_FLOAT_EQ(c.offset, 0.0f);
  EXPECT_EQ(c.start_angle_ten_mdeg, -450000);
  EXPECT_EQ(c.step_ten_mdeg, 5000u);
  EXPECT_EQ(c.values, (std::vector<uint16_t>{500, 0, 1000, 65535, 10000}));
  EXPECT_EQ(t.find(Content::kRssi1), nullptr);
}

TEST(ScanData, SecondEchoAndRemissionChannels) {
  // DIST1 and DIST2 as 16-bit channels, RSSI1 and RSSI2 as 8-bit channels, one encoder
  const std::string body =
      "sSN LMDscandata 1 1 89A27F 0 0 343 347 27477BA9 2747813B 0 0 0 0 0 9C4 168 1 1A2B 0 2 " +
      kDist1 + " DIST2 3F800000 00000000 FFF92230 1388 5 258 0 44C 0 0 2 " +
      "RSSI1 3F800000 00000000 FFF92230 1388 5 C8 0 FE 12 FF " +
      "RSSI2 3F800000 00000000 FFF92230 1388 5 1 2 3 4 5 " + kTail;
  const ScanTelegram t = parseScanData(body);
  ASSERT_EQ(t.channels.size(), 4u);
  EXPECT_EQ(t.find(Content::kDist2)->values, (std::vector<uint16_t>{600, 0, 1100, 0, 0}));
  EXPECT_EQ(t.find(Content::kRssi1)->bits, 8);
  EXPECT_EQ(t.find(Content::kRssi1)->values, (std::vector<uint16_t>{200, 0, 254, 18, 255}));

  const ScanConfig config = parseScanConfig(kConfig);
  ScanLimits limits;
  limits.echo = Echo::kSecond;
  const LaserScanData second = toLaserScan(t, config, limits);
  EXPECT_FLOAT_EQ(second.ranges_m[0], 0.6f);
  EXPECT_FLOAT_EQ(second.ranges_m[2], 1.1f);
  EXPECT_EQ(second.intensities, (std::vector<float>{1, 2, 3, 4, 5}));
  const LaserScanData first = toLaserScan(t, config, ScanLimits{});
  EXPECT_FLOAT_EQ(first.ranges_m[0], 0.5f);
  EXPECT_EQ(first.intensities, (std::vector<float>{200, 0, 254, 18, 255}));
  // an 8-bit reading above 0xFF does not parse
  EXPECT_EQ(failureOf(replaced(body, " FE 12 ", " 100 12 ")), ParseFailure::kOutOfRange);
}

TEST(ScanData, OptionalBlocksAtTheEnd) {
  // device name "LMS100" (6 characters), time stamp 2026-12-15 18:30:05.000250
  const std::string body = kHead + " 1 " + kDist1 + " 0 0 1 6 LMS100 0 1 7EA C F 12 1E 5 FA 0";
  EXPECT_NO_THROW(parseScanData(body));
  EXPECT_EQ(failureOf(kHead + " 1 " + kDist1 + " 0 0 1 7 LMS100 0 0 0"), ParseFailure::kWrongCount);
  EXPECT_EQ(failureOf(kHead + " 1 " + kDist1 + " 0 0 0 0 1 7EA D F 12 1E 5 FA 0"),
            ParseFailure::kOutOfRange);  // month 13
}

TEST(ScanData, ToLaserScanFollowsRep117) {
  const LaserScanData s = toLaserScan(parseScanData(kScan), parseScanConfig(kConfig), ScanLimits{});
  // the scanner's -45 deg is 135 deg to the right of straight ahead
  EXPECT_NEAR(s.angle_min_rad, -135.0 * M_PI / 180.0, 1e-9);
  EXPECT_NEAR(s.angle_increment_rad, 0.5 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(s.angle_max_rad, -133.0 * M_PI / 180.0, 1e-9);
  EXPECT_NEAR(s.scan_time_s, 0.04, 1e-12);
  EXPECT_NEAR(s.time_increment_s, 0.04 * 0.5 / 360.0, 1e-12);
  ASSERT_EQ(s.ranges_m.size(), 5u);
  EXPECT_FLOAT_EQ(s.ranges_m[0], 0.5f);
  EXPECT_TRUE(std::isinf(s.ranges_m[1]) && s.ranges_m[1] > 0);  // no return: +inf
  EXPECT_FLOAT_EQ(s.ranges_m[2], 1.0f);
  EXPECT_TRUE(std::isinf(s.ranges_m[3]) && s.ranges_m[3] > 0);  // 65.5 m > range_max
  EXPECT_FLOAT_EQ(s.ranges_m[4], 10.0f);
  EXPECT_TRUE(s.intensities.empty());
  EXPECT_EQ(s.scan_counter, 0x347u);
  // scale factor 2 (40000000): readings in 2 mm units
  const LaserScanData doubled = toLaserScan(parseScanData(replaced(kScan, "3F800000", "40000000")),
                                            parseScanConfig(kConfig), {});
  EXPECT_FLOAT_EQ(doubled.ranges_m[0], 1.0f);
}

TEST(ScanData, ZeroReadings) {
  const std::string body = kHead + " 1 DIST1 3F800000 00000000 FFF92230 1388 0 0 " + kTail;
  const ScanTelegram t = parseScanData(body);
  ASSERT_EQ(t.channels.size(), 1u);
  EXPECT_TRUE(t.channels[0].values.empty());
  try {
    toLaserScan(t, parseScanConfig(kConfig), ScanLimits{});
    FAIL() << "a scan without readings was converted";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.failure(), ParseFailure::kWrongCount);
  }
  // no channel at all: no DIST1 to publish
  const ScanTelegram none = parseScanData(kHead + " 0 0 " + kTail);
  EXPECT_THROW(toLaserScan(none, parseScanConfig(kConfig), ScanLimits{}), ParseError);
}

TEST(ScanData, WrongCount) {
  // announces 4, carries 5: a field is left over at the end
  EXPECT_EQ(failureOf(replaced(kScan, "1388 5 ", "1388 4 ")), ParseFailure::kWrongCount);
  // announces 6, carries 5: the 8-bit channel count and the tail run short
  EXPECT_EQ(failureOf(replaced(kScan, "1388 5 ", "1388 6 ")), ParseFailure::kTruncated);
  // RSSI1 with fewer readings than DIST1
  EXPECT_EQ(failureOf(kHead + " 1 " + kDist1 +
                      " 1 RSSI1 3F800000 00000000 FFF92230 1388 4 1 2 3 4 " + kTail),
            ParseFailure::kWrongCount);
  // more readings than the configuration's angles hold
  const ScanConfig narrow = parseScanConfig("sRA LMPscancfg 9C4 1 1388 -450000 -440000");
  EXPECT_THROW(toLaserScan(parseScanData(kScan), narrow, ScanLimits{}), ParseError);
}

TEST(ScanData, BadHex) {
  EXPECT_EQ(failureOf(replaced(kScan, " 3E8 ", " 3G8 ")), ParseFailure::kBadNumber);
  EXPECT_EQ(failureOf(replaced(kScan, "89A27F", "189A27F00")), ParseFailure::kBadNumber);
  EXPECT_EQ(failureOf(replaced(kScan, " 3E8 ", "  3E8 ")), ParseFailure::kBadNumber);  // empty
  EXPECT_EQ(failureOf(replaced(kScan, " 3E8 ", " +3x ")), ParseFailure::kBadNumber);
  EXPECT_EQ(failureOf(replaced(kScan, "3F800000", "3F80000")), ParseFailure::kBadNumber);
}

TEST(ScanData, HugeCount) {
  EXPECT_EQ(failureOf(replaced(kScan, "1388 5 ", "1388 FFFF ")), ParseFailure::kCountTooLarge);
  EXPECT_EQ(failureOf(replaced(kScan, "1388 5 ", "1388 FFFFFFFF ")), ParseFailure::kOutOfRange);
  EXPECT_EQ(failureOf(replaced(kScan, "1388 5 ", "1388 43A ")), ParseFailure::kCountTooLarge);
  // 1081 readings at 0.25 deg from -45 deg fit; at 0.5 deg they would end beyond 225 deg
  std::string many = kHead + " 1 DIST1 3F800000 00000000 FFF92230 9C4 439";
  for (int i = 0; i < 1081; ++i) many += " 1F4";
  EXPECT_EQ(parseScanData(many + " 0 " + kTail).channels[0].values.size(), 1081u);
  EXPECT_EQ(failureOf(replaced(many, " 9C4 439", " 1388 439") + " 0 " + kTail),
            ParseFailure::kOutOfRange);
}

TEST(ScanData, Truncated) {
  // cut at every field boundary: never a crash, always a named error
  const auto fields = splitFields(kScan);
  for (std::size_t n = 2; n < fields.size(); ++n) {
    std::string cut = fields[0];
    for (std::size_t i = 1; i < n; ++i) cut += " " + fields[i];
    EXPECT_EQ(failureOf(cut), ParseFailure::kTruncated) << n << " fields: " << cut;
  }
  EXPECT_EQ(failureOf("sSN"), ParseFailure::kTruncated);
  EXPECT_EQ(failureOf(""), ParseFailure::kEmpty);
}

TEST(ScanData, OtherNamedErrors) {
  EXPECT_EQ(failureOf(replaced(kScan, "DIST1", "DIST3")), ParseFailure::kUnknownContent);
  EXPECT_EQ(failureOf(replaced(kScan, "sSN LMDscandata", "sSN LMDscandatb")),
            ParseFailure::kWrongCommand);
  EXPECT_EQ(failureOf(replaced(kScan, "3F800000", "7FC00000")), ParseFailure::kOutOfRange);  // NaN
  EXPECT_EQ(failureOf(replaced(kScan, "3F800000", "BF800000")), ParseFailure::kOutOfRange);  // -1
  EXPECT_EQ(failureOf(replaced(kScan, "FFF92230", "FFF92220")), ParseFailure::kOutOfRange);
  EXPECT_EQ(failureOf(replaced(kScan, " 9C4 168 ", " 0 168 ")), ParseFailure::kOutOfRange);
  EXPECT_EQ(failureOf(replaced(kScan, "1388 5", "0 5")), ParseFailure::kOutOfRange);
  EXPECT_EQ(failureOf("sFA 5"), ParseFailure::kDeviceError);
  // the polled answer (sRA) has the same layout
  EXPECT_NO_THROW(parseScanData(replaced(kScan, "sSN", "sRA")));
}

TEST(Replies, AccessModeStatusAndErrors) {
  EXPECT_TRUE(parseAccessModeReply("sAN SetAccessMode 1"));
  EXPECT_FALSE(parseAccessModeReply("sAN SetAccessMode 0"));
  EXPECT_THROW(parseAccessModeReply("sAN SetAccessMode 2"), ParseError);
  EXPECT_EQ(parseStatusReply("sRA STlms 7 0 8 00:00:00 8 01.01.2000 0 0 0"), 7u);
  EXPECT_EQ(deviceErrorCode("sFA 6"), 6);
  EXPECT_EQ(deviceErrorCode("sAN Run 1"), -1);
  EXPECT_EQ(loginRequest(), "sMN SetAccessMode 03 F4724744");
  EXPECT_EQ(scanDataRequest(false), "sEN LMDscandata 0");
}
