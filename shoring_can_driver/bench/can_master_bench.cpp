// Benchmark of the CANopen master on the virtual bus (run it with bench/can_master): frames
// per second through the master, SDO round trips against a simulated drive, and the
// SYNC-to-set-point cycle of the six LWA4P joints against the 50 ms SYNC period and the
// capacity of a 500 kbit/s bus, and how fast a drive that reboots, leaves Operational, faults
// or falls silent stops the chain. Prints Markdown tables.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <mutex>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

#include "shoring_can_driver/canopen_master.h"
#include "shoring_can_driver/drive_chain.h"
#include "shoring_can_driver/logging.h"
#include "shoring_can_driver/simulated_chain.h"
#include "shoring_can_driver/trajectory_executor.h"
#include "shoring_can_driver/virtual_bus.h"

using namespace shoring_can_driver;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

namespace {

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, size_t(std::ceil(p / 100.0 * double(v.size())) - 1));
  return v[i];
}

void receiveThroughput(size_t frames) {
  auto bus = std::make_shared<VirtualBus>("bench_rx");
  VirtualTransport master_side(bus, frames + 16), peer(bus);
  peer.open();
  CanopenMaster master(master_side);
  std::atomic<size_t> seen{0};
  master.onCobId(0x183, [&](const CanFrame&) { seen++; });
  master.start();
  const CanFrame tpdo(0x183, {0x27, 0x06, 0x10, 0x27, 0x00, 0x00});
  const auto start = Clock::now();
  for (size_t i = 0; i < frames; ++i) peer.send(tpdo);
  while (seen.load() < frames) std::this_thread::sleep_for(std::chrono::microseconds(100));
  const double t = seconds(Clock::now() - start);
  master.stop();
  std::printf("| receive and dispatch (TPDO to a handler) | %zu | %.3f s | %.0f |\n", frames, t,
              double(frames) / t);
}

void sendThroughput(size_t frames) {
  auto bus = std::make_shared<VirtualBus>("bench_tx");
  VirtualTransport master_side(bus);
  std::atomic<size_t> seen{0};
  bus->addListener([&](const CanFrame&) { seen++; });
  CanopenMaster master(master_side);
  master.start();
  const CanFrame rpdo(0x203, {0x1F, 0x00, 0x10, 0x27, 0x00, 0x00});
  const auto start = Clock::now();
  for (size_t i = 0; i < frames; ++i) master.sendFrame(rpdo);
  const double t = seconds(Clock::now() - start);
  master.stop();
  std::printf("| send (RPDO onto the bus) | %zu | %.3f s | %.0f |\n", frames, t,
              double(frames) / t);
}

void sdoRoundTrips(size_t transfers) {
  auto bus = std::make_shared<VirtualBus>("bench_sdo");
  SimCia402Drive drive(bus, 3);
  drive.powerOn();
  VirtualTransport transport(bus);
  CanopenMaster master(transport);
  master.start();
  std::vector<double> expedited_us, segmented_us;
  for (size_t i = 0; i < transfers; ++i) {
    auto t0 = Clock::now();
    master.uploadUnsigned(3, 0x6064, 0);
    expedited_us.push_back(seconds(Clock::now() - t0) * 1e6);
    t0 = Clock::now();
    master.uploadString(3, 0x1008, 0);
    segmented_us.push_back(seconds(Clock::now() - t0) * 1e6);
  }
  master.stop();
  auto row = [](const char* what, const std::vector<double>& us, int frames) {
    const double mean = std::accumulate(us.begin(), us.end(), 0.0) / double(us.size());
    std::printf("| %s | %d | %.1f us | %.1f us | %.0f |\n", what, frames, percentile(us, 50),
                percentile(us, 99), 1e6 / mean);
  };
  row("expedited upload (0x6064, 4 bytes)", expedited_us, 2);
  row("segmented upload (0x1008, 25 bytes)", segmented_us, 10);
}

struct CycleResult {
  std::vector<double> cycle_ms;     // pre-SYNC hook to the sixth TPDO1 dispatched
  std::vector<double> interval_ms;  // between SYNCs
  double bus_load = 0.0;            // worst-case bits / capacity
  double frames_per_cycle = 0.0;
};

