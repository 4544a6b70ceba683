#include "shoring_can_driver/bus_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace shoring_can_driver {
namespace {

template <typename T>
T get(const YAML::Node& node, const std::string& key, const T& fallback, const std::string& where) {
  const YAML::Node value = node[key];
  if (!value) return fallback;
  try {
    return value.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(where + "." + key + ": cannot read '" + YAML::Dump(value) + "'");
  }
}

std::vector<canopen::PdoConfig> parsePdos(const YAML::Node& list, const std::string& where) {
  std::vector<canopen::PdoConfig> pdos;
  if (!list) return pdos;
  if (!list.IsSequence()) throw ConfigError(where + " must be a list of PDOs");
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    const YAML::Node p = list[i];
    canopen::PdoConfig pdo;
    pdo.number = get<unsigned>(p, "number", 0, at);
    if (pdo.number < 1 || pdo.number > 4) throw ConfigError(at + ".number must be 1..4");
    pdo.cob_id = get<uint32_t>(p, "cob_id", 0, at);
    if (pdo.cob_id > 0x7FF) {
      throw ConfigError(at + ".cob_id " + std::to_string(pdo.cob_id) +
                        " is not an 11-bit CAN id (1..0x7FF; 0: the pre-defined one)");
    }
    const unsigned type = get<unsigned>(p, "transmission_type", 1, at);
    if (type > 255 || (type > 240 && type < 254)) {
      throw ConfigError(at + ".transmission_type " + std::to_string(type) +
                        " is reserved (use 0-240, 254 or 255)");
    }
    pdo.transmission_type = uint8_t(type);
    const YAML::Node mapping = p["mapping"];
    if (!mapping || !mapping.IsSequence() || mapping.size() == 0) {
      throw ConfigError(at + ".mapping must be a non-empty list of {index, sub, bits}");
    }
    for (size_t k = 0; k < mapping.size(); ++k) {
      const std::string mat = at + ".mapping[" + std::to_string(k) + "]";
      canopen::PdoEntry e;
      e.index = uint16_t(get<unsigned>(mapping[k], "index", 0, mat));
      e.sub = uint8_t(get<unsigned>(mapping[k], "sub", 0, mat));
      const unsigned bits = get<unsigned>(mapping[k], "bits", 0, mat);
      if (e.index == 0) throw ConfigError(mat + ".index is missing");
      if (bits != 8 && bits != 16 && bits != 32)
        throw ConfigError(mat + ".bits must be 8, 16 or 32");
      e.bits = uint8_t(bits);
      pdo.mapping.push_back(e);
    }
    if (pdo.totalBits() > 64) {
      throw ConfigError(at + " maps " + std::to_string(pdo.totalBits()) + " bits (at most 64)");
    }
    pdos.push_back(pdo);
  }
  return pdos;
}

bool maps(const std::vector<canopen::PdoConfig>& pdos, uint16_t index, uint8_t sub) {
  for (const auto& p : pdos) {
    for (const auto& e : p.mapping) {
      if (e.index == index && e.sub == sub) return true;
    }
  }
  return false;
}

}  // namespace

const DriveConfig* BusConfig::find(const std::string& drive_name) const {
  for (const auto& d : drives) {
    if (d.name == drive_name) return &d;
  }
  return nullptr;
}

