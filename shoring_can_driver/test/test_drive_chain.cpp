// The arm's drive chain and trajectory executor against six simulated PowerBall joints on the
// virtual bus: configuration, boot, enabling, trajectories, faults, recovery, replay.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <mutex>
#include <thread>

#include "shoring_can_driver/candump_log.h"
#include "shoring_can_driver/drive_chain.h"
#include "shoring_can_driver/simulated_chain.h"
#include "shoring_can_driver/trajectory_executor.h"
#include "shoring_can_driver/virtual_bus.h"

using namespace shoring_can_driver;
using cia402::State;
using std::chrono::milliseconds;
using Phase = TrajectoryStatus::Phase;

namespace {

const std::string kConfigPath = std::string(PACKAGE_SOURCE_DIR) + "/config/lwa4p_bus.yaml";

template <typename Pred>
bool waitFor(Pred pred, milliseconds timeout = milliseconds(3000)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(milliseconds(2));
  }
  return pred();
}

BusConfig fastConfig() {
  BusConfig config = loadBusConfig(kConfigPath);
  config.sync_period = milliseconds(10);  // 5x the robot's rate keeps the tests short
  config.heartbeat_producer = milliseconds(20);
  config.master_heartbeat = milliseconds(20);
  // 500 ms before a heartbeat counts as lost: on a loaded machine a 60 ms window (3 x 20 ms),
  // and at times even 200 ms, expired between two scheduler slices and a lost heartbeat
  // outran the fault under test.
  config.heartbeat_timeout_factor = 25.0;
  return config;
}