CycleResult syncCycle(milliseconds period, int cycles) {
  BusConfig config = loadBusConfig(std::string(PACKAGE_SOURCE_DIR) + "/config/lwa4p_bus.yaml");
  config.sync_period = period;
  auto bus = std::make_shared<VirtualBus>("bench_cycle_" + std::to_string(period.count()));
  SimulatedChain sims(bus, config, 50.0);
  sims.powerOn();
  VirtualTransport transport(bus);
  CanopenMaster master(transport);
  std::mutex m;
  Clock::time_point cycle_start{}, last_sync{};
  int tpdos_this_cycle = 0;
  bool measuring = false;
  CycleResult result;
  master.addPreSyncHook([&] {  // registered before the chain's: runs first
    std::lock_guard<std::mutex> lock(m);
    const auto now = Clock::now();
    if (measuring && last_sync != Clock::time_point{}) {
      result.interval_ms.push_back(seconds(now - last_sync) * 1e3);
    }
    last_sync = now;
    cycle_start = now;
    tpdos_this_cycle = 0;
  });
  for (uint32_t node = 3; node <= 8; ++node) {
    master.onCobId(0x180 + node, [&](const CanFrame&) {
      std::lock_guard<std::mutex> lock(m);
      if (++tpdos_this_cycle == 6 && measuring) {
        result.cycle_ms.push_back(seconds(Clock::now() - cycle_start) * 1e3);
      }
    });
  }
  DriveChain chain(master, config);
  TrajectoryExecutor executor(chain);
  master.start();
  chain.init();
  // A slow sweep of all six joints, longer than the measurement.
  TrajectoryGoal goal;
  for (const auto& d : config.drives) goal.joint_names.push_back(d.name);
  const double duration_s =
      std::max(2.0, 1.5 * cycles * std::chrono::duration<double>(period).count());
  goal.points.push_back({std::vector<double>(6, 0.3), {}, duration_s / 2});
  goal.points.push_back({std::vector<double>(6, -0.3), {}, duration_s});
  TrajectoryError error;
  std::string message;
  if (!executor.start(goal, &error, &message)) {
    std::fprintf(stderr, "trajectory rejected: %s\n", message.c_str());
    std::exit(1);
  }
  std::this_thread::sleep_for(period * 2);
  const uint64_t bits0 = bus->bitsDelivered(), frames0 = bus->framesDelivered();
  const auto t0 = Clock::now();
  {
    std::lock_guard<std::mutex> lock(m);
    measuring = true;
  }
  std::this_thread::sleep_for(period * cycles);
  {
    std::lock_guard<std::mutex> lock(m);
    measuring = false;
  }
  const double elapsed = seconds(Clock::now() - t0);
  result.bus_load = double(bus->bitsDelivered() - bits0) / elapsed / double(config.bitrate);
  result.frames_per_cycle = double(bus->framesDelivered() - frames0) / elapsed *
                            std::chrono::duration<double>(period).count();
  master.stop();
  return result;
}

