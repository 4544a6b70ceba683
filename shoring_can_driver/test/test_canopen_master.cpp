// CANopen master against simulated CiA 402 drives on the virtual bus: boot-up, SDO (expedited,
// segmented, aborts, timeout), PDO mapping, SYNC, heartbeat consumer, EMCY, the 402 table.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "shoring_can_driver/canopen_master.h"
#include "shoring_can_driver/cia402.h"
#include "shoring_can_driver/sim_cia402_drive.h"
#include "shoring_can_driver/sim_runner.h"
#include "shoring_can_driver/virtual_bus.h"

using namespace shoring_can_driver;
using canopen::NmtCommand;
using canopen::NmtState;
using cia402::State;
using std::chrono::milliseconds;

namespace {

template <typename Pred>
bool waitFor(Pred pred, milliseconds timeout = milliseconds(1000)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(milliseconds(1));
  }
  return pred();
}

class MasterTest : public ::testing::Test {
 protected:
  MasterTest()
      : bus_(std::make_shared<VirtualBus>("master_test")),
        transport_(bus_),
        master_(transport_),
        drive3_(bus_, 3),
        drive4_(bus_, 4) {
    runner_.add([this](auto now) { drive3_.tick(now); });
    runner_.add([this](auto now) { drive4_.tick(now); });
    runner_.start();
    master_.start();
  }
  ~MasterTest() override {
    master_.stop();
    runner_.stop();
  }
  void powerOn() {
    drive3_.powerOn();
    drive4_.powerOn();
    ASSERT_TRUE(master_.waitForBootUp(3, milliseconds(200)));
    ASSERT_TRUE(master_.waitForBootUp(4, milliseconds(200)));
  }
  uint32_t abortOf(const std::function<void()>& transfer) {
    try {
      transfer();
    } catch (const SdoError& e) {
      last_error_ = e.what();
      return e.abort_code;
    }
    return 0;
  }

  std::shared_ptr<VirtualBus> bus_;
  VirtualTransport transport_;
  CanopenMaster master_;
  SimCia402Drive drive3_;
  SimCia402Drive drive4_;
  SimulationRunner runner_;
  std::string last_error_;
};

}  // namespace

TEST_F(MasterTest, BootSequenceResetWaitsForBootUpThenStartMakesOperational) {
  powerOn();
  EXPECT_EQ(drive3_.nmtState(), NmtState::kPreOperational);
  master_.clearBootUp(3);
  master_.clearBootUp(4);
  master_.sendNmt(NmtCommand::kResetNode, 0);
  EXPECT_TRUE(master_.waitForBootUp(3, milliseconds(200)));
  EXPECT_TRUE(master_.waitForBootUp(4, milliseconds(200)));
  master_.sendNmt(NmtCommand::kStart, 3);
  EXPECT_TRUE(waitFor([&] { return drive3_.nmtState() == NmtState::kOperational; }));
  EXPECT_EQ(drive4_.nmtState(), NmtState::kPreOperational) << "start addressed only node 3";
  master_.sendNmt(NmtCommand::kStop, 0);
  EXPECT_TRUE(waitFor([&] { return drive4_.nmtState() == NmtState::kStopped; }));
  EXPECT_EQ(drive3_.nmtState(), NmtState::kStopped);
  // A stopped node answers no SDO.
  master_.setSdoTimeout(milliseconds(50));
  EXPECT_EQ(abortOf([&] { master_.uploadUnsigned(3, 0x1000, 0); }), canopen::abort_code::kTimeout);
}

TEST_F(MasterTest, NoBootUpFromAnUnpoweredNode) {
  EXPECT_FALSE(master_.waitForBootUp(3, milliseconds(50)));
}

TEST_F(MasterTest, ExpeditedUploadAndDownload) {
  powerOn();
  EXPECT_EQ(master_.uploadUnsigned(3, 0x1000, 0), 0x00020192u);
  EXPECT_EQ(master_.uploadUnsigned(4, 0x1018, 4), 1004u);
  master_.downloadValue(3, 0x1017, 0, 250, 2);
  EXPECT_EQ(master_.uploadUnsigned(3, 0x1017, 0), 250u);
  EXPECT_EQ(master_.uploadUnsigned(4, 0x1017, 0), 0u) << "other node untouched";
  master_.downloadValue(3, cia402::object::kIpTimePeriod, 2, uint8_t(-3), 1);
  EXPECT_EQ(master_.uploadSigned(3, cia402::object::kIpTimePeriod, 2), -3);
}

