// canopen_tool: the CANopen master's SDO client and NMT from the command line, on any bus URI.
//
//   canopen_tool BUS upload NODE INDEX SUB
//   canopen_tool BUS download NODE INDEX SUB HEXBYTES
//   canopen_tool BUS nmt NODE start|stop|preop|reset|reset_comm
//   options (before BUS): --timeout-ms N (SDO client timeout, default 1000)
//
// An upload prints "INDEX/SUB: N bytes: HEX"; errors go to stderr with exit code 1 (the
// transfer failed: abort code and meaning) or 2 (bad arguments, a bus that cannot be made, a
// standard output that cannot be written: the upload is then printed on stderr).
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "shoring_can_driver/candump_log.h"
#include "shoring_can_driver/canopen_master.h"

using namespace shoring_can_driver;

namespace {

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "canopen_tool: %s\nusage: canopen_tool [--timeout-ms N] BUS upload NODE INDEX SUB\n"
               "       canopen_tool [--timeout-ms N] BUS download NODE INDEX SUB HEXBYTES\n"
               "       canopen_tool BUS nmt NODE start|stop|preop|reset|reset_comm\n",
               why.c_str());
  std::exit(2);
}

unsigned long number(const char* text, unsigned long max, const char* what) {
  char* end = nullptr;
  errno = 0;
  const unsigned long value = std::strtoul(text, &end, 0);
  if (!*text || *end || errno || text[0] == '-' || value > max) {
    usage(std::string(what) + " '" + text + "' is not a number in 0.." + std::to_string(max));
  }
  return value;
}

std::vector<uint8_t> hexBytes(const std::string& text) {
  if (text.empty() || text.size() % 2 || text.size() > 2048) {
    usage("HEXBYTES '" + text + "' must be an even number of hex digits (at most 1024 bytes)");
  }
  std::vector<uint8_t> bytes;
  for (size_t i = 0; i < text.size(); i += 2) {
    const std::string pair = text.substr(i, 2);
    if (!isxdigit(static_cast<unsigned char>(pair[0])) ||
        !isxdigit(static_cast<unsigned char>(pair[1]))) {
      usage("HEXBYTES '" + text + "' is not hexadecimal");
    }
    bytes.push_back(uint8_t(std::strtoul(pair.c_str(), nullptr, 16)));
  }
  return bytes;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  long timeout_ms = 1000;
  if (args.size() >= 2 && args[0] == "--timeout-ms") {
    timeout_ms = long(number(args[1].c_str(), 60000, "--timeout-ms"));
    if (timeout_ms == 0) usage("--timeout-ms must be > 0");
    args.erase(args.begin(), args.begin() + 2);
  }
  if (args.size() < 3) usage("too few arguments");
  const std::string command = args[1];
  const uint8_t node = uint8_t(number(args[2].c_str(), 127, "NODE"));
  if (node == 0 && command != "nmt") usage("NODE must be 1..127");
  shoring_common::BusUri bus;
  try {
    bus = shoring_common::BusUri::parse(args[0]);
  } catch (const shoring_common::BusUriError& e) {
    usage(std::string("BUS: ") + e.what());
  }
  // A bus that cannot be made (a replay log that is a directory, empty or malformed) is bad
  // input too.
  std::unique_ptr<CanTransport> transport;
  try {
    transport = makeTransport(bus);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "canopen_tool: BUS '%s': %s\n", args[0].c_str(), e.what());
    return 2;
  }
  try {
    CanopenMaster master(*transport);
    master.setSdoTimeout(std::chrono::milliseconds(timeout_ms));
    master.start();
    if (command == "upload" && args.size() == 5) {
      const uint16_t index = uint16_t(number(args[3].c_str(), 0xFFFF, "INDEX"));
      const uint8_t sub = uint8_t(number(args[4].c_str(), 0xFF, "SUB"));
      const std::vector<uint8_t> data = master.sdoUpload(node, index, sub);
      char head[48];
      std::snprintf(head, sizeof head, "0x%04X/%u: %zu bytes: ", index, sub, data.size());
      std::string line = head;
      for (uint8_t b : data) {
        char hex[3];
        std::snprintf(hex, sizeof hex, "%02X", b);
        line += hex;
      }
      // An upload can be the only copy of a drive's setting: when nobody can read stdout, the
      // value goes to stderr instead of being lost at exit.
      if (std::printf("%s\n", line.c_str()) < 0 || std::fflush(stdout) != 0) {
        std::fprintf(stderr, "canopen_tool: standard output is closed (%s); the upload: %s\n",
                     std::strerror(errno), line.c_str());
        master.stop();
        return 2;
      }
    } else if (command == "download" && args.size() == 6) {
      const uint16_t index = uint16_t(number(args[3].c_str(), 0xFFFF, "INDEX"));
      const uint8_t sub = uint8_t(number(args[4].c_str(), 0xFF, "SUB"));
      master.sdoDownload(node, index, sub, hexBytes(args[5]));
    } else if (command == "nmt" && args.size() == 4) {
      const std::string what = args[3];
      using canopen::NmtCommand;
      const NmtCommand nmt = what == "start"        ? NmtCommand::kStart
                             : what == "stop"       ? NmtCommand::kStop
                             : what == "preop"      ? NmtCommand::kEnterPreOperational
                             : what == "reset"      ? NmtCommand::kResetNode
                             : what == "reset_comm" ? NmtCommand::kResetCommunication
                                                    : (usage("unknown NMT command '" + what + "'"),
                                                       NmtCommand::kStart);
      if (!master.sendNmt(nmt, node)) throw CanError("NMT command not sent");
    } else {
      usage("unknown command or wrong number of arguments");
    }
    master.stop();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "canopen_tool: %s\n", e.what());
    return 1;
  }
  return 0;
}