void analyticBusLoad() {
  // Per 50 ms cycle of the LWA4P mapping: SYNC, 6 RPDO1 (6 bytes), 6 TPDO1 (6 bytes),
  // 6 TPDO2 (4 bytes); heartbeats of the six joints and the master: 7 per 100 ms (1 byte).
  const unsigned sync = worstCaseFrameBits(CanFrame(0x080, {}));
  const unsigned pdo6 = worstCaseFrameBits(CanFrame(0x203, {0, 0, 0, 0, 0, 0}));
  const unsigned pdo4 = worstCaseFrameBits(CanFrame(0x283, {0, 0, 0, 0}));
  const unsigned hb = worstCaseFrameBits(CanFrame(0x703, {0}));
  const double bits_per_cycle = sync + 6.0 * pdo6 + 6.0 * pdo6 + 6.0 * pdo4 + 7.0 * hb * 0.5;
  std::printf("\n| frame | worst-case bits | per 50 ms cycle |\n|---|---:|---:|\n");
  std::printf("| SYNC (0 bytes) | %u | 1 |\n", sync);
  std::printf("| RPDO1 controlword + IP set-point (6 bytes) | %u | 6 |\n", pdo6);
  std::printf("| TPDO1 statusword + position (6 bytes) | %u | 6 |\n", pdo6);
  std::printf("| TPDO2 velocity (4 bytes) | %u | 6 |\n", pdo4);
  std::printf("| heartbeat of 6 joints + master (1 byte, every 100 ms) | %u | 3.5 |\n", hb);
  const double wire_bits = sync + 6.0 * pdo6 + 6.0 * pdo6 + 6.0 * pdo4;
  std::printf(
      "\nThe virtual bus delivers at once; on the wire, SYNC, six RPDOs and twelve TPDOs "
      "take %.0f bits = %.2f ms at 500 kbit/s, which a real cycle adds to the software "
      "cycle above.\n",
      wire_bits, 1e3 * wire_bits / 500000);
  std::printf(
      "\nBits per cycle: %.0f of %.0f at 500 kbit/s = %.1f %% bus load; "
      "the bus alone would allow a SYNC period down to %.1f ms.\n",
      bits_per_cycle, 500000 * 0.05, 100.0 * bits_per_cycle / (500000 * 0.05),
      1e3 * bits_per_cycle / 500000);
}

