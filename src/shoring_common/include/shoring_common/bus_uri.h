// The CAN bus a node talks to, named by one URI and parsed once:
//   socketcan:IFACE   a Linux SocketCAN interface (can0, vcan0)
//   virtual:NAME      an in-process virtual bus (the same name in one process is one bus)
//   udp:PORT[/NAME]   a bus shared by the processes of this machine (UDP on loopback, port
//                     1024..65535, frames filtered by NAME)
//   replay:PATH       a candump log played back (listen-only)
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace shoring_common {

// A bus URI that does not parse; the message quotes it and says what is wrong.
class BusUriError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct BusUri {
  enum class Scheme { kSocketCan, kVirtual, kUdp, kReplay };

  Scheme scheme = Scheme::kVirtual;
  std::string interface;  // socketcan: the interface name (at most 15 characters)
  std::string name;       // virtual: the bus name; udp: the bus name (may be empty)
  uint16_t port = 0;      // udp: the UDP port
  std::string path;       // replay: the candump log

  // Throws BusUriError naming the text and the part that is wrong.
  static BusUri parse(const std::string& text);
  // The canonical text: parse(uri.str()) == uri.
  std::string str() const;

  bool isVirtual() const { return scheme == Scheme::kVirtual; }
  bool isReplay() const { return scheme == Scheme::kReplay; }
  bool operator==(const BusUri& other) const;
  bool operator!=(const BusUri& other) const { return !(*this == other); }
};

const char* busSchemeName(BusUri::Scheme scheme);  // "socketcan", "virtual", "udp", "replay"

}  // namespace shoring_common