std::string configError(const std::string& yaml) {
  try {
    parseBusConfig(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

const char* kMinimalDrive = R"(
drive_defaults:
  rpdo: [{number: 1, mapping: [{index: 0x6040, sub: 0, bits: 16}, {index: 0x60C1, sub: 1, bits: 32}]}]
  tpdo: [{number: 1, mapping: [{index: 0x6041, sub: 0, bits: 16}, {index: 0x6064, sub: 0, bits: 32}]}]
)";

class ArmTest : public ::testing::Test {
 protected:
  explicit ArmTest(const std::string& bus_name = "arm_test", BusConfig config = fastConfig())
      : config_(std::move(config)),
        bus_(std::make_shared<VirtualBus>(bus_name)),
        sims_(bus_, config_),
        transport_(bus_),
        master_(transport_),
        chain_(master_, config_),
        executor_(chain_) {
    sims_.powerOn();
    master_.start();
  }
  ~ArmTest() override { master_.stop(); }

  TrajectoryGoal goalTo(const std::vector<double>& q, double t_s) {
    TrajectoryGoal goal;
    for (const auto& d : config_.drives) goal.joint_names.push_back(d.name);
    goal.points.push_back({q, {}, t_s});
    return goal;
  }
  Phase waitDone(milliseconds timeout = milliseconds(5000)) {
    waitFor([&] { return executor_.status().phase != Phase::kActive; }, timeout);
    return executor_.status().phase;
  }

  BusConfig config_;
  std::shared_ptr<VirtualBus> bus_;
  SimulatedChain sims_;
  VirtualTransport transport_;
  CanopenMaster master_;
  DriveChain chain_;
  TrajectoryExecutor executor_;
};

// Frames on the bus in the order they were sent, seen by a listener of its own. The frames live
// in shared state that the listener holds: the bus may still call a listener it copied just
// before removeListener() (the master keeps sending until the fixture stops it).
class FrameLog {
 public:
  explicit FrameLog(std::shared_ptr<VirtualBus> bus)
      : bus_(std::move(bus)), state_(std::make_shared<State>()) {
    id_ = bus_->addListener([state = state_](const CanFrame& f) {
      std::lock_guard<std::mutex> lock(state->mutex);
      state->frames.push_back(f);
    });
  }
  ~FrameLog() { bus_->removeListener(id_); }
  std::vector<CanFrame> frames() const {
    std::lock_guard<std::mutex> lock(state_->mutex);
    return state_->frames;
  }

 private:
  struct State {
    std::mutex mutex;
    std::vector<CanFrame> frames;
  };
  std::shared_ptr<VirtualBus> bus_;
  std::shared_ptr<State> state_;
  int id_;
};

// SYNCs sent between frame `from` and the first RPDO1 to `node` with the Quick stop command
// (controlword xxxx x01x, CiA 402), or -1 when none was sent.
int syncsBeforeQuickStop(const std::vector<CanFrame>& frames, size_t from, uint8_t node) {
  int syncs = 0;
  for (size_t i = from; i < frames.size(); ++i) {
    const CanFrame& f = frames[i];
    if (f.id == canopen::kSyncCobId) syncs++;
    if (f.id == canopen::kRpdoBase[0] + node && f.dlc >= 2 && (f.data[0] & 0x87) == 0x02) {
      return syncs;
    }
  }
  return -1;
}

size_t indexOf(const std::vector<CanFrame>& frames, const CanFrame& wanted) {
  for (size_t i = 0; i < frames.size(); ++i) {
    if (frames[i] == wanted) return i;
  }
  return frames.size();
}

// Heartbeats that count as lost only after 20 s: a fault within the test's waits comes from
// what the heartbeats say (boot-up, NMT state), not from their absence.
BusConfig patientHeartbeatConfig() {
  BusConfig config = fastConfig();
  config.heartbeat_timeout_factor = 1000.0;
  return config;
}

class PatientArmTest : public ArmTest {
 protected:
  PatientArmTest() : ArmTest("arm_patient_test", patientHeartbeatConfig()) {}
};

}  // namespace

TEST_F(PatientArmTest, DriveThatRebootsMidTrajectoryStopsTheChainAndAbortsNamingIt) {
  chain_.init();
  FrameLog log(bus_);
  TrajectoryError error;
  std::string message;
  ASSERT_NE(executor_.start(goalTo({0.5, 0.5, 0.5, 0.5, 0.5, 0.5}, 1.0), &error, &message), 0u);
  std::this_thread::sleep_for(milliseconds(300));
  sims_.find("arm_4_joint")->reboot();  // node 6
  ASSERT_EQ(waitDone(), Phase::kAborted);
  const TrajectoryStatus status = executor_.status();
  EXPECT_EQ(status.error, TrajectoryError::kPathToleranceViolated);
  EXPECT_TRUE(status.hardware_fault);
  EXPECT_NE(status.message.find("hardware fault: arm_4_joint (node 6)"), std::string::npos)
      << status.message;
  EXPECT_NE(status.message.find("boot-up"), std::string::npos) << status.message;
  EXPECT_EQ(chain_.state(), ChainState::kFault);
  EXPECT_NE(chain_.faultCause().find("rebooted"), std::string::npos) << chain_.faultCause();
  // Within one SYNC of the boot-up message (the robot's SYNC is half its heartbeat period),
  // the master commands Quick stop to the other drives: counted in frames, not in time.
  ASSERT_TRUE(waitFor([&] {
    const auto frames = log.frames();
    return syncsBeforeQuickStop(frames, indexOf(frames, CanFrame(0x706, {0x00})), 3) >= 0;
  }));
  const auto frames = log.frames();
  const size_t boot = indexOf(frames, CanFrame(0x706, {0x00}));
  ASSERT_LT(boot, frames.size()) << "no boot-up message of node 6 on the bus";
  for (uint8_t node : {3, 4, 5, 7, 8}) {
    const int syncs = syncsBeforeQuickStop(frames, boot, node);
    EXPECT_GE(syncs, 0) << "node " << int(node);
    EXPECT_LE(syncs, 1) << "node " << int(node);
  }
  ASSERT_TRUE(waitFor([&] {
    for (size_t i = 0; i < 6; ++i) {
      if (i != 3 && sims_.at(i).state() != State::kQuickStopActive) return false;
    }
    return true;
  }));
  // The master no longer shows the rebooted drive's last statusword.
  for (const JointReading& r : chain_.readings()) {
    if (r.name != "arm_4_joint") continue;
    EXPECT_EQ(r.nmt, canopen::NmtState::kPreOperational);
    EXPECT_NE(r.state, State::kOperationEnabled);
  }
  ASSERT_NO_THROW(chain_.recover());
  EXPECT_EQ(chain_.state(), ChainState::kReady);
  EXPECT_EQ(sims_.find("arm_4_joint")->state(), State::kOperationEnabled);
  ASSERT_NE(executor_.start(goalTo({0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, 0.5), &error, &message), 0u)
      << message;
  EXPECT_EQ(waitDone(), Phase::kSucceeded) << executor_.status().message;
}

TEST_F(PatientArmTest, DriveThatDropsToPreOperationalStopsTheChainNamingIt) {
  chain_.init();
  FrameLog log(bus_);
  TrajectoryError error;
  std::string message;
  ASSERT_NE(executor_.start(goalTo({-0.5, 0.5, -0.5, 0.5, -0.5, 0.5}, 1.0), &error, &message), 0u);
  std::this_thread::sleep_for(milliseconds(300));
  sims_.find("arm_2_joint")->enterPreOperational();  // node 4
  ASSERT_EQ(waitDone(), Phase::kAborted);
  const TrajectoryStatus status = executor_.status();
  EXPECT_TRUE(status.hardware_fault);
  EXPECT_NE(status.message.find("arm_2_joint (node 4): left Operational"), std::string::npos)
      << status.message;
  EXPECT_NE(status.message.find("pre-operational"), std::string::npos) << status.message;
  // Within one SYNC of the first heartbeat that says pre-operational.
  ASSERT_TRUE(waitFor([&] {
    const auto frames = log.frames();
    return syncsBeforeQuickStop(frames, indexOf(frames, CanFrame(0x704, {0x7F})), 3) >= 0;
  }));
  const auto frames = log.frames();
  const size_t beat = indexOf(frames, CanFrame(0x704, {0x7F}));
  ASSERT_LT(beat, frames.size());
  EXPECT_LE(syncsBeforeQuickStop(frames, beat, 3), 1);
  ASSERT_NO_THROW(chain_.recover());
  EXPECT_EQ(chain_.state(), ChainState::kReady);
}

TEST_F(ArmTest, EnablingSendsTheCia402CommandSequenceOneCommandPerSync) {
  // Golden frames of node 3's RPDO1 (controlword, 0x60C1/1 set-point in milli-degrees) while
  // the chain enables: Shutdown (0x0006, transition 2), Switch on (0x0007, 3), Enable
  // operation (0x000F, 4), then enable operation with "enable ip mode" (bit 4: 0x001F), each
  // holding the actual position (0) as set-point. CiA 402 table 1 and 6.3.
  FrameLog log(bus_);
  chain_.init();  // returns once every drive reports Operation enabled
  // "Enable ip mode" follows at the next SYNC, once the drive is enabled.
  ASSERT_TRUE(waitFor([&] {
    for (const CanFrame& f : log.frames()) {
      if (f.id == 0x203 && f.data[0] == 0x1F) return true;
    }
    return false;
  }));
  std::vector<std::string> sequence;
  for (const CanFrame& f : log.frames()) {
    if (f.id != 0x203) continue;
    const std::string text = toString(f);
    if (sequence.empty() || sequence.back() != text) sequence.push_back(text);
  }
  if (!sequence.empty() && sequence.front() == "203#000000000000") {
    sequence.erase(sequence.begin());  // no command yet, before the first statusword
  }
  EXPECT_EQ(sequence, (std::vector<std::string>{"203#060000000000", "203#070000000000",
                                                "203#0F0000000000", "203#1F0000000000"}));
}

TEST_F(ArmTest, ShutdownsStoppedHeartbeatsAreNoFault) {
  chain_.init();
  chain_.shutdown();
  // The drives keep beating, now "stopped" (0x04): not a drive leaving Operational.
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_EQ(chain_.state(), ChainState::kShutdown);
  EXPECT_EQ(chain_.faultCause(), "");
  EXPECT_EQ(master_.nmtState(3), canopen::NmtState::kStopped);
}

TEST(BusConfig, TheLwa4pBusIsSixJointsOnNodes3To8) {
  const BusConfig c = loadBusConfig(kConfigPath);
  EXPECT_EQ(c.bitrate, 500000u);
  EXPECT_EQ(c.sync_period, milliseconds(50));
  EXPECT_EQ(c.heartbeat_producer, milliseconds(100));
  ASSERT_EQ(c.drives.size(), 6u);
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(c.drives[i].node_id, 3 + i);
    EXPECT_EQ(c.drives[i].name, "arm_" + std::to_string(i + 1) + "_joint");
    EXPECT_EQ(c.drives[i].mode, cia402::Mode::kInterpolatedPosition);
    EXPECT_NEAR(c.drives[i].units.toSi(90000), M_PI / 2, 1e-12) << "milli-degrees";
    ASSERT_EQ(c.drives[i].rpdos.size(), 1u);
    EXPECT_EQ(c.drives[i].rpdos[0].mapping[1].encode(), 0x60C10120u);
    ASSERT_EQ(c.drives[i].tpdos.size(), 2u);
    EXPECT_EQ(c.drives[i].tpdos[0].mapping[1].encode(), 0x60640020u);
  }
}

TEST(BusConfig, BadConfigurationsNameTheField) {
  EXPECT_NE(configError("bus: [").find("not valid YAML"), std::string::npos);
  EXPECT_NE(configError("bus: {}\n").find("'drives' must be a non-empty list"), std::string::npos);
  const std::string base = kMinimalDrive;
  EXPECT_EQ(configError(base + "drives: [{name: a, node_id: 3}]"), "accepted");
  EXPECT_NE(configError(base + "drives: [{name: a, node_id: 3}, {name: b, node_id: 3}]")
                .find("node_id 3 twice"),
            std::string::npos);
  EXPECT_NE(configError(base + "drives: [{name: a, node_id: 200}]").find("not 1..127"),
            std::string::npos);
  EXPECT_NE(configError(base + "drives: [{name: a, node_id: 3, mode: torque}]").find("torque"),
            std::string::npos);
  EXPECT_NE(configError(base + "drives: [{name: a, node_id: 3, mode: profile_velocity}]")
                .find("set-point"),
            std::string::npos);
  EXPECT_NE(configError("drives: [{name: a, node_id: 3}]").find("controlword"), std::string::npos);
  EXPECT_NE(configError(base + "bus: {sync_period_ms: 0}\ndrives: [{name: a, node_id: 3}]")
                .find("sync_period_ms"),
            std::string::npos);
  EXPECT_NE(configError(base + "drives: [{name: a, node_id: 3, tpdo: [{number: 1, "
                               "transmission_type: 250, mapping: [{index: 0x6041, bits: 16}]}]}]")
                .find("reserved"),
            std::string::npos);
  EXPECT_NE(configError(base + "drives: [{name: a, node_id: three}]").find("node_id"),
            std::string::npos);
  EXPECT_NE(configError(base + "drives: [{name: a, node_id: 3, tpdo: [{number: 1, cob_id: "
                               "0x40000183, mapping: [{index: 0x6041, bits: 16}]}]}]")
                .find("cob_id"),
            std::string::npos);
  EXPECT_THROW(loadBusConfig("/nonexistent.yaml"), ConfigError);
}

TEST_F(ArmTest, InitBootsConfiguresAndEnablesEveryJoint) {
  ASSERT_NO_THROW(chain_.init());
  EXPECT_EQ(chain_.state(), ChainState::kReady);
  for (size_t i = 0; i < sims_.size(); ++i) {
    EXPECT_EQ(sims_.at(i).state(), State::kOperationEnabled);
    EXPECT_EQ(sims_.at(i).nmtState(), canopen::NmtState::kOperational);
    EXPECT_EQ(sims_.at(i).mode(), cia402::Mode::kInterpolatedPosition);
    // Transitions of the boot: power-up 0, 1; NMT reset 0, 1; then 2, 3, 4 one per SYNC.
    EXPECT_EQ(sims_.at(i).transitionsTaken(), (std::vector<int>{0, 1, 0, 1, 2, 3, 4}));
  }
  // The mapping was written over SDO.
  EXPECT_EQ(master_.uploadUnsigned(5, 0x1600, 2), 0x60C10120u);
  EXPECT_EQ(master_.uploadUnsigned(5, 0x1A01, 1), 0x606C0020u);
  EXPECT_EQ(master_.uploadUnsigned(8, 0x1017, 0), 20u);
  EXPECT_EQ(master_.uploadUnsigned(8, 0x60C2, 1), 10u);
  for (const auto& r : chain_.readings()) {
    EXPECT_TRUE(r.heartbeat_alive) << r.name;
    EXPECT_TRUE(r.has_feedback) << r.name;
  }
}

TEST_F(ArmTest, InitNamesTheNodeThatDoesNotBoot) {
  sims_.find("arm_4_joint")->setSilent(true);
  try {
    chain_.init();
    FAIL() << "init succeeded without node 6";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("arm_4_joint (node 6): no boot-up"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(chain_.state(), ChainState::kFault);
}

TEST_F(ArmTest, FollowsATrajectoryThroughTheInterpolatedPositionSetPoints) {
  chain_.init();
  const std::vector<double> goal_q = {0.3, -0.2, 0.25, 0.1, -0.15, 0.2};
  TrajectoryGoal goal = goalTo(goal_q, 0.6);
  goal.points.insert(goal.points.begin(),
                     TrajectoryPoint{{0.15, -0.1, 0.12, 0.05, -0.07, 0.1}, {}, 0.3});
  TrajectoryError error;
  std::string message;
  ASSERT_NE(executor_.start(goal, &error, &message), 0u) << message;
  // Half way the joints are between start and goal, near the first point.
  std::this_thread::sleep_for(milliseconds(300));
  const double mid = sims_.find("arm_1_joint")->position() / (180000.0 / M_PI);
  EXPECT_GT(mid, 0.03);
  EXPECT_LT(mid, 0.28);
  ASSERT_EQ(waitDone(), Phase::kSucceeded) << executor_.status().message;
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(chain_.drive(i).positionRad(), goal_q[i], 0.01) << i;
    EXPECT_NEAR(sims_.at(i).position(), goal_q[i] * 180000.0 / M_PI, 600) << i;
  }
}

TEST_F(ArmTest, JointFaultMidTrajectoryAbortsWithTheCauseAndQuickStopsTheOthers) {
  chain_.init();
  TrajectoryError error;
  std::string message;
  ASSERT_NE(executor_.start(goalTo({0.5, 0.5, 0.5, 0.5, 0.5, 0.5}, 1.0), &error, &message), 0u);
  std::this_thread::sleep_for(milliseconds(300));
  sims_.find("arm_3_joint")->injectFault(0x8611);
  ASSERT_EQ(waitDone(), Phase::kAborted);
  const TrajectoryStatus status = executor_.status();
  EXPECT_EQ(status.error, TrajectoryError::kPathToleranceViolated);
  EXPECT_TRUE(status.hardware_fault);
  EXPECT_EQ(status.message.rfind(kHardwareFaultPrefix, 0), 0u) << status.message;
  EXPECT_NE(status.message.find("arm_3_joint"), std::string::npos) << status.message;
  EXPECT_NE(status.message.find("0x8611"), std::string::npos) << status.message;
  EXPECT_NE(status.message.find("following error"), std::string::npos) << status.message;
  EXPECT_EQ(chain_.state(), ChainState::kFault);
  ASSERT_TRUE(waitFor([&] {
    for (size_t i = 0; i < 6; ++i) {
      if (i != 2 && sims_.at(i).state() != State::kQuickStopActive) return false;
    }
    return sims_.at(2).state() == State::kFault;
  }));
  const int32_t stopped_at = sims_.find("arm_1_joint")->position();
  std::this_thread::sleep_for(milliseconds(100));
  EXPECT_EQ(sims_.find("arm_1_joint")->position(), stopped_at) << "quick-stopped joints hold";
  // A new goal is refused while the arm is in fault.
  EXPECT_EQ(executor_.start(goalTo({0, 0, 0, 0, 0, 0}, 1.0), &error, &message), 0u);
  EXPECT_NE(message.find("fault"), std::string::npos);
  // Recover: fault reset (15) on joint 3, enable (16) on the others; then it moves again.
  ASSERT_NO_THROW(chain_.recover());
  EXPECT_EQ(chain_.state(), ChainState::kReady);
  const auto t3 = sims_.find("arm_3_joint")->transitionsTaken();
  EXPECT_EQ(std::vector<int>(t3.end() - 6, t3.end()), (std::vector<int>{13, 14, 15, 2, 3, 4}));
  const auto t1 = sims_.find("arm_1_joint")->transitionsTaken();
  EXPECT_EQ(std::vector<int>(t1.end() - 2, t1.end()), (std::vector<int>{11, 16}));
  ASSERT_NE(executor_.start(goalTo({0.1, 0.1, 0.1, 0.1, 0.1, 0.1}, 0.5), &error, &message), 0u)
      << message;
  EXPECT_EQ(waitDone(), Phase::kSucceeded) << executor_.status().message;
}

TEST_F(ArmTest, HeartbeatLossQuickStopsAndRecoverReconnects) {
  chain_.init();
  std::atomic<int> faults{0};
  std::string cause;
  std::mutex m;
  chain_.addFaultListener([&](const std::string& c) {
    std::lock_guard<std::mutex> lock(m);
    cause = c;
    faults++;
  });
  sims_.find("arm_6_joint")->setSilent(true);
  ASSERT_TRUE(waitFor([&] { return faults.load() == 1; }));
  {
    std::lock_guard<std::mutex> lock(m);
    EXPECT_NE(cause.find("arm_6_joint (node 8)"), std::string::npos) << cause;
    EXPECT_NE(cause.find("heartbeat"), std::string::npos) << cause;
  }
  EXPECT_TRUE(
      waitFor([&] { return sims_.find("arm_1_joint")->state() == State::kQuickStopActive; }));
  sims_.find("arm_6_joint")->setSilent(false);
  ASSERT_NO_THROW(chain_.recover());
  EXPECT_EQ(chain_.state(), ChainState::kReady);
  EXPECT_EQ(sims_.find("arm_6_joint")->state(), State::kOperationEnabled);
}

TEST_F(ArmTest, BusOffQuickStopsAndRecoverRestartsTheController) {
  chain_.init();
  bus_->injectError(makeErrorFrame(can_error::kBusOff));
  ASSERT_TRUE(waitFor([&] { return chain_.state() == ChainState::kFault; }));
  EXPECT_NE(chain_.faultCause().find("bus-off"), std::string::npos) << chain_.faultCause();
  // While bus-off nothing reaches the drives; a lost heartbeat may follow. Recover handles both.
  ASSERT_NO_THROW(chain_.recover());
  EXPECT_EQ(transport_.state(), BusState::kActive);
  EXPECT_EQ(chain_.state(), ChainState::kReady);
  for (size_t i = 0; i < 6; ++i) EXPECT_EQ(sims_.at(i).state(), State::kOperationEnabled);
}

TEST_F(ArmTest, HaltStopsTheTrajectoryAndRecoverResumesControl) {
  chain_.init();
  TrajectoryError error;
  std::string message;
  ASSERT_NE(executor_.start(goalTo({0.4, 0.4, 0.4, 0.4, 0.4, 0.4}, 1.0), &error, &message), 0u);
  std::this_thread::sleep_for(milliseconds(200));
  chain_.halt("operator request");
  ASSERT_EQ(waitDone(), Phase::kAborted);
  EXPECT_NE(executor_.status().message.find("operator request"), std::string::npos);
  EXPECT_EQ(chain_.state(), ChainState::kHalted);
  EXPECT_TRUE(waitFor([&] { return sims_.at(0).state() == State::kQuickStopActive; }));
  ASSERT_NO_THROW(chain_.recover());
  EXPECT_EQ(sims_.at(0).state(), State::kOperationEnabled);
}

TEST_F(ArmTest, ShutdownDisablesAndStopsTheNodes) {
  chain_.init();
  chain_.shutdown();
  EXPECT_EQ(chain_.state(), ChainState::kShutdown);
  EXPECT_TRUE(waitFor([&] { return sims_.at(5).nmtState() == canopen::NmtState::kStopped; }));
  EXPECT_EQ(sims_.at(5).state(), State::kSwitchOnDisabled);
  EXPECT_THROW(chain_.recover(), std::runtime_error);
}

TEST_F(ArmTest, InvalidGoalsAreRejectedWithTheReason) {
  chain_.init();
  TrajectoryError error;
  std::string message;
  auto rejected = [&](const TrajectoryGoal& goal) {
    return executor_.start(goal, &error, &message) == 0;
  };
  TrajectoryGoal unknown = goalTo({0, 0, 0, 0, 0, 0}, 1.0);
  unknown.joint_names[2] = "elbow";
  EXPECT_TRUE(rejected(unknown));
  EXPECT_EQ(error, TrajectoryError::kInvalidJoints);
  EXPECT_NE(message.find("unknown joint 'elbow'"), std::string::npos) << message;
  EXPECT_TRUE(rejected(goalTo({0, 0, 3.0, 0, 0, 0}, 5.0)));
  EXPECT_EQ(error, TrajectoryError::kInvalidGoal);
  EXPECT_NE(message.find("arm_3_joint at 3 rad is outside its limits"), std::string::npos)
      << message;
  TrajectoryGoal backwards = goalTo({0.1, 0, 0, 0, 0, 0}, 1.0);
  backwards.points.push_back({{0.2, 0, 0, 0, 0, 0}, {}, 0.5});
  EXPECT_TRUE(rejected(backwards));
  EXPECT_NE(message.find("increase strictly"), std::string::npos) << message;
  EXPECT_TRUE(rejected(goalTo({2.0, 0, 0, 0, 0, 0}, 0.5)));
  EXPECT_NE(message.find("needs 4 rad/s on arm_1_joint"), std::string::npos) << message;
  TrajectoryGoal short_point = goalTo({0, 0, 0, 0, 0, 0}, 1.0);
  short_point.points[0].positions.pop_back();
  EXPECT_TRUE(rejected(short_point));
  EXPECT_NE(message.find("5 positions for 6 joints"), std::string::npos) << message;
  EXPECT_EQ(executor_.status().phase, Phase::kIdle) << "nothing was started";
}

TEST_F(ArmTest, PartialGoalMovesOnlyItsJoints) {
  chain_.init();
  TrajectoryGoal goal;
  goal.joint_names = {"arm_2_joint"};
  goal.points.push_back({{0.2}, {}, 0.4});
  TrajectoryError error;
  std::string message;
  ASSERT_NE(executor_.start(goal, &error, &message), 0u) << message;
  ASSERT_EQ(waitDone(), Phase::kSucceeded);
  EXPECT_NEAR(chain_.drive(1).positionRad(), 0.2, 0.01);
  EXPECT_EQ(sims_.find("arm_1_joint")->position(), 0);
}

TEST_F(ArmTest, PathToleranceViolationAborts) {
  chain_.init();
  TrajectoryGoal goal = goalTo({0.5, 0, 0, 0, 0, 0}, 0.5);
  goal.path_tolerance_rad["arm_1_joint"] = 0.01;
  TrajectoryError error;
  std::string message;
  ASSERT_NE(executor_.start(goal, &error, &message), 0u) << message;
  // Stall joint 1 by a quick stop of that drive alone, without a chain fault.
  chain_.drive(0).quickStop();
  ASSERT_EQ(waitDone(), Phase::kAborted);
  EXPECT_EQ(executor_.status().error, TrajectoryError::kPathToleranceViolated);
  EXPECT_NE(executor_.status().message.find("arm_1_joint"), std::string::npos);
}

TEST_F(ArmTest, GoalToleranceViolatedWhenAJointCannotArrive) {
  chain_.init();
  TrajectoryGoal goal = goalTo({0.3, 0, 0, 0, 0, 0}, 0.4);
  goal.goal_time_tolerance_s = 0.1;
  TrajectoryError error;
  std::string message;
  ASSERT_NE(executor_.start(goal, &error, &message), 0u);
  chain_.drive(0).quickStop();  // joint 1 stays where it is
  ASSERT_EQ(waitDone(), Phase::kAborted);
  EXPECT_EQ(executor_.status().error, TrajectoryError::kGoalToleranceViolated);
  EXPECT_NE(executor_.status().message.find("arm_1_joint is 0.3"), std::string::npos)
      << executor_.status().message;
}

TEST(TrajectorySampling, HermiteMatchesEndpointsAndVelocities) {
  std::vector<TrajectoryPoint> pts = {{{0.0}, {0.0}, 0.0}, {{1.0}, {0.0}, 1.0}};
  std::vector<double> q, v;
  TrajectoryExecutor::sample(pts, 0.5, &q, &v);
  EXPECT_NEAR(q[0], 0.5, 1e-12);
  EXPECT_NEAR(v[0], 1.5, 1e-12) << "cubic with zero end velocities peaks at 1.5x mean";
  TrajectoryExecutor::sample(pts, 0.0, &q, &v);
  EXPECT_NEAR(v[0], 0.0, 1e-12);
  TrajectoryExecutor::sample(pts, 2.0, &q, &v);
  EXPECT_EQ(q[0], 1.0);
  std::vector<TrajectoryPoint> linear = {{{0.0}, {}, 0.0}, {{2.0}, {}, 1.0}};
  TrajectoryExecutor::sample(linear, 0.25, &q, &v);
  EXPECT_NEAR(q[0], 0.5, 1e-12);
  EXPECT_NEAR(v[0], 2.0, 1e-12);
}

// A trajectory run recorded as a candump log replays, listen-only, to the same joint states.
TEST(Replay, RecordedLogReplaysToTheSameJointStates) {
  const std::string path = "/tmp/scd_replay_" + std::to_string(getpid()) + ".log";
  BusConfig config = fastConfig();
  using Sample = std::vector<int32_t>;
  std::vector<Sample> live, replayed;
  auto collector = [](CanopenMaster& master, DriveChain& chain, std::vector<Sample>& out,
                      std::mutex& m) {
    // One sample per TPDO1 of the last joint: the positions of all six at that moment.
    master.onCobId(0x188, [&chain, &out, &m](const CanFrame&) {
      Sample s;
      for (size_t i = 0; i < chain.size(); ++i) s.push_back(chain.drive(i).positionCounts());
      std::lock_guard<std::mutex> lock(m);
      out.push_back(s);
    });
  };
  {
    auto bus = std::make_shared<VirtualBus>("replay_test");
    SimulatedChain sims(bus, config);
    sims.powerOn();
    RecordingTransport transport(std::make_unique<VirtualTransport>(bus), path);
    CanopenMaster master(transport);
    DriveChain chain(master, config);
    TrajectoryExecutor executor(chain);
    std::mutex m;
    collector(master, chain, live, m);
    master.start();
    chain.init();
    TrajectoryGoal goal;
    for (const auto& d : config.drives) goal.joint_names.push_back(d.name);
    goal.points.push_back({{0.2, -0.1, 0.3, 0.0, 0.1, -0.2}, {}, 0.4});
    TrajectoryError error;
    std::string message;
    ASSERT_NE(executor.start(goal, &error, &message), 0u) << message;
    ASSERT_TRUE(waitFor([&] { return executor.status().phase == Phase::kSucceeded; }));
    master.stop();
    transport.close();
  }
  {
    ReplayTransport transport(path, 0.0);
    CanopenMaster master(transport);
    DriveChain chain(master, config);
    chain.listen();
    std::mutex m;
    collector(master, chain, replayed, m);
    master.start();
    ASSERT_TRUE(waitFor([&] { return transport.finished(); }));
    std::this_thread::sleep_for(milliseconds(20));
    master.stop();
    EXPECT_EQ(master.stats().frames_sent, 0u) << "a replay only listens";
  }
  std::remove(path.c_str());
  ASSERT_GT(live.size(), 20u);
  EXPECT_EQ(replayed, live);
  EXPECT_NE(live.back(), live.front()) << "the arm moved during the recording";
}

// The joints watch the master's heartbeat (0x1016): when the driver dies they fault on their
// own, and the driver sees why once it is back.
TEST_F(ArmTest, JointsStopWhenTheMastersHeartbeatStops) {
  chain_.init();
  EXPECT_EQ(master_.uploadUnsigned(3, 0x1016, 1), (127u << 16) | 500u) << "127, 25 x 20 ms";
  std::this_thread::sleep_for(milliseconds(100));
  for (size_t i = 0; i < 6; ++i) EXPECT_EQ(sims_.at(i).state(), State::kOperationEnabled);
  master_.setHeartbeatProducer(127, milliseconds(0));  // the driver hangs
  ASSERT_TRUE(waitFor([&] {
    for (size_t i = 0; i < 6; ++i) {
      if (sims_.at(i).state() != State::kFault) return false;
    }
    return true;
  }));
  EXPECT_EQ(master_.uploadUnsigned(4, 0x1003, 1), 0x8130u) << "heartbeat error";
  ASSERT_TRUE(waitFor([&] { return chain_.state() == ChainState::kFault; }));
  EXPECT_NE(chain_.faultCause().find("heartbeat error"), std::string::npos) << chain_.faultCause();
  master_.setHeartbeatProducer(127, milliseconds(20));
  ASSERT_NO_THROW(chain_.recover());
  for (size_t i = 0; i < 6; ++i) {
    std::string taken;
    for (int t : sims_.at(i).transitionsTaken()) taken += std::to_string(t) + " ";
    EXPECT_EQ(sims_.at(i).state(), State::kOperationEnabled) << i << ": " << taken;
  }
}
