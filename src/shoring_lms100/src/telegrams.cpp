#include "shoring_lms100/telegrams.h"

namespace shoring_lms100 {

std::size_t ScanConfig::readings() const {
  if (resolution_ten_mdeg == 0 || stop_angle_ten_mdeg < start_angle_ten_mdeg) return 0;
  return static_cast<std::size_t>(
             (static_cast<int64_t>(stop_angle_ten_mdeg) - start_angle_ten_mdeg) /
             resolution_ten_mdeg) +
         1;
}

const char* contentName(Content content) {
  switch (content) {
    case Content::kDist1:
      return "DIST1";
    case Content::kDist2:
      return "DIST2";
    case Content::kRssi1:
      return "RSSI1";
    case Content::kRssi2:
      return "RSSI2";
  }
  return "?";
}

const Channel* ScanTelegram::find(Content content) const {
  for (const Channel& channel : channels) {
    if (channel.content == content) return &channel;
  }
  return nullptr;
}

namespace {

void expectCommand(FieldReader& reader, const std::string& body, const char* type,
                   const char* alt_type, const char* name) {
  if (body.empty()) throw ParseError(ParseFailure::kEmpty, "empty telegram");
  const std::string& t = reader.text("command type");
  if (t == "sFA") {
    throw ParseError(ParseFailure::kDeviceError,
                     "the scanner answered '" + body.substr(0, 40) + "' to " + name);
  }
  const std::string& n = reader.text("command name");
  if ((t != type && (alt_type == nullptr || t != alt_type)) || n != name) {
    throw ParseError(ParseFailure::kWrongCommand, "expected " + std::string(type) + " " + name +
                                                      ", got '" + body.substr(0, 40) + "'");
  }
}

Content parseContent(const std::string& text) {
  if (text == "DIST1") return Content::kDist1;
  if (text == "DIST2") return Content::kDist2;
  if (text == "RSSI1") return Content::kRssi1;
  if (text == "RSSI2") return Content::kRssi2;
  throw ParseError(ParseFailure::kUnknownContent, "channel content '" + text.substr(0, 16) +
                                                      "' is none of DIST1 DIST2 RSSI1 RSSI2");
}

Channel parseChannel(FieldReader& r, int bits) {
  Channel channel;
  channel.bits = bits;
  channel.content = parseContent(r.text("channel content"));
  channel.scale = r.real("scale factor");
  if (!(channel.scale > 0.0f)) {
    throw ParseError(ParseFailure::kOutOfRange, "scale factor " + std::to_string(channel.scale) +
                                                    " of " + contentName(channel.content) +
                                                    " must be > 0");
  }
  channel.offset = r.real("scale factor offset");
  channel.start_angle_ten_mdeg =
      static_cast<int32_t>(r.integer("channel start angle", kMinAngle, kMaxAngle));
  channel.step_ten_mdeg = static_cast<uint32_t>(r.integer("angular step width", 1, kMaxStep));
  const int64_t count = r.integer("number of data", 0, 0xFFFF);
  if (static_cast<std::size_t>(count) > kMaxReadings) {
    throw ParseError(ParseFailure::kCountTooLarge, std::string(contentName(channel.content)) +
                                                       " announces " + std::to_string(count) +
                                                       " readings, at most " +
                                                       std::to_string(kMaxReadings));
  }
  if (count > 0 &&
      channel.start_angle_ten_mdeg + static_cast<int64_t>(channel.step_ten_mdeg) * (count - 1) >
          kMaxAngle) {
    throw ParseError(ParseFailure::kOutOfRange, std::string(contentName(channel.content)) +
                                                    ": the last reading lies beyond 225 deg");
  }
  if (r.remaining() < static_cast<std::size_t>(count)) {
    throw ParseError(ParseFailure::kTruncated, std::string(contentName(channel.content)) +
                                                   " announces " + std::to_string(count) +
                                                   " readings, the telegram has " +
                                                   std::to_string(r.remaining()) + " fields left");
  }
  const int64_t max_value = bits == 16 ? 0xFFFF : 0xFF;
  channel.values.reserve(count);
  for (int64_t i = 0; i < count; ++i) {
    channel.values.push_back(static_cast<uint16_t>(r.integer("reading", 0, max_value)));
  }
  return channel;
}

// Position, device name, comment, time and event blocks: each a flag 0/1 and, when 1, its fields.
void parseTail(FieldReader& r) {
  if (r.integer("position data flag", 0, 1) == 1) {
    for (const char* what :
         {"x position", "y position", "z position", "x rotation", "y rotation", "z rotation"}) {
      r.real(what);
    }
    r.integer("rotation type", 0, 0xFF);
  }
  for (const char* what : {"device name flag", "comment flag"}) {
    if (r.integer(what, 0, 1) == 1) {
      const int64_t length = r.integer("text length", 0, 0xFF);
      const std::string& text = r.text("text");
      if (static_cast<int64_t>(text.size()) != length) {
        throw ParseError(ParseFailure::kWrongCount,
                         std::string(what) + ": text of " + std::to_string(text.size()) +
                             " characters, announced " + std::to_string(length));
      }
    }
  }
  if (r.integer("time stamp flag", 0, 1) == 1) {
    r.integer("year", 0, 0xFFFF);
    r.integer("month", 1, 12);
    r.integer("day", 1, 31);
    r.integer("hour", 0, 23);
    r.integer("minute", 0, 59);
    r.integer("second", 0, 59);
    r.integer("microsecond", 0, 999999);
  }
  if (r.integer("event flag", 0, 1) == 1) {
    r.text("event type");
    r.hex32("event encoder position");
    r.hex32("event time");
    r.integer("event angle", kMinAngle, kMaxAngle);
  }
}

}  // namespace

ScanConfig parseScanConfig(const std::string& body) {
  FieldReader r(splitFields(body));
  expectCommand(r, body, "sRA", nullptr, "LMPscancfg");
  ScanConfig config;
  config.frequency_centi_hz = static_cast<uint32_t>(r.integer("scan frequency", 1, kMaxFrequency));
  config.sectors = static_cast<uint32_t>(r.integer("number of sectors", 1, 4));
  for (uint32_t sector = 0; sector < config.sectors; ++sector) {
    const auto resolution = static_cast<uint32_t>(r.integer("angular resolution", 1, kMaxStep));
    const auto start = static_cast<int32_t>(r.integer("start angle", kMinAngle, kMaxAngle));
    const auto stop = static_cast<int32_t>(r.integer("stop angle", kMinAngle, kMaxAngle));
    if (stop < start) {
      throw ParseError(ParseFailure::kOutOfRange, "stop angle " + std::to_string(stop) +
                                                      " lies before start angle " +
                                                      std::to_string(start));
    }
    if (sector == 0) {
      config.resolution_ten_mdeg = resolution;
      config.start_angle_ten_mdeg = start;
      config.stop_angle_ten_mdeg = stop;
    }
  }
  if (!r.atEnd()) {
    throw ParseError(ParseFailure::kWrongCount,
                     std::to_string(r.remaining()) + " fields after the last sector");
  }
  if (config.readings() > kMaxReadings) {
    throw ParseError(ParseFailure::kCountTooLarge,
                     "the configuration gives " + std::to_string(config.readings()) +
                         " readings, at most " + std::to_string(kMaxReadings));
  }
  return config;
}

ScanTelegram parseScanData(const std::string& body) {
  FieldReader r(splitFields(body));
  expectCommand(r, body, "sSN", "sRA", "LMDscandata");
  ScanTelegram t;
  t.version = static_cast<uint32_t>(r.integer("version number", 0, 0xFFFF));
  t.device_number = static_cast<uint32_t>(r.integer("device number", 0, 0xFFFF));
  t.serial_number = r.hex32("serial number");
  const auto status_high = r.integer("device status", 0, 0xFF);
  const auto status_low = r.integer("device status", 0, 0xFF);
  t.device_status = static_cast<uint32_t>((status_high << 8) | status_low);
  t.telegram_counter = static_cast<uint32_t>(r.integer("telegram counter", 0, 0xFFFF));
  t.scan_counter = static_cast<uint32_t>(r.integer("scan counter", 0, 0xFFFF));
  t.time_since_startup_us = r.hex32("time since start-up");
  t.time_of_transmission_us = r.hex32("time of transmission");
  for (const char* what :
       {"digital inputs", "digital inputs", "digital outputs", "digital outputs"}) {
    r.integer(what, 0, 0xFF);
  }
  r.integer("reserved", 0, 0xFFFF);
  t.scan_frequency_centi_hz = static_cast<uint32_t>(r.integer("scan frequency", 1, kMaxFrequency));
  t.measurement_frequency_hundred_hz = r.hex32("measurement frequency");
  const int64_t encoders = r.integer("number of encoders", 0, 3);
  for (int64_t i = 0; i < encoders; ++i) {
    r.hex32("encoder position");
    r.integer("encoder speed", 0, 0xFFFF);
  }
  const int64_t channels16 = r.integer("number of 16-bit channels", 0, kMaxChannels);
  for (int64_t i = 0; i < channels16; ++i) t.channels.push_back(parseChannel(r, 16));
  int64_t channels8 = 0;
  try {
    channels8 = r.integer("number of 8-bit channels", 0, kMaxChannels);
  } catch (const ParseError& e) {
    if (e.failure() != ParseFailure::kOutOfRange || t.channels.empty()) throw;
    // a reading where the channel count should be: the 16-bit channel announced too few
    throw ParseError(ParseFailure::kWrongCount,
                     std::string(contentName(t.channels.back().content)) + " announces " +
                         std::to_string(t.channels.back().values.size()) +
                         " readings, more follow (" + e.what() + ")");
  }
  for (int64_t i = 0; i < channels8; ++i) t.channels.push_back(parseChannel(r, 8));
  parseTail(r);
  if (!r.atEnd()) {
    throw ParseError(ParseFailure::kWrongCount,
                     std::to_string(r.remaining()) +
                         " fields after the end of the telegram (field " +
                         std::to_string(r.position() + 1) + "): a channel's count is wrong");
  }
  for (const Channel& channel : t.channels) {
    if (channel.values.size() != t.channels.front().values.size() ||
        channel.start_angle_ten_mdeg != t.channels.front().start_angle_ten_mdeg ||
        channel.step_ten_mdeg != t.channels.front().step_ten_mdeg) {
      throw ParseError(ParseFailure::kWrongCount,
                       std::string(contentName(channel.content)) + " has " +
                           std::to_string(channel.values.size()) + " readings, " +
                           contentName(t.channels.front().content) + " " +
                           std::to_string(t.channels.front().values.size()) +
                           " (or their angles differ)");
    }
  }
  return t;
}

bool parseAccessModeReply(const std::string& body) {
  FieldReader r(splitFields(body));
  expectCommand(r, body, "sAN", nullptr, "SetAccessMode");
  return r.integer("access mode answer", 0, 1) == 1;
}

uint32_t parseStatusReply(const std::string& body) {
  FieldReader r(splitFields(body));
  expectCommand(r, body, "sRA", nullptr, "STlms");
  return static_cast<uint32_t>(r.integer("status", 0, 0xFF));
}

int deviceErrorCode(const std::string& body) {
  FieldReader r(splitFields(body));
  if (body.empty() || r.text("command type") != "sFA") return -1;
  try {
    return static_cast<int>(r.integer("error code", 0, 0xFFFF));
  } catch (const ParseError&) {
    return 0;
  }
}

std::string loginRequest() { return "sMN SetAccessMode 03 F4724744"; }
std::string scanConfigRequest() { return "sRN LMPscancfg"; }
std::string startMeasurementRequest() { return "sMN LMCstartmeas"; }
std::string statusRequest() { return "sRN STlms"; }
std::string runRequest() { return "sMN Run"; }
std::string scanDataRequest(bool start) {
  return start ? "sEN LMDscandata 1" : "sEN LMDscandata 0";
}

}  // namespace shoring_lms100