BusConfig parseBusConfig(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw ConfigError(source + ": expected a mapping with 'bus' and 'drives'");
  BusConfig config;
  const YAML::Node bus = root["bus"];
  const std::string bw = source + ": bus";
  if (bus) {
    config.name = get<std::string>(bus, "name", config.name, bw);
    config.bitrate = get<unsigned>(bus, "bitrate", config.bitrate, bw);
    config.sync_period = std::chrono::milliseconds(get<int>(bus, "sync_period_ms", 50, bw));
    config.heartbeat_producer =
        std::chrono::milliseconds(get<int>(bus, "heartbeat_producer_ms", 100, bw));
    config.heartbeat_timeout_factor = get<double>(bus, "heartbeat_timeout_factor", 3.0, bw);
    config.master_node_id = uint8_t(get<int>(bus, "master_node_id", 127, bw));
    config.master_heartbeat =
        std::chrono::milliseconds(get<int>(bus, "master_heartbeat_ms", 0, bw));
    config.boot_timeout = std::chrono::milliseconds(get<int>(bus, "boot_timeout_ms", 2000, bw));
    config.sdo_timeout = std::chrono::milliseconds(get<int>(bus, "sdo_timeout_ms", 200, bw));
    config.state_timeout = std::chrono::milliseconds(get<int>(bus, "state_timeout_ms", 1000, bw));
  }
  if (config.sync_period.count() <= 0) throw ConfigError(bw + ".sync_period_ms must be > 0");
  if (config.heartbeat_producer.count() <= 0) {
    throw ConfigError(bw + ".heartbeat_producer_ms must be > 0");
  }
  if (!std::isfinite(config.heartbeat_timeout_factor) ||
      !(config.heartbeat_timeout_factor >= 1.0)) {
    throw ConfigError(bw + ".heartbeat_timeout_factor must be >= 1");
  }
  if (config.bitrate == 0 || config.bitrate > 1000000) {
    throw ConfigError(bw + ".bitrate must be 1..1000000 bit/s");
  }
  if (config.master_node_id < 1 || config.master_node_id > 127) {
    throw ConfigError(bw + ".master_node_id must be 1..127");
  }
  if (config.master_heartbeat.count() < 0)
    throw ConfigError(bw + ".master_heartbeat_ms must be >= 0");
  const YAML::Node defaults = root["drive_defaults"] ? root["drive_defaults"] : YAML::Node();
  const YAML::Node drives = root["drives"];
  if (!drives || !drives.IsSequence() || drives.size() == 0) {
    throw ConfigError(source + ": 'drives' must be a non-empty list");
  }
  std::set<int> ids;
  std::set<std::string> names;
  for (size_t i = 0; i < drives.size(); ++i) {
    const YAML::Node d = drives[i];
    const std::string at = source + ": drives[" + std::to_string(i) + "]";
    auto pick = [&](const std::string& key) { return d[key] ? d : defaults; };
    DriveConfig drive;
    drive.name = get<std::string>(d, "name", "", at);
    if (drive.name.empty()) throw ConfigError(at + ".name is missing");
    const int id = get<int>(d, "node_id", 0, at);
    if (id < 1 || id > 127)
      throw ConfigError(at + ".node_id " + std::to_string(id) + " is not 1..127");
    if (!ids.insert(id).second)
      throw ConfigError(at + ": node_id " + std::to_string(id) + " twice");
    if (!names.insert(drive.name).second)
      throw ConfigError(at + ": name '" + drive.name + "' twice");
    drive.node_id = uint8_t(id);
    try {
      drive.mode =
          cia402::modeFromName(get<std::string>(pick("mode"), "mode", "interpolated_position", at));
      drive.units = cia402::UnitConversion::fromName(
          get<std::string>(pick("position_unit"), "position_unit", "millidegree", at),
          get<double>(pick("counts_per_rad"), "counts_per_rad", 0.0, at));
    } catch (const std::invalid_argument& e) {
      throw ConfigError(at + ": " + e.what());
    }
    drive.min_position_rad = get<double>(pick("min_position_rad"), "min_position_rad", -M_PI, at);
    drive.max_position_rad = get<double>(pick("max_position_rad"), "max_position_rad", M_PI, at);
    if (drive.min_position_rad >= drive.max_position_rad) {
      throw ConfigError(at + ": min_position_rad must be below max_position_rad");
    }
    drive.max_velocity_rad_s =
        get<double>(pick("max_velocity_rad_s"), "max_velocity_rad_s", 1.0, at);
    if (drive.max_velocity_rad_s <= 0) throw ConfigError(at + ".max_velocity_rad_s must be > 0");
    drive.quick_stop_option_code =
        int16_t(get<int>(pick("quick_stop_option_code"), "quick_stop_option_code", 6, at));
    drive.rpdos = parsePdos(pick("rpdo")["rpdo"], at + ".rpdo");
    drive.tpdos = parsePdos(pick("tpdo")["tpdo"], at + ".tpdo");
    namespace o = cia402::object;
    if (!maps(drive.rpdos, o::kControlword, 0))
      throw ConfigError(at + ": no RPDO maps the controlword 0x6040");
    if (!maps(drive.tpdos, o::kStatusword, 0))
      throw ConfigError(at + ": no TPDO maps the statusword 0x6041");
    if (!maps(drive.tpdos, o::kPositionActual, 0)) {
      throw ConfigError(at + ": no TPDO maps the position actual value 0x6064");
    }
    const bool setpoint =
        drive.mode == cia402::Mode::kInterpolatedPosition ? maps(drive.rpdos, o::kIpDataRecord, 1)
        : drive.mode == cia402::Mode::kProfileVelocity    ? maps(drive.rpdos, o::kTargetVelocity, 0)
                                                       : maps(drive.rpdos, o::kTargetPosition, 0);
    if (!setpoint) {
      throw ConfigError(at + ": no RPDO maps the set-point of mode " +
                        cia402::modeName(drive.mode) + " (0x60C1/1, 0x607A or 0x60FF)");
    }
    config.drives.push_back(drive);
  }
  return config;
}

BusConfig loadBusConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("bus configuration '" + path + "' cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  return parseBusConfig(text.str(), path);
}

}  // namespace shoring_can_driver