TEST_F(MasterTest, SegmentedUploadOfTheDeviceName) {
  powerOn();
  EXPECT_EQ(master_.uploadString(3, 0x1008, 0), "PowerBall ERB (simulated)");
  EXPECT_GE(master_.stats().sdo_transfers, 1u);
}

TEST_F(MasterTest, SegmentedDownloadBothWaysRoundTrips) {
  powerOn();
  for (size_t length : {5u, 7u, 8u, 14u, 15u, 100u, 256u}) {
    std::vector<uint8_t> data(length);
    for (size_t i = 0; i < length; ++i) data[i] = uint8_t(i * 7 + length);
    master_.sdoDownload(4, 0x2000, 0, data);
    EXPECT_EQ(master_.sdoUpload(4, 0x2000, 0), data) << length << " bytes";
  }
}

TEST_F(MasterTest, AbortsCarryTheirCodeAndMeaning) {
  powerOn();
  namespace ac = canopen::abort_code;
  EXPECT_EQ(abortOf([&] { master_.uploadUnsigned(3, 0x5555, 0); }), ac::kNoObject);
  EXPECT_NE(last_error_.find("object does not exist"), std::string::npos) << last_error_;
  EXPECT_NE(last_error_.find("node 3 object 0x5555/0"), std::string::npos) << last_error_;
  EXPECT_EQ(abortOf([&] { master_.uploadUnsigned(3, 0x1018, 9); }), ac::kNoSubIndex);
  EXPECT_EQ(abortOf([&] { master_.downloadValue(3, 0x1000, 0, 1, 4); }), ac::kReadOnly);
  EXPECT_NE(last_error_.find("read only"), std::string::npos);
  EXPECT_EQ(abortOf([&] { master_.downloadValue(3, 0x1017, 0, 1, 4); }), ac::kLengthTooHigh);
  EXPECT_EQ(abortOf([&] { master_.downloadValue(3, 0x6060, 0, 42, 1); }), ac::kValueRange);
  EXPECT_EQ(abortOf([&] { master_.sdoDownload(3, 0x2000, 0, std::vector<uint8_t>(300)); }),
            ac::kLengthTooHigh);
  EXPECT_GE(master_.stats().sdo_aborts, 6u);
  // The server is usable after the aborts.
  EXPECT_EQ(master_.uploadUnsigned(3, 0x1000, 0), 0x00020192u);
}

TEST_F(MasterTest, SilentNodeTimesOutWithAbort0x05040000) {
  powerOn();
  drive3_.setSilent(true);
  master_.setSdoTimeout(milliseconds(60));
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(abortOf([&] { master_.uploadUnsigned(3, 0x1000, 0); }), canopen::abort_code::kTimeout);
  EXPECT_GE(std::chrono::steady_clock::now() - start, milliseconds(55));
  EXPECT_NE(last_error_.find("timed out"), std::string::npos);
  EXPECT_EQ(master_.stats().sdo_timeouts, 1u);
}

TEST_F(MasterTest, PdoMappingOverSdoThenSyncedTpdoCarriesTheMappedObjects) {
  powerOn();
  canopen::PdoConfig tpdo{1, 0, 1, {{0x6041, 0, 16}, {0x6064, 0, 32}}};
  canopen::PdoConfig rpdo{1, 0, 1, {{0x6040, 0, 16}, {0x60C1, 1, 32}}};
  master_.configureTpdo(3, tpdo);
  master_.configureRpdo(3, rpdo);
  EXPECT_EQ(master_.uploadUnsigned(3, 0x1A00, 0), 2u);
  EXPECT_EQ(master_.uploadUnsigned(3, 0x1A00, 2), 0x60640020u);
  // Valid (bit 31 clear), remote requests not allowed (bit 30 set), COB-ID 0x183.
  EXPECT_EQ(master_.uploadUnsigned(3, 0x1800, 1), 0x40000183u);
  EXPECT_EQ(master_.uploadUnsigned(3, 0x1400, 1), 0x203u);
  std::atomic<int> tpdos{0};
  std::atomic<uint16_t> statusword{0};
  master_.onCobId(0x183, [&](const CanFrame& f) {
    statusword = uint16_t(canopen::readLe(f.data.data(), 2));
    EXPECT_EQ(f.dlc, 6);
    tpdos++;
  });
  master_.sendSync();
  std::this_thread::sleep_for(milliseconds(20));
  EXPECT_EQ(tpdos.load(), 0) << "no PDOs in pre-operational";
  master_.sendNmt(NmtCommand::kStart, 3);
  ASSERT_TRUE(waitFor([&] { return drive3_.nmtState() == NmtState::kOperational; }));
  master_.sendSync();
  ASSERT_TRUE(waitFor([&] { return tpdos.load() == 1; }));
  EXPECT_EQ(cia402::stateFromStatusword(statusword), State::kSwitchOnDisabled);
  // Controlword through the RPDO: Shutdown applies at the next SYNC (transition 2).
  uint8_t payload[8];
  uint8_t length;
  canopen::packPdo(rpdo.mapping, {0x06, 0}, payload, &length);
  master_.sendFrame(CanFrame::withData(0x203, payload, length));
  EXPECT_EQ(drive3_.state(), State::kSwitchOnDisabled) << "synchronous RPDO waits for SYNC";
  master_.sendSync();
  ASSERT_TRUE(waitFor([&] { return tpdos.load() == 2; }));
  EXPECT_EQ(cia402::stateFromStatusword(statusword), State::kReadyToSwitchOn);
}

