#include "shoring_can_driver/bus_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace shoring_can_driver {
namespace {

// Largest configuration file read (the LWA4P's is 3 kB).
constexpr std::uintmax_t kMaxFileBytes = 1 << 20;

std::string lineOf(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? " (line " + std::to_string(mark.line + 1) + ")" : "";
}

std::string dump(const YAML::Node& node) {
  std::string text = YAML::Dump(node);
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// A mapping whose keys are scalars, each once, each one of `known`.
void checkKeys(const YAML::Node& map, const std::string& where,
               const std::vector<std::string>& known) {
  if (!map.IsMap()) throw ConfigError(where + lineOf(map) + " must be a mapping");
  std::map<std::string, int> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar()) {
      throw ConfigError(where + lineOf(it->first) + ": a key must be a plain name, not " +
                        dump(it->first));
    }
    const std::string key = it->first.Scalar();
    const int line = it->first.Mark().line + 1;
    const auto [previous, fresh] = seen.emplace(key, line);
    if (!fresh) {
      throw ConfigError(where + ": key '" + key + "' twice (lines " +
                        std::to_string(previous->second) + " and " + std::to_string(line) + ")");
    }
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      throw ConfigError(where + ": unknown key '" + key + "' (line " + std::to_string(line) +
                        "; known: " + joined(known) + ")");
    }
  }
}

