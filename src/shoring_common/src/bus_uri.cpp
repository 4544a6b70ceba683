#include "shoring_common/bus_uri.h"

#include <cctype>

namespace shoring_common {
namespace {

constexpr const char* kForms = "socketcan:IFACE, virtual:NAME, udp:PORT/NAME or replay:PATH";

[[noreturn]] void fail(const std::string& text, const std::string& why) {
  throw BusUriError("bus '" + text + "': " + why + " (use " + kForms + ")");
}

bool hasSpace(const std::string& s) {
  for (unsigned char c : s) {
    if (std::isspace(c) || std::iscntrl(c)) return true;
  }
  return false;
}

}  // namespace

const char* busSchemeName(BusUri::Scheme scheme) {
  switch (scheme) {
    case BusUri::Scheme::kSocketCan:
      return "socketcan";
    case BusUri::Scheme::kVirtual:
      return "virtual";
    case BusUri::Scheme::kUdp:
      return "udp";
    case BusUri::Scheme::kReplay:
      return "replay";
  }
  return "?";
}

BusUri BusUri::parse(const std::string& text) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos) fail(text, "no scheme");
  const std::string scheme = text.substr(0, colon);
  const std::string rest = text.substr(colon + 1);
  BusUri uri;
  if (scheme == "socketcan") {
    uri.scheme = Scheme::kSocketCan;
    if (rest.empty()) fail(text, "no interface name");
    if (rest.size() > 15) fail(text, "interface name longer than 15 characters");
    if (hasSpace(rest) || rest.find('/') != std::string::npos) {
      fail(text, "interface name with a space or '/'");
    }
    uri.interface = rest;
  } else if (scheme == "virtual") {
    uri.scheme = Scheme::kVirtual;
    if (rest.empty()) fail(text, "no bus name");
    if (hasSpace(rest)) fail(text, "bus name with a space");
    uri.name = rest;
  } else if (scheme == "udp") {
    uri.scheme = Scheme::kUdp;
    const size_t slash = rest.find('/');
    const std::string port = rest.substr(0, slash);
    if (port.empty() || port.size() > 5) fail(text, "the port must be a number in 1024..65535");
    for (unsigned char c : port) {
      if (!std::isdigit(c)) fail(text, "the port must be a number in 1024..65535");
    }
    const long value = std::stol(port);
    if (value < 1024 || value > 65535) fail(text, "the port must be a number in 1024..65535");
    uri.port = uint16_t(value);
    uri.name = slash == std::string::npos ? "" : rest.substr(slash + 1);
    if (hasSpace(uri.name)) fail(text, "bus name with a space");
  } else if (scheme == "replay") {
    uri.scheme = Scheme::kReplay;
    if (rest.empty()) fail(text, "no log file");
    uri.path = rest;
  } else {
    fail(text, "unknown scheme '" + scheme + "'");
  }
  return uri;
}

std::string BusUri::str() const {
  switch (scheme) {
    case Scheme::kSocketCan:
      return "socketcan:" + interface;
    case Scheme::kVirtual:
      return "virtual:" + name;
    case Scheme::kUdp:
      return "udp:" + std::to_string(port) + (name.empty() ? "" : "/" + name);
    case Scheme::kReplay:
      return "replay:" + path;
  }
  return "";
}

bool BusUri::operator==(const BusUri& other) const {
  return scheme == other.scheme && interface == other.interface && name == other.name &&
         port == other.port && path == other.path;
}

}  // namespace shoring_common