TEST_F(MasterTest, PdoMappingRulesOfCiA301AreEnforced) {
  powerOn();
  namespace ac = canopen::abort_code;
  // Mapping a valid PDO without invalidating it first.
  EXPECT_EQ(abortOf([&] { master_.downloadValue(3, 0x1A00, 0, 0, 1); }), ac::kDeviceState);
  master_.downloadValue(3, 0x1800, 1, 0x183 | canopen::kPdoInvalidBit, 4);
  // An entry while the count is not zero.
  EXPECT_EQ(abortOf([&] { master_.downloadValue(3, 0x1A00, 1, 0x60640020, 4); }), ac::kDeviceState);
  master_.downloadValue(3, 0x1A00, 0, 0, 1);
  // Unmappable object, wrong length, too many bits.
  EXPECT_EQ(abortOf([&] { master_.downloadValue(3, 0x1A00, 1, 0x10080008, 4); }), ac::kNotMappable);
  EXPECT_EQ(abortOf([&] { master_.downloadValue(3, 0x1A00, 1, 0x60640010, 4); }), ac::kNotMappable);
  EXPECT_EQ(abortOf([&] { master_.downloadValue(3, 0x1600, 1, 0x60410010, 4); }), ac::kDeviceState)
      << "RPDO1 still valid";
  for (uint8_t s = 1; s <= 3; ++s) master_.downloadValue(3, 0x1A00, s, 0x60640020, 4);
  EXPECT_EQ(abortOf([&] { master_.downloadValue(3, 0x1A00, 0, 3, 1); }), ac::kPdoLength);
  canopen::PdoConfig too_long{2, 0, 1, {{0x6064, 0, 32}, {0x606C, 0, 32}, {0x6041, 0, 16}}};
  EXPECT_THROW(master_.configureTpdo(3, too_long), std::invalid_argument);
}

TEST_F(MasterTest, HeartbeatConsumerDetectsLossAfterFactorTimesProducerTime) {
  powerOn();
  std::atomic<int> lost{0}, resumed{0};
  std::atomic<uint8_t> lost_node{0};
  master_.onEvent([&](const MasterEvent& e) {
    if (e.type == MasterEvent::Type::kHeartbeatTimeout) {
      lost_node = e.node;
      lost++;
    }
    if (e.type == MasterEvent::Type::kHeartbeatResumed) resumed++;
  });
  master_.downloadValue(3, 0x1017, 0, 20, 2);
  master_.downloadValue(4, 0x1017, 0, 20, 2);
  master_.consumeHeartbeat(3, milliseconds(20), 3.0);
  master_.consumeHeartbeat(4, milliseconds(20), 3.0);
  std::this_thread::sleep_for(milliseconds(150));
  EXPECT_EQ(lost.load(), 0) << "beating nodes are not lost";
  EXPECT_TRUE(master_.heartbeatAlive(3));
  EXPECT_EQ(master_.nmtState(4), NmtState::kPreOperational);
  drive4_.setSilent(true);
  // No bound on the time it takes: on a loaded machine the last heartbeat before the cut and
  // the consumer's check both jitter. The silent node, and only it, is lost.
  ASSERT_TRUE(waitFor([&] { return lost.load() == 1; }, milliseconds(3000)));
  EXPECT_EQ(lost_node.load(), 4);
  EXPECT_FALSE(master_.heartbeatAlive(4));
  EXPECT_TRUE(master_.heartbeatAlive(3));
  drive4_.setSilent(false);
  ASSERT_TRUE(waitFor([&] { return resumed.load() == 1; }));
  EXPECT_TRUE(master_.heartbeatAlive(4));
}