// An integer within [low, high], read at full width before any narrowing.
int64_t integer(const YAML::Node& node, const std::string& key, int64_t fallback, int64_t low,
                int64_t high, const std::string& where) {
  const YAML::Node value = node[key];
  if (!value) return fallback;
  long long n = 0;
  try {
    if (!value.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    n = value.as<long long>();
  } catch (const YAML::Exception&) {
    throw ConfigError(where + "." + key + lineOf(value) + ": '" + dump(value) +
                      "' is not an integer");
  }
  if (n < low || n > high) {
    std::ostringstream text;
    text << where << "." << key << lineOf(value) << " is " << n << ", not " << low << ".." << high;
    if (high > 255) text << " (0x" << std::hex << std::uppercase << low << "..0x" << high << ")";
    throw ConfigError(text.str());
  }
  return n;
}

// A finite number within [low, high].
double real(const YAML::Node& node, const std::string& key, double fallback, double low,
            double high, const std::string& where) {
  const YAML::Node value = node[key];
  if (!value) return fallback;
  double x = 0.0;
  try {
    if (!value.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    x = value.as<double>();
  } catch (const YAML::Exception&) {
    throw ConfigError(where + "." + key + lineOf(value) + ": '" + dump(value) +
                      "' is not a number");
  }
  if (!std::isfinite(x) || x < low || x > high) {
    std::ostringstream text;
    text << where << "." << key << lineOf(value) << " is " << dump(value)
         << ", not a finite number in [" << low << ", " << high << "]";
    throw ConfigError(text.str());
  }
  return x;
}

std::string text(const YAML::Node& node, const std::string& key, const std::string& fallback,
                 const std::string& where) {
  const YAML::Node value = node[key];
  if (!value) return fallback;
  if (!value.IsScalar()) {
    throw ConfigError(where + "." + key + lineOf(value) + " must be a name, not " + dump(value));
  }
  return value.Scalar();
}

std::chrono::milliseconds millis(const YAML::Node& node, const std::string& key,
                                 std::chrono::milliseconds fallback, int64_t low, int64_t high,
                                 const std::string& where) {
  return std::chrono::milliseconds(integer(node, key, fallback.count(), low, high, where));
}

std::vector<canopen::PdoConfig> parsePdos(const YAML::Node& list, const std::string& where) {
  std::vector<canopen::PdoConfig> pdos;
  if (!list) return pdos;
  if (!list.IsSequence()) throw ConfigError(where + lineOf(list) + " must be a list of PDOs");
  if (list.size() > 4) throw ConfigError(where + lineOf(list) + " has more than 4 PDOs");
  std::set<unsigned> numbers;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    const YAML::Node p = list[i];
    checkKeys(p, at, {"number", "cob_id", "transmission_type", "mapping"});
    canopen::PdoConfig pdo;
    if (!p["number"]) throw ConfigError(at + lineOf(p) + ".number is missing (1..4)");
    pdo.number = unsigned(integer(p, "number", 0, 1, 4, at));
    if (!numbers.insert(pdo.number).second) {
      throw ConfigError(at + lineOf(p) + ": PDO number " + std::to_string(pdo.number) + " twice");
    }
    // Bits 29-31 (frame format, RTR, valid) are the master's to set; only the 11-bit id here.
    pdo.cob_id = uint32_t(integer(p, "cob_id", 0, 0, 0x7FF, at));
    if (pdo.cob_id != 0 && pdo.cob_id < 0x181) {
      throw ConfigError(at + ".cob_id 0x" + [&] {
        std::ostringstream h;
        h << std::hex << std::uppercase << pdo.cob_id;
        return h.str();
      }() + " is NMT, SYNC, EMCY or TIME's (a PDO uses 0x181..0x7FF, or 0: the pre-defined id)");
    }
    const int64_t type = integer(p, "transmission_type", 1, 0, 255, at);
    if (type > 240 && type < 254) {
      throw ConfigError(at + ".transmission_type " + std::to_string(type) +
                        " is reserved (use 0-240, 254 or 255)");
    }
    pdo.transmission_type = uint8_t(type);
    const YAML::Node mapping = p["mapping"];
    if (!mapping || !mapping.IsSequence() || mapping.size() == 0) {
      throw ConfigError(at + ".mapping must be a non-empty list of {index, sub, bits}");
    }
    if (mapping.size() > 8) {
      throw ConfigError(at + ".mapping" + lineOf(mapping) + " has " +
                        std::to_string(mapping.size()) + " entries (at most 8 fit in 64 bits)");
    }
    for (size_t k = 0; k < mapping.size(); ++k) {
      const std::string mat = at + ".mapping[" + std::to_string(k) + "]";
      checkKeys(mapping[k], mat, {"index", "sub", "bits"});
      canopen::PdoEntry e;
      if (!mapping[k]["index"]) throw ConfigError(mat + lineOf(mapping[k]) + ".index is missing");
      e.index = uint16_t(integer(mapping[k], "index", 0, 1, 0xFFFF, mat));
      e.sub = uint8_t(integer(mapping[k], "sub", 0, 0, 0xFF, mat));
      const int64_t bits = integer(mapping[k], "bits", 0, 0, 64, mat);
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

const std::vector<std::string> kDriveDefaultKeys = {"mode",
                                                    "position_unit",
                                                    "counts_per_rad",
                                                    "min_position_rad",
                                                    "max_position_rad",
                                                    "max_velocity_rad_s",
                                                    "quick_stop_option_code",
                                                    "rpdo",
                                                    "tpdo"};

}  // namespace

const DriveConfig* BusConfig::find(const std::string& drive_name) const {
  for (const auto& d : drives) {
    if (d.name == drive_name) return &d;
  }
  return nullptr;
}

BusConfig parseBusConfig(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw ConfigError(source + ": expected a mapping with 'bus' and 'drives'");
  checkKeys(root, source, {"bus", "drive_defaults", "drives"});
  BusConfig config;
  const YAML::Node bus = root["bus"];
  const std::string bw = source + ": bus";
  if (bus) {
    checkKeys(bus, bw,
              {"name", "bitrate", "sync_period_ms", "heartbeat_producer_ms",
               "heartbeat_timeout_factor", "master_node_id", "master_heartbeat_ms",
               "boot_timeout_ms", "sdo_timeout_ms", "state_timeout_ms"});
    config.name = text(bus, "name", config.name, bw);
    config.bitrate = unsigned(integer(bus, "bitrate", config.bitrate, 1, 1000000, bw));
    // SYNC period and heartbeat times: CiA 301's 16-bit millisecond fields.
    config.sync_period = millis(bus, "sync_period_ms", config.sync_period, 1, 65535, bw);
    config.heartbeat_producer =
        millis(bus, "heartbeat_producer_ms", config.heartbeat_producer, 1, 65535, bw);
    config.heartbeat_timeout_factor =
        real(bus, "heartbeat_timeout_factor", config.heartbeat_timeout_factor, 1.0, 1000.0, bw);
    config.master_node_id = uint8_t(integer(bus, "master_node_id", 127, 1, 127, bw));
    config.master_heartbeat =
        millis(bus, "master_heartbeat_ms", config.master_heartbeat, 0, 65535, bw);
    config.boot_timeout = millis(bus, "boot_timeout_ms", config.boot_timeout, 1, 600000, bw);
    config.sdo_timeout = millis(bus, "sdo_timeout_ms", config.sdo_timeout, 1, 600000, bw);
    config.state_timeout = millis(bus, "state_timeout_ms", config.state_timeout, 1, 600000, bw);
  }
  const double consumer_ms =
      double(config.master_heartbeat.count()) * config.heartbeat_timeout_factor;
  if (consumer_ms > 65535.0) {
    throw ConfigError(bw + ": master_heartbeat_ms x heartbeat_timeout_factor is " +
                      std::to_string(int64_t(consumer_ms)) +
                      " ms, more than the 65535 ms a drive's consumer time (0x1016) holds");
  }
  const YAML::Node defaults = root["drive_defaults"] ? root["drive_defaults"] : YAML::Node();
  if (root["drive_defaults"]) checkKeys(defaults, source + ": drive_defaults", kDriveDefaultKeys);
  const YAML::Node drives = root["drives"];
  if (!drives || !drives.IsSequence() || drives.size() == 0) {
    throw ConfigError(source + ": 'drives' must be a non-empty list");
  }
  if (drives.size() > 126) {
    throw ConfigError(source + ": 'drives' has " + std::to_string(drives.size()) +
                      " entries (a bus holds at most 126 besides the master)");
  }
  std::vector<std::string> drive_keys = {"name", "node_id"};
  drive_keys.insert(drive_keys.end(), kDriveDefaultKeys.begin(), kDriveDefaultKeys.end());
  std::set<int> ids;
  std::set<std::string> names;
  std::map<uint32_t, std::string> cob_ids;  // every PDO's effective COB-ID on this bus
  for (size_t i = 0; i < drives.size(); ++i) {
    const YAML::Node d = drives[i];
    const std::string at = source + ": drives[" + std::to_string(i) + "]";
    checkKeys(d, at, drive_keys);
    auto pick = [&](const std::string& key) { return d[key] ? d : defaults; };
    auto where = [&](const std::string& key) { return d[key] ? at : source + ": drive_defaults"; };
    DriveConfig drive;
    drive.name = text(d, "name", "", at);
    if (drive.name.empty()) throw ConfigError(at + ".name is missing");
    const int id = int(integer(d, "node_id", 0, 1, 127, at));
    if (id == 0) throw ConfigError(at + ".node_id is missing (1..127)");
    if (!ids.insert(id).second)
      throw ConfigError(at + ": node_id " + std::to_string(id) + " twice");
    if (id == config.master_node_id) {
      throw ConfigError(at + ": node_id " + std::to_string(id) +
                        " is the master's (bus.master_node_id)");
    }
    if (!names.insert(drive.name).second)
      throw ConfigError(at + ": name '" + drive.name + "' twice");
    drive.node_id = uint8_t(id);
    try {
      drive.mode =
          cia402::modeFromName(text(pick("mode"), "mode", "interpolated_position", where("mode")));
      const std::string unit =
          text(pick("position_unit"), "position_unit", "millidegree", where("position_unit"));
      const double counts_per_rad =
          real(pick("counts_per_rad"), "counts_per_rad", unit == "counts" ? 0.0 : 1.0, 1e-6, 1e9,
               where("counts_per_rad"));
      drive.units = cia402::UnitConversion::fromName(unit, counts_per_rad);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(at + ": " + e.what());
    }
    // Positions and speeds must fit the drive's 32-bit counts.
    const double limit_rad = 2147483647.0 / drive.units.counts_per_unit;
    drive.min_position_rad = real(pick("min_position_rad"), "min_position_rad", -M_PI, -limit_rad,
                                  limit_rad, where("min_position_rad"));
    drive.max_position_rad = real(pick("max_position_rad"), "max_position_rad", M_PI, -limit_rad,
                                  limit_rad, where("max_position_rad"));
    if (drive.min_position_rad >= drive.max_position_rad) {
      throw ConfigError(at + ": min_position_rad must be below max_position_rad");
    }
    drive.max_velocity_rad_s = real(pick("max_velocity_rad_s"), "max_velocity_rad_s", 1.0, 0.0,
                                    limit_rad, where("max_velocity_rad_s"));
    if (drive.max_velocity_rad_s <= 0) throw ConfigError(at + ".max_velocity_rad_s must be > 0");
    // CiA 402 0x605A: 0 disable, 1-4 stop on a ramp then disable, 5-8 stop and stay in Quick
    // stop active; the rest is reserved or manufacturer-specific.
    drive.quick_stop_option_code =
        int16_t(integer(pick("quick_stop_option_code"), "quick_stop_option_code", 6, 0, 8,
                        where("quick_stop_option_code")));
    drive.rpdos = parsePdos(pick("rpdo")["rpdo"], where("rpdo") + ".rpdo");
    drive.tpdos = parsePdos(pick("tpdo")["tpdo"], where("tpdo") + ".tpdo");
    auto claim = [&](const canopen::PdoConfig& pdo, bool rpdo) {
      const uint32_t cob = pdo.cob_id ? pdo.cob_id
                           : rpdo     ? canopen::defaultRpdoCobId(pdo.number, drive.node_id)
                                      : canopen::defaultTpdoCobId(pdo.number, drive.node_id);
      const std::string what =
          drive.name + " " + (rpdo ? "RPDO" : "TPDO") + std::to_string(pdo.number);
      const auto [other, fresh] = cob_ids.emplace(cob, what);
      if (!fresh) {
        std::ostringstream h;
        h << std::hex << std::uppercase << cob;
        throw ConfigError(at + ": " + what + " uses COB-ID 0x" + h.str() + ", as " + other->second +
                          " does");
      }
    };
    for (const auto& p : drive.rpdos) claim(p, true);
    for (const auto& p : drive.tpdos) claim(p, false);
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
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw ConfigError("bus configuration '" + path + "' does not exist");
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw ConfigError("bus configuration '" + path + "' is not a regular file");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxFileBytes) {
    throw ConfigError("bus configuration '" + path + "' has " + std::to_string(size) +
                      " bytes (at most " + std::to_string(kMaxFileBytes) + ")");
  }
  std::ifstream in(path);
  if (!in) throw ConfigError("bus configuration '" + path + "' cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  return parseBusConfig(text.str(), path);
}

}  // namespace shoring_can_driver