// How fast a drive that changes state is noticed, at the robot's timing (lwa4p_bus.yaml: SYNC
// 50 ms, heartbeat 100 ms, lost after 3 x): from the simulated event to the first Quick stop
// RPDO to another joint on the bus, and to the trajectory's abort.
void stateDetection(int trials) {
  // The faults are on purpose: keep their log lines out of the tables.
  shoring_common::setLogSink([](LogLevel, const std::string&, const std::string&) {});
  const BusConfig config =
      loadBusConfig(std::string(PACKAGE_SOURCE_DIR) + "/config/lwa4p_bus.yaml");
  struct Scenario {
    const char* name;
    std::function<void(SimCia402Drive&)> trigger;
    std::function<void(SimCia402Drive&)> undo;
  };
  const std::vector<Scenario> scenarios = {
      {"reboot (boot-up message)", [](SimCia402Drive& d) { d.reboot(); }, nullptr},
      {"drop to pre-operational (heartbeat 0x7F)",
       [](SimCia402Drive& d) { d.enterPreOperational(); }, nullptr},
      {"EMCY 0x8611 and Fault", [](SimCia402Drive& d) { d.injectFault(0x8611); }, nullptr},
      {"silent (heartbeat lost)", [](SimCia402Drive& d) { d.setSilent(true); },
       [](SimCia402Drive& d) { d.setSilent(false); }},
  };
  for (const Scenario& scenario : scenarios) {
    auto bus = std::make_shared<VirtualBus>(std::string("bench_state_") + scenario.name);
    SimulatedChain sims(bus, config);
    VirtualTransport transport(bus);
    CanopenMaster master(transport);
    std::mutex m;
    Clock::time_point triggered{}, quick_stop{};
    bus->addListener([&](const CanFrame& f) {
      if (f.id == 0x203 && f.dlc >= 2 && (f.data[0] & 0x87) == 0x02) {
        std::lock_guard<std::mutex> lock(m);
        if (triggered != Clock::time_point{} && quick_stop == Clock::time_point{}) {
          quick_stop = Clock::now();
        }
      }
    });
    DriveChain chain(master, config);
    TrajectoryExecutor executor(chain);
    sims.powerOn();
    master.start();
    chain.init();
    std::vector<double> to_stop_ms, to_abort_ms;
    std::string cause;
    for (int t = 0; t < trials; ++t) {
      TrajectoryGoal goal;
      for (const auto& d : config.drives) goal.joint_names.push_back(d.name);
      goal.points.push_back({std::vector<double>(6, t % 2 ? -0.2 : 0.2), {}, 2.0});
      TrajectoryError error;
      std::string message;
      if (!executor.start(goal, &error, &message)) {
        std::fprintf(stderr, "trajectory rejected: %s\n", message.c_str());
        std::exit(1);
      }
      // Events at different phases of the SYNC cycle: 300 ms plus 0, 7, 14, ... ms.
      std::this_thread::sleep_for(milliseconds(300 + 7 * (t % 8)));
      const Clock::time_point t0 = Clock::now();
      {
        std::lock_guard<std::mutex> lock(m);
        triggered = t0;
        quick_stop = {};
      }
      scenario.trigger(*sims.find("arm_4_joint"));
      while (executor.status().phase == TrajectoryStatus::Phase::kActive &&
             Clock::now() - t0 < std::chrono::seconds(5)) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      to_abort_ms.push_back(seconds(Clock::now() - t0) * 1e3);
      std::this_thread::sleep_for(milliseconds(100));
      {
        std::lock_guard<std::mutex> lock(m);
        if (quick_stop != Clock::time_point{}) to_stop_ms.push_back(seconds(quick_stop - t0) * 1e3);
        triggered = {};
      }
      cause = executor.status().message;
      if (scenario.undo) scenario.undo(*sims.find("arm_4_joint"));
      chain.recover();
    }
    master.stop();
    std::printf("| %s | %zu | %.1f ms | %.1f ms | %.1f ms | %.1f ms | %s |\n", scenario.name,
                to_stop_ms.size(), percentile(to_stop_ms, 50), percentile(to_stop_ms, 100),
                percentile(to_abort_ms, 50), percentile(to_abort_ms, 100), cause.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const size_t frames = quick ? 20000 : 200000;
  std::printf("### Frames per second through the master (virtual bus, one process)\n\n");
  std::printf("| path | frames | time | frames/s |\n|---|---:|---:|---:|\n");
  receiveThroughput(frames);
  sendThroughput(frames);
  std::printf("\n### SDO round trips against a simulated drive\n\n");
  std::printf("| transfer | frames | median | p99 | transfers/s |\n|---|---:|---:|---:|---:|\n");
  sdoRoundTrips(quick ? 500 : 5000);
  std::printf("\n### SYNC-to-set-point cycle, six joints (LWA4P mapping)\n\n");
  std::printf(
      "Cycle: from the pre-SYNC hook (trajectory sample, six RPDOs, SYNC) until the "
      "master has dispatched the sixth TPDO1 answering that SYNC.\n\n");
  std::printf(
      "| SYNC period | cycles | cycle median | cycle p99 | cycle max | share of period "
      "(p99) | SYNC interval mean | SYNC jitter max | frames/cycle | bus load (measured) "
      "|\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int period_ms : {50, 10}) {
    const int cycles = quick ? 40 : (period_ms == 50 ? 200 : 1000);
    const CycleResult r = syncCycle(milliseconds(period_ms), cycles);
    double jitter = 0.0;
    for (double i : r.interval_ms) jitter = std::max(jitter, std::fabs(i - period_ms));
    const double mean_interval = std::accumulate(r.interval_ms.begin(), r.interval_ms.end(), 0.0) /
                                 double(std::max<size_t>(1, r.interval_ms.size()));
    std::printf(
        "| %d ms | %zu | %.3f ms | %.3f ms | %.3f ms | %.2f %% | %.3f ms | %.3f ms | %.1f "
        "| %.1f %% |\n",
        period_ms, r.cycle_ms.size(), percentile(r.cycle_ms, 50), percentile(r.cycle_ms, 99),
        percentile(r.cycle_ms, 100), 100.0 * percentile(r.cycle_ms, 99) / period_ms, mean_interval,
        jitter, r.frames_per_cycle, 100.0 * r.bus_load);
  }
  analyticBusLoad();
  std::printf(
      "\n### A drive that changes state: event to Quick stop and to the goal's abort\n\n"
      "Robot timing (lwa4p_bus.yaml: SYNC 50 ms, heartbeat 100 ms, lost after 3 x 100 ms); "
      "the event is simulated on arm_4_joint mid-trajectory, the Quick stop is the first "
      "RPDO1 with that command to arm_1_joint.\n\n");
  std::printf(
      "| event | trials | to Quick stop (median) | (max) | to abort (median) | (max) | "
      "abort message |\n|---|---:|---:|---:|---:|---:|---|\n");
  stateDetection(quick ? 3 : 10);
  return 0;
}