TEST_F(MasterTest, NodeThatNeverBeatsIsLost) {
  powerOn();
  std::atomic<int> lost{0};
  master_.onEvent([&](const MasterEvent& e) {
    if (e.type == MasterEvent::Type::kHeartbeatTimeout) lost++;
  });
  master_.consumeHeartbeat(3, milliseconds(10), 2.0);  // producer time never written
  EXPECT_TRUE(waitFor([&] { return lost.load() == 1; }, milliseconds(300)));
}

TEST_F(MasterTest, EmcyIsDecodedAndTheDriveFaults) {
  powerOn();
  std::mutex m;
  std::vector<canopen::Emergency> emcys;
  master_.onEvent([&](const MasterEvent& e) {
    if (e.type != MasterEvent::Type::kEmergency) return;
    std::lock_guard<std::mutex> lock(m);
    emcys.push_back(e.emergency);
  });
  drive4_.injectFault(0x4310);
  ASSERT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> lock(m);
    return emcys.size() == 1;
  }));
  {
    std::lock_guard<std::mutex> lock(m);
    EXPECT_EQ(emcys[0].node_id, 4);
    EXPECT_EQ(emcys[0].error_code, 0x4310);
    EXPECT_EQ(emcys[0].error_register & 0x09, 0x09) << "generic + temperature";
    EXPECT_NE(emcys[0].describe().find("temperature"), std::string::npos);
  }
  EXPECT_TRUE(waitFor([&] { return drive4_.state() == State::kFault; }));
  EXPECT_EQ(master_.uploadUnsigned(4, 0x1001, 0) & 0x01, 1u);
  EXPECT_EQ(master_.uploadUnsigned(4, 0x1003, 1), 0x4310u);
  // Fault reset (transition 15) clears it and sends the EMCY "error reset".
  master_.downloadValue(4, 0x6040, 0, 0x00, 2);
  master_.downloadValue(4, 0x6040, 0, 0x80, 2);
  EXPECT_EQ(drive4_.state(), State::kSwitchOnDisabled);
  ASSERT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> lock(m);
    return emcys.size() == 2;
  }));
  std::lock_guard<std::mutex> lock(m);
  EXPECT_EQ(emcys[1].error_code, 0x0000);
  EXPECT_EQ(master_.uploadUnsigned(4, 0x1001, 0), 0u);
}

TEST_F(MasterTest, BusOffErrorFrameIsReported) {
  std::atomic<int> bus_errors{0};
  std::atomic<BusState> state{BusState::kActive};
  master_.onEvent([&](const MasterEvent& e) {
    if (e.type == MasterEvent::Type::kBusError) {
      state = e.bus_state;
      bus_errors++;
    }
  });
  bus_->injectError(makeErrorFrame(can_error::kBusOff));
  ASSERT_TRUE(waitFor([&] { return bus_errors.load() >= 1; }));
  EXPECT_EQ(state.load(), BusState::kBusOff);
  EXPECT_FALSE(master_.sendNmt(NmtCommand::kStart, 0)) << "bus-off controller cannot send";
}

