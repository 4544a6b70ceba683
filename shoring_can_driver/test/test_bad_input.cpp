// Bad input never reaches the bus: the bus configuration loader checks every number, key and
// width before narrowing; the configured limits are checked against the URDF; set-points
// beyond the limits or not finite never go out in an RPDO, whatever the goal said.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

#include "shoring_can_driver/candump_log.h"
#include "shoring_can_driver/drive_chain.h"
#include "shoring_can_driver/joint_limits.h"
#include "shoring_can_driver/simulated_chain.h"
#include "shoring_can_driver/trajectory_executor.h"
#include "shoring_can_driver/virtual_bus.h"

using namespace shoring_can_driver;
using std::chrono::milliseconds;

namespace {

const std::string kConfigDir = std::string(PACKAGE_SOURCE_DIR) + "/config/";
const std::string kUrdfPath =
    std::string(PACKAGE_SOURCE_DIR) + "/../src/shoring_description/urdf/shoring_robot.urdf";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string configError(const std::string& yaml) {
  try {
    parseBusConfig(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

// The LWA4P configuration with one line replaced (the line must exist).
std::string lwa4pWith(const std::string& line, const std::string& replacement) {
  std::string text = readFile(kConfigDir + "lwa4p_bus.yaml");
  const size_t at = text.find(line);
  if (at == std::string::npos) throw std::logic_error("no line '" + line + "'");
  return text.replace(at, line.size(), replacement);
}

struct BadConfig {
  const char* what;
  std::string yaml;
  std::string fragment;  // the message must name the key or the fault
};

TEST(BusConfigBadInput, EveryNumberKeyAndWidthIsChecked) {
  const std::vector<BadConfig> cases = {
      {"NaN minimum position",
       lwa4pWith("min_position_rad: -2.95, max", "min_position_rad: .nan, max"),
       "drives[0].min_position_rad (line"},
      {"NaN velocity", lwa4pWith("max_velocity_rad_s: 1.26", "max_velocity_rad_s: .nan"),
       "drive_defaults.max_velocity_rad_s"},
      {"infinite velocity", lwa4pWith("max_velocity_rad_s: 1.26", "max_velocity_rad_s: .inf"),
       "max_velocity_rad_s"},
      {"negative velocity", lwa4pWith("max_velocity_rad_s: 1.26", "max_velocity_rad_s: -1"),
       "max_velocity_rad_s"},
      {"infinite maximum position", lwa4pWith("max_position_rad: 2.95}", "max_position_rad: .inf}"),
       "max_position_rad"},
      {"position beyond 32-bit counts",
       lwa4pWith("max_position_rad: 2.95}", "max_position_rad: 1.0e6}"), "max_position_rad"},
      {"NaN heartbeat factor",
       lwa4pWith("heartbeat_timeout_factor: 3 ", "heartbeat_timeout_factor: .nan "),
       "bus.heartbeat_timeout_factor"},
      {"heartbeat factor below 1",
       lwa4pWith("heartbeat_timeout_factor: 3 ", "heartbeat_timeout_factor: 0.5 "),
       "heartbeat_timeout_factor"},
      {"master node id 259 (would wrap to 3)",
       lwa4pWith("master_node_id: 127", "master_node_id: 259"), "master_node_id (line 11) is 259"},
      {"master node id equal to a drive's", lwa4pWith("master_node_id: 127", "master_node_id: 5"),
       "node_id 5 is the master's"},
      {"node id 131 (would wrap to 3)", lwa4pWith("node_id: 3,", "node_id: 131,"), "131"},
      {"node id not an integer", lwa4pWith("node_id: 3,", "node_id: 3.5,"), "not an integer"},
      {"PDO index 0x16040 (would wrap to 0x6040)",
       lwa4pWith("{index: 0x6040, sub: 0", "{index: 0x16040, sub: 0"), ".index (line"},
      {"sub-index 256", lwa4pWith("{index: 0x60C1, sub: 1", "{index: 0x60C1, sub: 256"), ".sub"},
      {"COB-ID beyond 11 bits",
       lwa4pWith("    - number: 2\n", "    - number: 2\n      cob_id: 0x800\n"), "cob_id"},
      {"COB-ID of SYNC", lwa4pWith("    - number: 2\n", "    - number: 2\n      cob_id: 0x80\n"),
       "cob_id 0x80"},
      {"COB-ID of another PDO",
       lwa4pWith("    - number: 2\n", "    - number: 2\n      cob_id: 0x184\n"), "0x184"},
      {"PDO number twice", lwa4pWith("    - number: 2\n", "    - number: 1\n"), "number 1 twice"},
      {"quick stop option code 9",
       lwa4pWith("quick_stop_option_code: 6 ", "quick_stop_option_code: 9 "),
       "quick_stop_option_code"},
      {"quick stop option code -1",
       lwa4pWith("quick_stop_option_code: 6 ", "quick_stop_option_code: -1 "), "0..8"},
      {"quick stop option code 65542 (would wrap to 6)",
       lwa4pWith("quick_stop_option_code: 6 ", "quick_stop_option_code: 65542 "), "65542"},
      {"typo in a key", lwa4pWith("sync_period_ms: 50", "sync_periode_ms: 50"),
       "unknown key 'sync_periode_ms' (line 8"},
      {"unknown drive key", lwa4pWith("node_id: 3,", "node_id: 3, offset: 1,"),
       "unknown key 'offset'"},
      {"unknown top-level key", "extra: 1\n" + readFile(kConfigDir + "lwa4p_bus.yaml"),
       "unknown key 'extra' (line 1"},
      {"duplicate key", lwa4pWith("sync_period_ms: 50", "sync_period_ms: 50\n  sync_period_ms: 20"),
       "key 'sync_period_ms' twice (lines 8 and 9)"},
      {"non-scalar key", lwa4pWith("sync_period_ms: 50", "[a, b]: 50"), "plain name"},
      {"bitrate that is a list", lwa4pWith("bitrate: 500000", "bitrate: [1, 2]"), "bus.bitrate"},
      {"sync period beyond 16 bits", lwa4pWith("sync_period_ms: 50", "sync_period_ms: 70000"),
       "sync_period_ms"},
      {"negative SDO timeout", lwa4pWith("sdo_timeout_ms: 200", "sdo_timeout_ms: -5"),
       "sdo_timeout_ms"},
      {"huge integer", lwa4pWith("boot_timeout_ms: 2000", "boot_timeout_ms: 99999999999999999999"),
       "boot_timeout_ms"},
      {"master heartbeat x factor beyond 0x1016",
       lwa4pWith("master_heartbeat_ms: 100", "master_heartbeat_ms: 60000"), "0x1016"},
      {"drives a mapping", "drives: {a: 1}\n", "'drives' must be a non-empty list"},
      {"not a mapping", "[1, 2]\n", "expected a mapping"},
      {"not YAML", "bus: [\n", "not valid YAML"},
      {"deep nesting", "bus: " + std::string(5000, '[') + std::string(5000, ']') + "\n",
       "test.yaml"},
  };
  for (const auto& c : cases) {
    const std::string message = configError(c.yaml);
    EXPECT_NE(message.find(c.fragment), std::string::npos)
        << c.what << ": expected '" << c.fragment << "' in: " << message;
  }
  // The files shipped still load.
  EXPECT_NO_THROW(loadBusConfig(kConfigDir + "lwa4p_bus.yaml"));
  EXPECT_NO_THROW(loadBusConfig(kConfigDir + "forbot_bus.yaml"));
}

TEST(BusConfigBadInput, FilesThatAreNotFiles) {
  auto loadError = [](const std::string& path) {
    try {
      loadBusConfig(path);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(loadError(kConfigDir).find("is not a regular file"), std::string::npos);
  EXPECT_NE(loadError("/nonexistent/bus.yaml").find("does not exist"), std::string::npos);
  char path[] = "/tmp/bus_config_XXXXXX";
  const int fd = mkstemp(path);
  ASSERT_GE(fd, 0);
  close(fd);
  {
    std::ofstream out(path);
    out << "drives: [" << std::string(2 << 20, ' ') << "]\n";
  }
  EXPECT_NE(loadError(path).find("bytes (at most"), std::string::npos) << loadError(path);
  {
    std::ofstream out(path, std::ios::trunc);
    out << "bus: {name: \xff\xfe}\ndrives: []\n";  // not UTF-8
  }
  EXPECT_NE(loadError(path).find(path), std::string::npos);
  std::remove(path);
}

TEST(JointLimitsAgainstUrdf, ShippedConfigurationsAgreeWithTheUrdf) {
  const std::string urdf = readFile(kUrdfPath);
  ASSERT_FALSE(urdf.empty()) << kUrdfPath;
  const BusConfig arm = loadBusConfig(kConfigDir + "lwa4p_bus.yaml");
  EXPECT_NO_THROW(checkLimitsAgainstUrdf(arm, sameNameJoints(arm), urdf, "shoring_robot.urdf"));
  const BusConfig base = loadBusConfig(kConfigDir + "forbot_bus.yaml");
  EXPECT_NO_THROW(checkLimitsAgainstUrdf(
      base,
      {{"left_wheels",
        {"wheel_front_left_joint", "wheel_middle_left_joint", "wheel_rear_left_joint"}},
       {"right_wheels",
        {"wheel_front_right_joint", "wheel_middle_right_joint", "wheel_rear_right_joint"}}},
      urdf, "shoring_robot.urdf"));
}

TEST(JointLimitsAgainstUrdf, WiderLimitsAreRefused) {
  const std::string urdf = readFile(kUrdfPath);
  auto refusal = [&](const std::string& yaml, const DriveJoints* joints = nullptr) {
    try {
      const BusConfig config = parseBusConfig(yaml, "bus.yaml");
      checkLimitsAgainstUrdf(config, joints ? *joints : sameNameJoints(config), urdf, "the URDF");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal(lwa4pWith("min_position_rad: -2.69, max_position_rad: 2.69",
                              "min_position_rad: -2.95, max_position_rad: 2.69"))
                .find("drive arm_3_joint (joint arm_3_joint): position limits [-2.95, 2.69] are "
                      "wider than the URDF's [-2.69, 2.69]"),
            std::string::npos);
  EXPECT_NE(refusal(lwa4pWith("max_velocity_rad_s: 1.26", "max_velocity_rad_s: 12.5"))
                .find("max_velocity_rad_s 12.5 is above the URDF's 1.26"),
            std::string::npos);
  EXPECT_NE(refusal(lwa4pWith("name: arm_6_joint", "name: arm_7_joint")).find("has no such joint"),
            std::string::npos);
  const DriveJoints fixed = {{"arm_1_joint", {"gripper_tcp_joint"}}};
  const std::string text = refusal(readFile(kConfigDir + "lwa4p_bus.yaml"), &fixed);
  EXPECT_TRUE(text.find("fixed") != std::string::npos ||
              text.find("no such joint") != std::string::npos)
      << text;
  EXPECT_NE(refusal(readFile(kConfigDir + "lwa4p_bus.yaml")).find("accepted"), std::string::npos);
  try {
    checkLimitsAgainstUrdf(loadBusConfig(kConfigDir + "lwa4p_bus.yaml"), {}, "<robot", "x.urdf");
    ADD_FAILURE() << "a broken URDF was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("x.urdf: not a valid URDF"), std::string::npos);
  }
}

// Six simulated joints at a fast SYNC; every RPDO1 of the chain is recorded.
class SetpointLimits : public ::testing::Test {
 protected:
  SetpointLimits()
      : config_(fastConfig()),
        bus_(std::make_shared<VirtualBus>("setpoint_limits")),
        sims_(bus_, config_),
        transport_(bus_),
        master_(transport_),
        chain_(master_, config_) {
    listener_ = bus_->addListener([this](const CanFrame& f) {
      std::lock_guard<std::mutex> lock(mutex_);
      frames_.push_back(f);
    });
    sims_.powerOn();
    master_.start();
  }
  ~SetpointLimits() override {
    master_.stop();
    bus_->removeListener(listener_);
  }
  static BusConfig fastConfig() {
    BusConfig config = loadBusConfig(kConfigDir + "lwa4p_bus.yaml");
    config.sync_period = milliseconds(10);
    config.heartbeat_producer = milliseconds(20);
    config.master_heartbeat = milliseconds(20);
    config.heartbeat_timeout_factor = 25.0;  // a loaded machine must not lose a heartbeat
    return config;
  }
  // Waits until `syncs` more SYNCs have gone out.
  void waitSyncs(uint64_t syncs) {
    const uint64_t until = master_.stats().syncs_sent + syncs;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (master_.stats().syncs_sent < until && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(milliseconds(2));
    }
    ASSERT_GE(master_.stats().syncs_sent, until) << "the SYNC producer stalled";
  }
  // Every interpolated-position set-point sent (node, counts) and the worst per-SYNC step.
  struct Sent {
    size_t count = 0;
    int64_t beyond = 0;  // set-points outside the node's limits
    double fastest_rad_s = 0.0;
  };
  Sent sent() {
    std::lock_guard<std::mutex> lock(mutex_);
    Sent out;
    std::map<int, int32_t> last;
    const double period_s = std::chrono::duration<double>(config_.sync_period).count();
    for (const auto& f : frames_) {
      if (f.id < 0x201 || f.id > 0x27F || f.dlc != 6) continue;
      const int node = int(f.id - 0x200);
      const DriveConfig* d = nullptr;
      for (const auto& c : config_.drives) {
        if (c.node_id == node) d = &c;
      }
      if (!d) continue;
      const uint16_t cw = uint16_t(canopen::readLe(f.data.data(), 2));
      const int32_t counts = int32_t(canopen::readLe(f.data.data() + 2, 4));
      if ((cw & 0x0F) != 0x0F) {  // not enabled: the set-point is the actual position
        last.erase(node);
        continue;
      }
      out.count++;
      const double rad = d->units.toSi(counts);
      if (rad < d->min_position_rad - 1e-4 || rad > d->max_position_rad + 1e-4) out.beyond++;
      const auto it = last.find(node);
      if (it != last.end()) {
        // Set-points are one SYNC apart; 3 SYNCs is the most the clamp lets one step cover.
        out.fastest_rad_s = std::max(
            out.fastest_rad_s, std::fabs(d->units.toSi(counts - it->second)) / (3 * period_s));
      }
      last[node] = counts;
    }
    return out;
  }

  BusConfig config_;
  std::shared_ptr<VirtualBus> bus_;
  SimulatedChain sims_;
  VirtualTransport transport_;
  CanopenMaster master_;
  DriveChain chain_;
  int listener_ = -1;
  std::mutex mutex_;
  std::vector<CanFrame> frames_;
};

TEST_F(SetpointLimits, NothingBeyondTheLimitsReachesTheBus) {
  ASSERT_NO_THROW(chain_.init());
  // A set-point source that says anything: far beyond the limits, jumps, NaN and infinities.
  const std::vector<double> said = {100.0, -100.0, kNaN, kInf, -kInf, 1e300, -1e300, 2.9, -2.9};
  std::mutex m;
  size_t step = 0;
  chain_.setSetpointSource([&](std::chrono::steady_clock::time_point, std::vector<double>& t) {
    std::lock_guard<std::mutex> lock(m);
    for (auto& v : t) v = said[(step / 5) % said.size()];  // each value for 5 SYNCs
    step++;
    return true;
  });
  waitSyncs(5 * said.size() * 2);
  chain_.setSetpointSource({});
  const Sent s = sent();
  EXPECT_GT(s.count, 6u * 5 * said.size()) << "set-points were streamed";
  EXPECT_EQ(s.beyond, 0) << "a set-point beyond the limits went on the bus";
  for (size_t i = 0; i < config_.drives.size(); ++i) {
    EXPECT_LE(s.fastest_rad_s, 1.25 * config_.drives[i].max_velocity_rad_s + 1e-3);
    EXPECT_GT(chain_.drive(i).refusedSetpoints(), 0u) << "the NaN and infinities were refused";
    const double q = sims_.at(i).position() / config_.drives[i].units.counts_per_unit;
    EXPECT_GE(q, config_.drives[i].min_position_rad - 1e-3);
    EXPECT_LE(q, config_.drives[i].max_position_rad + 1e-3);
  }
  EXPECT_EQ(chain_.state(), ChainState::kReady);
}

TEST_F(SetpointLimits, GoalsBeyondTheLimitsOrNotFiniteAreRejected) {
  ASSERT_NO_THROW(chain_.init());
  TrajectoryExecutor executor(chain_);
  std::vector<std::string> names;
  for (const auto& d : config_.drives) names.push_back(d.name);
  auto reject = [&](std::vector<double> q, std::vector<double> v, double t_s) {
    TrajectoryGoal goal;
    goal.joint_names = names;
    goal.points.push_back({q, v, t_s});
    TrajectoryError error = TrajectoryError::kSuccessful;
    std::string message;
    const uint64_t id = executor.start(goal, &error, &message);
    return id == 0 ? message : std::string("accepted");
  };
  EXPECT_NE(reject({-4.0, 0, 0, 0, 0, 0}, {}, 10.0).find("outside its limits"), std::string::npos);
  EXPECT_NE(reject({kNaN, 0, 0, 0, 0, 0}, {}, 10.0).find("outside its limits"), std::string::npos);
  EXPECT_NE(reject({kInf, 0, 0, 0, 0, 0}, {}, 10.0).find("outside its limits"), std::string::npos);
  EXPECT_NE(reject({0.1, 0, 0, 0, 0, 0}, {kNaN, 0, 0, 0, 0, 0}, 10.0).find("velocity"),
            std::string::npos);
  EXPECT_NE(reject({0.1, 0, 0, 0, 0, 0}, {12.5, 0, 0, 0, 0, 0}, 10.0).find("exceeds its limit"),
            std::string::npos);
  EXPECT_NE(reject({2.9, 0, 0, 0, 0, 0}, {}, 0.1).find("needs"), std::string::npos);
  EXPECT_NE(reject({0.1, 0, 0, 0, 0, 0}, {}, kNaN).find("time_from_start"), std::string::npos);
  TrajectoryGoal goal;
  goal.joint_names = names;
  goal.points.push_back({{0.1, 0, 0, 0, 0, 0}, {}, 1.0});
  goal.goal_tolerance_rad["arm_1_joint"] = kNaN;
  TrajectoryError error;
  std::string message;
  EXPECT_EQ(executor.start(goal, &error, &message), 0u);
  EXPECT_NE(message.find("goal tolerance of 'arm_1_joint' is not finite"), std::string::npos)
      << message;
  goal.goal_tolerance_rad.clear();
  goal.goal_time_tolerance_s = kInf;
  EXPECT_EQ(executor.start(goal, &error, &message), 0u);
  EXPECT_NE(message.find("goal_time_tolerance"), std::string::npos) << message;
  waitSyncs(10);
  EXPECT_EQ(sent().beyond, 0);
}

}  // namespace

namespace {

std::string replayError(const std::string& log_text, double speed = 1.0) {
  char path[] = "/tmp/candump_XXXXXX";
  const int fd = mkstemp(path);
  if (fd < 0) return "no temporary file";
  close(fd);
  std::ofstream(path) << log_text;
  std::string message = "accepted";
  try {
    ReplayTransport replay(path, speed);
  } catch (const CanError& e) {
    message = e.what();
  }
  std::remove(path);
  return message;
}

TEST(CandumpReplayBadInput, EmptyLogsBadStampsAndDirectoriesAreRefused) {
  EXPECT_NE(replayError("").find("holds no frames"), std::string::npos);
  EXPECT_NE(replayError("# only a comment\n\n").find("holds no frames"), std::string::npos);
  EXPECT_NE(replayError("(nan) can0 123#00\n").find(":1: time stamp 'nan' is not a finite"),
            std::string::npos);
  EXPECT_NE(replayError("(1.0) can0 123#00\n(inf) can0 123#00\n").find(":2: time stamp 'inf'"),
            std::string::npos);
  EXPECT_NE(replayError("(-5.0) can0 123#00\n").find("time stamp '-5.0'"), std::string::npos);
  EXPECT_NE(replayError("(1e300) can0 123#00\n").find("time stamp '1e300'"), std::string::npos);
  EXPECT_NE(replayError("(1.0x) can0 123#00\n").find("bad time stamp"), std::string::npos);
  EXPECT_NE(replayError("(1.0) can0 123456789012345678#00\n").find("longer than 32 bits"),
            std::string::npos);
  EXPECT_NE(replayError("(1.0) can0 123#" + std::string(1000, '0') + "\n").find("characters"),
            std::string::npos);
  EXPECT_NE(replayError("(1.0) can0 123#00\n", kNaN).find("speed"), std::string::npos);
  EXPECT_NE(replayError("(1.0) can0 123#00\n", -1.0).find("speed"), std::string::npos);
  EXPECT_NE(replayError("(1.0) can0 123#00\n", 1e-300).find("speed"), std::string::npos);
  EXPECT_EQ(replayError("(1.0) can0 123#00\n", 0.0), "accepted");
  try {
    ReplayTransport replay(kConfigDir, 1.0);
    ADD_FAILURE() << "a directory was replayed";
  } catch (const CanError& e) {
    EXPECT_NE(std::string(e.what()).find("is not a regular file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(makeTransport("replay:" + kConfigDir, "", 1.0), CanError);
  EXPECT_THROW(ReplayTransport({{kNaN, "can0", CanFrame(0x80, {})}}, 1.0, "memory"), CanError);
}

}  // namespace
