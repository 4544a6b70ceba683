#include "shoring_lms100/cola.h"

#include <cmath>
#include <cstring>

namespace shoring_lms100 {

const char* parseFailureName(ParseFailure failure) {
  switch (failure) {
    case ParseFailure::kEmpty:
      return "empty";
    case ParseFailure::kWrongCommand:
      return "wrong_command";
    case ParseFailure::kTruncated:
      return "truncated";
    case ParseFailure::kBadNumber:
      return "bad_number";
    case ParseFailure::kOutOfRange:
      return "out_of_range";
    case ParseFailure::kCountTooLarge:
      return "count_too_large";
    case ParseFailure::kWrongCount:
      return "wrong_count";
    case ParseFailure::kUnknownContent:
      return "unknown_content";
    case ParseFailure::kDeviceError:
      return "device_error";
  }
  return "unknown";
}

std::string frame(const std::string& body) { return std::string(1, kStx) + body + kEtx; }

std::vector<std::string> splitFields(const std::string& body) {
  std::vector<std::string> fields;
  if (body.empty()) return fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t space = body.find(' ', start);
    if (space == std::string::npos) {
      fields.push_back(body.substr(start));
      break;
    }
    fields.push_back(body.substr(start, space - start));
    start = space + 1;
  }
  return fields;
}

const std::string& FieldReader::text(const char* what) {
  if (next_ >= fields_.size()) {
    throw ParseError(ParseFailure::kTruncated, std::string("telegram ends before ") + what +
                                                   " (field " + std::to_string(next_ + 1) + ")");
  }
  return fields_[next_++];
}

namespace {

bool hexDigit(char c, uint32_t& value) {
  if (c >= '0' && c <= '9') {
    value = c - '0';
  } else if (c >= 'A' && c <= 'F') {
    value = c - 'A' + 10;
  } else if (c >= 'a' && c <= 'f') {
    value = c - 'a' + 10;
  } else {
    return false;
  }
  return true;
}

[[noreturn]] void badNumber(const char* what, const std::string& field, const char* why) {
  throw ParseError(ParseFailure::kBadNumber,
                   std::string(what) + " '" + field.substr(0, 32) + "' " + why);
}

uint32_t parseHex(const char* what, const std::string& field) {
  if (field.empty()) badNumber(what, field, "is empty");
  if (field.size() > 8) badNumber(what, field, "has more than 8 hex digits");
  uint32_t value = 0;
  for (char c : field) {
    uint32_t digit = 0;
    if (!hexDigit(c, digit)) badNumber(what, field, "is not hexadecimal");
    value = (value << 4) | digit;
  }
  return value;
}

}  // namespace

uint32_t FieldReader::hex32(const char* what) { return parseHex(what, text(what)); }

int64_t FieldReader::integer(const char* what, int64_t min, int64_t max) {
  const std::string& field = text(what);
  int64_t value = 0;
  if (!field.empty() && (field[0] == '+' || field[0] == '-')) {
    // decimal with a sign
    if (field.size() < 2 || field.size() > 11) badNumber(what, field, "is not a decimal number");
    for (std::size_t i = 1; i < field.size(); ++i) {
      if (field[i] < '0' || field[i] > '9') badNumber(what, field, "is not a decimal number");
      value = value * 10 + (field[i] - '0');
    }
    if (field[0] == '-') value = -value;
  } else {
    const uint32_t raw = parseHex(what, field);
    // Fields that may be negative (angles) are 32-bit two's complement.
    value = (min < 0) ? static_cast<int64_t>(static_cast<int32_t>(raw)) : raw;
  }
  if (value < min || value > max) {
    throw ParseError(ParseFailure::kOutOfRange, std::string(what) + " " + std::to_string(value) +
                                                    " is outside " + std::to_string(min) + ".." +
                                                    std::to_string(max));
  }
  return value;
}

float FieldReader::real(const char* what) {
  const std::string& field = text(what);
  if (field.size() != 8) badNumber(what, field, "is not 8 hex digits (an IEEE 754 single)");
  const uint32_t bits = parseHex(what, field);
  float value = 0.0f;
  std::memcpy(&value, &bits, sizeof value);
  if (!std::isfinite(value)) {
    throw ParseError(ParseFailure::kOutOfRange, std::string(what) + " is not finite");
  }
  return value;
}

void TelegramReader::feed(const char* data, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) {
    const char c = data[i];
    if (!in_telegram_) {
      if (c == kStx) {
        in_telegram_ = true;
        current_.clear();
      } else {
        ++discarded_bytes_;
      }
      continue;
    }
    if (c == kEtx) {
      complete_.push_back(std::move(current_));
      current_.clear();
      in_telegram_ = false;
    } else if (c == kStx) {
      // a telegram that never ended: drop it, start again
      discarded_bytes_ += current_.size() + 1;
      current_.clear();
    } else if (current_.size() >= max_bytes_) {
      ++overflows_;
      discarded_bytes_ += current_.size() + 1;
      current_.clear();
      in_telegram_ = false;
    } else {
      current_.push_back(c);
    }
  }
}

bool TelegramReader::next(std::string& body) {
  if (first_complete_ >= complete_.size()) {
    complete_.clear();
    first_complete_ = 0;
    return false;
  }
  body = std::move(complete_[first_complete_++]);
  return true;
}

void TelegramReader::clear() {
  in_telegram_ = false;
  current_.clear();
  complete_.clear();
  first_complete_ = 0;
}

}  // namespace shoring_lms100
