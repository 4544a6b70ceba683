// Bus configuration (YAML): bit rate, SYNC and heartbeat timing, and per drive its node id,
// mode, units, limits and PDO mapping. The LWA4P's bus is config/lwa4p_bus.yaml.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "shoring_can_driver/canopen.h"
#include "shoring_can_driver/cia402.h"

namespace shoring_can_driver {

struct DriveConfig {
  std::string name;  // joint name (URDF)
  uint8_t node_id = 0;
  cia402::Mode mode = cia402::Mode::kInterpolatedPosition;
  cia402::UnitConversion units = cia402::UnitConversion::milliDegree();
  double min_position_rad = -M_PI;
  double max_position_rad = M_PI;
  double max_velocity_rad_s = 1.0;
  int16_t quick_stop_option_code = 6;  // 6: stop on the quick stop ramp, stay in Quick stop active
  std::vector<canopen::PdoConfig> rpdos;  // master -> drive
  std::vector<canopen::PdoConfig> tpdos;  // drive -> master
};

struct BusConfig {
  std::string name = "can";
  unsigned bitrate = 500000;
  std::chrono::milliseconds sync_period{50};
  std::chrono::milliseconds heartbeat_producer{100};
  double heartbeat_timeout_factor = 3.0;
  // The master's own heartbeat (0: none); the drives consume it (0x1016) with the same factor
  // and stop when the driver dies.
  uint8_t master_node_id = 127;
  std::chrono::milliseconds master_heartbeat{0};
  std::chrono::milliseconds boot_timeout{2000};
  std::chrono::milliseconds sdo_timeout{200};
  std::chrono::milliseconds state_timeout{1000};  // for a CiA 402 state change
  std::vector<DriveConfig> drives;

  const DriveConfig* find(const std::string& name) const;
};

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws ConfigError naming the source and the field that is wrong.
BusConfig parseBusConfig(const std::string& yaml_text, const std::string& source = "<string>");
BusConfig loadBusConfig(const std::string& path);

}  // namespace shoring_can_driver
