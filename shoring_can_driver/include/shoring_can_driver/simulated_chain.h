// One simulated CiA 402 drive per drive of a bus configuration, on a virtual bus, with the
// runner that produces their heartbeats. Used by the tests and by the nodes' simulation mode.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "shoring_can_driver/bus_config.h"
#include "shoring_can_driver/sim_cia402_drive.h"
#include "shoring_can_driver/sim_runner.h"

namespace shoring_can_driver {

class SimulatedChain {
 public:
  // Drives move at up to speed_factor times their configured maximum velocity.
  SimulatedChain(std::shared_ptr<VirtualBus> bus, const BusConfig& config,
                 double speed_factor = 1.5, std::map<std::string, double> initial_rad = {}) {
    for (const auto& d : config.drives) {
      SimDriveOptions options;
      options.device_name = "simulated drive " + d.name;
      const auto it = initial_rad.find(d.name);
      options.initial_position = it == initial_rad.end() ? 0 : d.units.toCounts(it->second);
      options.max_velocity = d.units.toCounts(d.max_velocity_rad_s * speed_factor);
      options.default_cycle_s = std::chrono::duration<double>(config.sync_period).count();
      // A drive run in profile velocity (the base's wheels) is simulated as a velocity drive
      // without interpolated position mode.
      options.interpolated_position = d.mode != cia402::Mode::kProfileVelocity;
      auto drive = std::make_unique<SimCia402Drive>(bus, d.node_id, options);
      SimCia402Drive* raw = drive.get();
      runner_.add([raw](SimulationRunner::Clock::time_point now) { raw->tick(now); });
      by_name_[d.name] = raw;
      drives_.push_back(std::move(drive));
    }
    runner_.start();
  }
  ~SimulatedChain() { runner_.stop(); }

  void powerOn() {
    for (auto& d : drives_) d->powerOn();
  }
  SimCia402Drive* find(const std::string& name) {
    auto it = by_name_.find(name);
    return it == by_name_.end() ? nullptr : it->second;
  }
  size_t size() const { return drives_.size(); }
  SimCia402Drive& at(size_t i) { return *drives_[i]; }

 private:
  std::vector<std::unique_ptr<SimCia402Drive>> drives_;
  std::map<std::string, SimCia402Drive*> by_name_;
  SimulationRunner runner_;
};

}  // namespace shoring_can_driver