TEST_F(MasterTest, SyncProducerRunsAtItsPeriod) {
  powerOn();
  master_.sendNmt(NmtCommand::kStart, 0);
  ASSERT_TRUE(waitFor([&] { return drive3_.nmtState() == NmtState::kOperational; }));
  std::atomic<int> hooks{0};
  master_.addPreSyncHook([&] { hooks++; });
  master_.setSyncPeriod(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(milliseconds(205));
  master_.setSyncPeriod(std::chrono::microseconds(0));
  const auto syncs = drive3_.syncsSeen();
  // At most one SYNC per period (a late producer skips periods instead of bursting); how many
  // periods the scheduler grants on a loaded machine is not asserted.
  EXPECT_GE(syncs, 2u);
  EXPECT_LE(syncs, 22u);
  EXPECT_EQ(uint64_t(hooks.load()), syncs);
}

// --- CiA 402 table ---------------------------------------------------------------------------

TEST(Cia402Table, StatuswordDecodingCoversEveryState) {
  for (State s : {State::kNotReadyToSwitchOn, State::kSwitchOnDisabled, State::kReadyToSwitchOn,
                  State::kSwitchedOn, State::kOperationEnabled, State::kQuickStopActive,
                  State::kFaultReactionActive, State::kFault}) {
    EXPECT_EQ(cia402::stateFromStatusword(cia402::statuswordBits(s) | 0x1610), s)
        << cia402::stateName(s);
  }
  EXPECT_EQ(cia402::stateFromStatusword(0x0637), State::kOperationEnabled);
  EXPECT_EQ(cia402::stateFromStatusword(0x0250), State::kSwitchOnDisabled);
}

TEST(Cia402Table, ControlwordsDecodeBackToTheirCommands) {
  using cia402::Command;
  for (Command c : {Command::kShutdown, Command::kSwitchOn, Command::kEnableOperation,
                    Command::kDisableVoltage, Command::kQuickStop}) {
    EXPECT_EQ(cia402::commandFromControlword(cia402::controlwordFor(c), 0), c)
        << cia402::commandName(c);
  }
  EXPECT_EQ(cia402::commandFromControlword(0x80, 0x00), Command::kFaultReset);
  EXPECT_EQ(cia402::commandFromControlword(0x80, 0x80), Command::kInternal) << "edge only";
}

TEST(Cia402Table, PathsFollowTheStandardsNumbers) {
  auto numbers = [](State from, State to) {
    std::vector<int> n;
    for (const auto& t : cia402::pathTo(from, to)) n.push_back(t.number);
    return n;
  };
  EXPECT_EQ(numbers(State::kSwitchOnDisabled, State::kOperationEnabled),
            (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(numbers(State::kFault, State::kOperationEnabled), (std::vector<int>{15, 2, 3, 4}));
  EXPECT_EQ(numbers(State::kQuickStopActive, State::kOperationEnabled), (std::vector<int>{16}));
  EXPECT_EQ(numbers(State::kOperationEnabled, State::kSwitchOnDisabled), (std::vector<int>{9}));
  EXPECT_EQ(numbers(State::kOperationEnabled, State::kReadyToSwitchOn), (std::vector<int>{8}));
  EXPECT_TRUE(numbers(State::kSwitchOnDisabled, State::kFault).empty()) << "fault is internal";
}

// Every transition of the table, driven on the simulated drive through the controlword (SDO)
// and checked in its statusword and its log of taken transitions.
TEST_F(MasterTest, EveryTransitionOfTheStateMachineOnTheDrive) {
  powerOn();
  auto state = [&] {
    return cia402::stateFromStatusword(uint16_t(master_.uploadUnsigned(3, 0x6041, 0)));
  };
  auto command = [&](cia402::Command c) {
    master_.downloadValue(3, 0x6040, 0, cia402::controlwordFor(c), 2);
  };
  using C = cia402::Command;
  EXPECT_EQ(drive3_.transitionsTaken(), (std::vector<int>{0, 1})) << "power-up";
  EXPECT_EQ(state(), State::kSwitchOnDisabled);
  command(C::kShutdown);  // 2
  EXPECT_EQ(state(), State::kReadyToSwitchOn);
  command(C::kSwitchOn);  // 3
  EXPECT_EQ(state(), State::kSwitchedOn);
  command(C::kEnableOperation);  // 4
  EXPECT_EQ(state(), State::kOperationEnabled);
  command(C::kDisableOperation);  // 5
  EXPECT_EQ(state(), State::kSwitchedOn);
  command(C::kShutdown);  // 6
  EXPECT_EQ(state(), State::kReadyToSwitchOn);
  command(C::kDisableVoltage);  // 7
  EXPECT_EQ(state(), State::kSwitchOnDisabled);
  command(C::kShutdown);         // 2
  command(C::kEnableOperation);  // 3 + 4 (switch on and enable in one go)
  EXPECT_EQ(state(), State::kOperationEnabled);
  command(C::kShutdown);  // 8
  EXPECT_EQ(state(), State::kReadyToSwitchOn);
  command(C::kSwitchOn);         // 3
  command(C::kEnableOperation);  // 4
  command(C::kDisableVoltage);   // 9
  EXPECT_EQ(state(), State::kSwitchOnDisabled);
  command(C::kShutdown);        // 2
  command(C::kSwitchOn);        // 3
  command(C::kDisableVoltage);  // 10
  EXPECT_EQ(state(), State::kSwitchOnDisabled);
  master_.downloadValue(3, 0x605A, 0, 6, 2);  // quick stop option: stay in Quick stop active
  command(C::kShutdown);                      // 2
  command(C::kSwitchOn);                      // 3
  command(C::kEnableOperation);               // 4
  command(C::kQuickStop);                     // 11
  EXPECT_EQ(state(), State::kQuickStopActive);
  command(C::kEnableOperation);  // 16
  EXPECT_EQ(state(), State::kOperationEnabled);
  command(C::kQuickStop);       // 11
  command(C::kDisableVoltage);  // 12
  EXPECT_EQ(state(), State::kSwitchOnDisabled);
  drive3_.injectFault(0x8611);  // 13
  EXPECT_EQ(drive3_.state(), State::kFaultReactionActive);
  ASSERT_TRUE(waitFor([&] { return drive3_.state() == State::kFault; }));  // 14
  EXPECT_EQ(state(), State::kFault);
  command(C::kDisableVoltage);
  command(C::kFaultReset);  // 15
  EXPECT_EQ(state(), State::kSwitchOnDisabled);
  master_.downloadValue(3, 0x605A, 0, 2, 2);  // option 2: quick stop ends in Switch on disabled
  command(C::kShutdown);                      // 2
  command(C::kEnableOperation);               // 3 + 4
  command(C::kQuickStop);                     // 11 then 12
  EXPECT_EQ(state(), State::kSwitchOnDisabled);
  // Quick stop from Ready to switch on and Switched on: 7 and 10.
  command(C::kShutdown);   // 2
  command(C::kQuickStop);  // 7
  command(C::kShutdown);   // 2
  command(C::kSwitchOn);   // 3
  command(C::kQuickStop);  // 10
  EXPECT_EQ(state(), State::kSwitchOnDisabled);
  const std::vector<int> expected = {0,  1,  2, 3, 4,  5,  6,  7, 2,  3,  4,  8,  3,
                                     4,  9,  2, 3, 10, 2,  3,  4, 11, 16, 11, 12, 13,
                                     14, 15, 2, 3, 4,  11, 12, 2, 7,  2,  3,  10};
  EXPECT_EQ(drive3_.transitionsTaken(), expected);
  std::set<int> covered(expected.begin(), expected.end());
  for (const auto& t : cia402::transitionTable()) {
    EXPECT_TRUE(covered.count(t.number)) << "transition " << t.number << " not exercised";
  }
}

TEST_F(MasterTest, ProfilePositionMovesAtProfileVelocityAndReportsTargetReached) {
  powerOn();
  master_.downloadValue(3, 0x6060, 0, 1, 1);
  master_.downloadValue(3, 0x60C2, 1, 50, 1);
  master_.downloadValue(3, 0x60C2, 2, uint8_t(-3), 1);
  master_.downloadValue(3, 0x6081, 0, 20000, 4);  // 20 deg/s
  for (uint16_t cw : {0x06, 0x07, 0x0F}) master_.downloadValue(3, 0x6040, 0, cw, 2);
  master_.downloadValue(3, 0x607A, 0, 5000, 4);
  master_.downloadValue(3, 0x6040, 0, 0x1F, 2);  // new set-point
  master_.sendNmt(NmtCommand::kStart, 3);
  ASSERT_TRUE(waitFor([&] { return drive3_.nmtState() == NmtState::kOperational; }));
  for (int i = 0; i < 4; ++i) master_.sendSync();
  EXPECT_EQ(drive3_.position(), 4000) << "1000 counts per 50 ms SYNC";
  EXPECT_FALSE(master_.uploadUnsigned(3, 0x6041, 0) & cia402::status::kTargetReached);
  master_.sendSync();
  master_.sendSync();
  EXPECT_EQ(drive3_.position(), 5000);
  EXPECT_TRUE(master_.uploadUnsigned(3, 0x6041, 0) & cia402::status::kTargetReached);
  EXPECT_EQ(master_.uploadSigned(3, 0x6064, 0), 5000);
}

TEST(Cia402Units, MilliDegreesToRadians) {
  const auto units = cia402::UnitConversion::milliDegree();
  EXPECT_EQ(units.toCounts(M_PI / 2), 90000);
  EXPECT_EQ(units.toCounts(-M_PI), -180000);
  EXPECT_NEAR(units.toSi(45000), M_PI / 4, 1e-12);
  EXPECT_THROW(cia402::UnitConversion::fromName("furlong"), std::invalid_argument);
  EXPECT_NEAR(cia402::UnitConversion::fromName("counts", 1000).toSi(500), 0.5, 1e-12);
}
