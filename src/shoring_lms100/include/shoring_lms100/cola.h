// CoLa-A, the SICK scanners' ASCII command language (LMS1xx telegram listing): every telegram
// is STX (0x02), fields separated by single spaces, ETX (0x03). The first field is the command
// type (sRN read, sWN write, sMN method, sEN event; answers sRA, sWA, sAN, sEA, sSN for an
// event's data, sFA for an error), the second the command name. Numbers are hexadecimal unless
// they start with '+' or '-' (decimal).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace shoring_lms100 {

constexpr char kStx = '\x02';
constexpr char kEtx = '\x03';

// Why a telegram did not parse; every ParseError carries one (stable names for counters and logs).
enum class ParseFailure {
  kEmpty,           // no fields
  kWrongCommand,    // not the telegram that was expected
  kTruncated,       // ended before a field the layout requires
  kBadNumber,       // a field that must be a number is not one (bad hex, too many digits)
  kOutOfRange,      // a number outside the range the layout allows
  kCountTooLarge,   // a channel announces more readings than the scanner can have
  kWrongCount,      // fields left over after the layout's end, or channels that disagree
  kUnknownContent,  // a channel content other than DIST1/DIST2/RSSI1/RSSI2
  kDeviceError,     // an sFA answer (the scanner's error code)
};
const char* parseFailureName(ParseFailure failure);  // "truncated", "bad_number", ...

class ParseError : public std::runtime_error {
 public:
  ParseError(ParseFailure failure, const std::string& message)
      : std::runtime_error(std::string(parseFailureName(failure)) + ": " + message),
        failure_(failure) {}
  ParseFailure failure() const { return failure_; }

 private:
  ParseFailure failure_;
};

// "\x02" + body + "\x03".
std::string frame(const std::string& body);
// The body's fields split at single spaces (empty fields from double spaces are kept, so they
// fail where a number is expected).
std::vector<std::string> splitFields(const std::string& body);

// Reads fields one after the other, naming the field in every error.
class FieldReader {
 public:
  explicit FieldReader(std::vector<std::string> fields) : fields_(std::move(fields)) {}
  const std::string& text(const char* what);
  // A number (hex, or decimal with a sign), checked against [min, max].
  int64_t integer(const char* what, int64_t min, int64_t max);
  uint32_t hex32(const char* what);  // up to 8 hex digits, no sign (float bit patterns)
  // An IEEE 754 single given as 8 hex digits (the scale factor 3F800000 = 1.0), finite.
  float real(const char* what);
  bool atEnd() const { return next_ >= fields_.size(); }
  std::size_t remaining() const { return fields_.size() - next_; }
  std::size_t position() const { return next_; }

 private:
  std::vector<std::string> fields_;
  std::size_t next_ = 0;
};

// Cuts a byte stream into telegram bodies (without STX/ETX). Bytes outside STX..ETX are
// discarded and counted; a telegram longer than max_telegram_bytes is dropped (overflow).
class TelegramReader {
 public:
  explicit TelegramReader(std::size_t max_telegram_bytes = 64 * 1024)
      : max_bytes_(max_telegram_bytes) {}
  void feed(const char* data, std::size_t size);
  void feed(const std::string& data) { feed(data.data(), data.size()); }
  // Moves the next complete telegram's body into body; false when none is complete.
  bool next(std::string& body);
  void clear();

  uint64_t discardedBytes() const { return discarded_bytes_; }
  uint64_t overflows() const { return overflows_; }

 private:
  std::size_t max_bytes_;
  bool in_telegram_ = false;
  std::string current_;
  std::vector<std::string> complete_;
  std::size_t first_complete_ = 0;
  uint64_t discarded_bytes_ = 0;
  uint64_t overflows_ = 0;
};

}  // namespace shoring_lms100
