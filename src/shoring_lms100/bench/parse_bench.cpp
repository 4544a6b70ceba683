// Benchmark: how long the driver takes per scan telegram (framing, parsing, conversion to a
// LaserScan), for the LMS100's 541 readings (0.5 deg) and 1081 readings (0.25 deg), with and
// without an RSSI channel. Prints a table; run: rosrun shoring_lms100 lms100_bench [repeats].
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "shoring_lms100/cola.h"
#include "shoring_lms100/laser_scan.h"
#include "shoring_lms100/telegrams.h"

using namespace shoring_lms100;

namespace {

std::string telegram(int readings, int step, bool rssi) {
  char head[256];
  std::snprintf(head, sizeof head,
                "sSN LMDscandata 1 1 89A27F 0 0 343 347 27477BA9 2747813B 0 0 0 0 0 9C4 B4 0 1 "
                "DIST1 3F800000 00000000 FFF92230 %X %X",
                step, readings);
  std::string body = head;
  for (int i = 0; i < readings; ++i) body += (i % 7 == 0) ? " 0" : " 1F4C";
  if (rssi) {
    std::snprintf(head, sizeof head, " 1 RSSI1 3F800000 00000000 FFF92230 %X %X", step, readings);
    body += head;
    for (int i = 0; i < readings; ++i) body += " C8";
  } else {
    body += " 0";
  }
  return body + " 0 0 0 0 0";
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 2000;
  std::printf("%-28s %8s %10s %12s %12s\n", "telegram", "bytes", "repeats", "us/telegram",
              "telegrams/s");
  struct Case {
    const char* name;
    int readings, step;
    bool rssi;
    const char* config;
  };
  const Case cases[] = {
      {"541 readings (0.5 deg)", 541, 5000, false, "sRA LMPscancfg 9C4 1 1388 FFF92230 225510"},
      {"541 readings + RSSI1", 541, 5000, true, "sRA LMPscancfg 9C4 1 1388 FFF92230 225510"},
      {"1081 readings (0.25 deg)", 1081, 2500, false, "sRA LMPscancfg 9C4 1 9C4 FFF92230 225510"},
      {"1081 readings + RSSI1", 1081, 2500, true, "sRA LMPscancfg 9C4 1 9C4 FFF92230 225510"},
  };
  for (const Case& c : cases) {
    const std::string framed = frame(telegram(c.readings, c.step, c.rssi));
    const ScanConfig config = parseScanConfig(c.config);
    TelegramReader reader;
    std::string body;
    std::size_t checksum = 0;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < repeats; ++i) {
      reader.feed(framed);
      if (!reader.next(body)) return 1;
      const LaserScanData scan = toLaserScan(parseScanData(body), config, ScanLimits{});
      checksum += scan.ranges_m.size();
    }
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (checksum != static_cast<std::size_t>(repeats) * c.readings) return 1;
    std::printf("%-28s %8zu %10d %12.1f %12.0f\n", c.name, framed.size(), repeats,
                s / repeats * 1e6, repeats / s);
  }
  return 0;
}
