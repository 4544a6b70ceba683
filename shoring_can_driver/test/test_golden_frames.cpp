// Golden frames: scripted CiA 301 / CiA 402 exchanges written out byte by byte from the
// standards (request frame, expected answer), as ros_canopen pins its wire format. The master
// is checked against a script of the drive's answers and the simulated drive against a script
// of the master's requests, so that the two cannot agree on a mistake together. Frames are in
// candump notation (ID#DATA, ID#R for a remote request).
//
// SDO command bytes (CiA 301 7.2.4.3): 0x40 initiate upload; 0x43/0x47/0x4B/0x4F expedited
// upload answer of 4/3/2/1 bytes; 0x41 segmented upload answer with size; 0x23/0x27/0x2B/0x2F
// expedited download of 4/3/2/1 bytes; 0x22 expedited download without size; 0x21 segmented
// download with size; 0x60 download answer; 0x60/0x70 upload segment request (toggle 0/1);
// 0x00/0x10 download segment (toggle 0/1), +2n for n unused bytes, +1 on the last one;
// 0x20/0x30 download segment answer; 0x80 abort with the code in bytes 4-7 (little endian).
#include <gtest/gtest.h>

#include <atomic>
#include <deque>
#include <mutex>
#include <thread>

#include "shoring_can_driver/candump_log.h"
#include "shoring_can_driver/canopen_master.h"
#include "shoring_can_driver/cia402.h"
#include "shoring_can_driver/sim_cia402_drive.h"
#include "shoring_can_driver/sim_runner.h"
#include "shoring_can_driver/virtual_bus.h"

using namespace shoring_can_driver;
using canopen::NmtCommand;
using canopen::NmtState;
using std::chrono::milliseconds;

namespace {

CanFrame frame(const std::string& text) { return parseCandumpLine("(0.0) can0 " + text).frame; }

template <typename Pred>
bool waitFor(Pred pred, milliseconds timeout = milliseconds(3000)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(milliseconds(1));
  }
  return pred();
}

// A device that follows a script: each frame the master sends must be the next expected
// request; the scripted answers (none, one or more) are sent back at once. Heartbeats and
// SYNCs of the master are not part of the script.
class ScriptedDevice {
 public:
  explicit ScriptedDevice(std::shared_ptr<VirtualBus> bus) : bus_(std::move(bus)) {
    id_ = bus_->addListener([this](const CanFrame& f) { onFrame(f); });
  }
  ~ScriptedDevice() { bus_->removeListener(id_); }
  void expect(const std::string& request, std::vector<std::string> answers = {}) {
    std::lock_guard<std::mutex> lock(mutex_);
    script_.push_back({frame(request), std::move(answers), request});
  }
  bool done() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return script_.empty();
  }
  std::vector<std::string> mismatches() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return mismatches_;
  }

 private:
  struct Step {
    CanFrame request;
    std::vector<std::string> answers;
    std::string text;
  };
  void onFrame(const CanFrame& f) {
    if (f.id == canopen::kSyncCobId || (f.id & 0x780) == canopen::kHeartbeatBase) return;
    std::vector<std::string> answers;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (script_.empty()) {
        mismatches_.push_back("unexpected " + toString(f));
        return;
      }
      const Step step = script_.front();
      script_.pop_front();
      if (!(f == step.request)) {
        mismatches_.push_back("expected " + step.text + ", got " + toString(f));
        return;
      }
      answers = step.answers;
    }
    for (const auto& a : answers) bus_->deliver(frame(a), id_);
  }

  std::shared_ptr<VirtualBus> bus_;
  int id_;
  mutable std::mutex mutex_;
  std::deque<Step> script_;
  std::vector<std::string> mismatches_;
};

class MasterGoldenTest : public ::testing::Test {
 protected:
  MasterGoldenTest()
      : bus_(std::make_shared<VirtualBus>("golden_master")),
        transport_(bus_),
        master_(transport_),
        device_(bus_) {
    master_.setSdoTimeout(milliseconds(2000));  // a scripted answer comes at once
    master_.start();
  }
  ~MasterGoldenTest() override { master_.stop(); }
  void expectScriptDone() {
    EXPECT_TRUE(waitFor([&] { return device_.done(); })) << "script not finished";
    for (const auto& m : device_.mismatches()) ADD_FAILURE() << m;
  }

  std::shared_ptr<VirtualBus> bus_;
  VirtualTransport transport_;
  CanopenMaster master_;
  ScriptedDevice device_;
};

// A recorder of what the simulated drive answers to scripted requests.
class DriveGoldenTest : public ::testing::Test {
 protected:
  DriveGoldenTest() : bus_(std::make_shared<VirtualBus>("golden_drive")), drive_(bus_, 5) {
    id_ = bus_->addListener([this](const CanFrame& f) {
      std::lock_guard<std::mutex> lock(mutex_);
      answers_.push_back(f);
    });
    runner_.add([this](auto now) { drive_.tick(now); });
    runner_.start();
    drive_.powerOn();
    EXPECT_TRUE(next(milliseconds(2000), false).has_value());  // the boot-up, tested below
  }
  ~DriveGoldenTest() override {
    runner_.stop();
    bus_->removeListener(id_);
  }
  // The next frame of the drive; heartbeats are skipped unless asked for.
  std::optional<CanFrame> next(milliseconds timeout = milliseconds(2000),
                               bool skip_heartbeats = true) {
    std::optional<CanFrame> got;
    waitFor(
        [&] {
          std::lock_guard<std::mutex> lock(mutex_);
          while (!answers_.empty()) {
            const CanFrame f = answers_.front();
            answers_.pop_front();
            if (skip_heartbeats && (f.id & 0x780) == canopen::kHeartbeatBase) continue;
            got = f;
            return true;
          }
          return false;
        },
        timeout);
    return got;
  }
  std::string nextHeartbeat() {
    for (int i = 0; i < 100; ++i) {
      const auto f = next(milliseconds(2000), false);
      if (!f) return "(none)";
      if ((f->id & 0x780) == canopen::kHeartbeatBase) return toString(*f);
    }
    return "(none)";
  }
  // The first heartbeat that differs from `old` (one sent before the command may be in flight).
  std::string heartbeatOtherThan(const std::string& old) {
    for (int i = 0; i < 100; ++i) {
      const std::string beat = nextHeartbeat();
      if (beat != old) return beat;
    }
    return "(only " + old + ")";
  }
  // Sends the request and checks the drive's one answer.
  void exchange(const std::string& request, const std::string& expected) {
    bus_->deliver(frame(request), id_);
    const auto got = next();
    ASSERT_TRUE(got.has_value()) << request << ": no answer, expected " << expected;
    EXPECT_EQ(toString(*got), toString(frame(expected))) << "request " << request;
  }
  void noAnswer(const std::string& request) {
    bus_->deliver(frame(request), id_);
    const auto got = next(milliseconds(100));
    EXPECT_FALSE(got.has_value()) << request << " was answered with " << toString(*got);
  }

  std::shared_ptr<VirtualBus> bus_;
  SimCia402Drive drive_;
  SimulationRunner runner_;
  int id_;
  std::mutex mutex_;
  std::deque<CanFrame> answers_;
};

}  // namespace

// --- The master against scripted answers ---------------------------------------------------

TEST_F(MasterGoldenTest, NmtCommandsAndSync) {
  device_.expect("000#8105");  // reset node 5
  device_.expect("000#0100");  // start all nodes
  device_.expect("000#8205");  // reset communication of node 5
  device_.expect("000#8005");  // enter pre-operational
  device_.expect("000#0205");  // stop
  master_.sendNmt(NmtCommand::kResetNode, 5);
  master_.sendNmt(NmtCommand::kStart, 0);
  master_.sendNmt(NmtCommand::kResetCommunication, 5);
  master_.sendNmt(NmtCommand::kEnterPreOperational, 5);
  master_.sendNmt(NmtCommand::kStop, 5);
  expectScriptDone();
}

TEST_F(MasterGoldenTest, ExpeditedUploadOfTheDeviceType) {
  device_.expect("605#4000100000000000", {"585#4300100092010200"});
  EXPECT_EQ(master_.uploadUnsigned(5, 0x1000, 0), 0x00020192u);
  expectScriptDone();
}

TEST_F(MasterGoldenTest, ExpeditedUploadAnswersOfOneToThreeBytesAndWithoutSize) {
  device_.expect("605#4041600000000000", {"585#4B41600037020000"});  // 2 bytes
  device_.expect("605#4061600000000000", {"585#4F61600007000000"});  // 1 byte
  device_.expect("605#4017100000000000", {"585#4217100064000000"});  // size not indicated
  EXPECT_EQ(master_.uploadUnsigned(5, 0x6041, 0), 0x0237u);
  EXPECT_EQ(master_.uploadSigned(5, 0x6061, 0), 7);
  EXPECT_EQ(master_.sdoUpload(5, 0x1017, 0), (std::vector<uint8_t>{0x64, 0, 0, 0}));
  expectScriptDone();
}

TEST_F(MasterGoldenTest, ExpeditedDownloadsOfOneTwoAndFourBytes) {
  device_.expect("605#2F60600007000000", {"585#6060600000000000"});  // modes of operation = 7
  device_.expect("605#2B17100064000000", {"585#6017100000000000"});  // heartbeat 100 ms
  device_.expect("605#2316100100017F00", {"585#6016100100000000"});  // consume 127, 256 ms
  master_.downloadValue(5, 0x6060, 0, 7, 1);
  master_.downloadValue(5, 0x1017, 0, 100, 2);
  master_.downloadValue(5, 0x1016, 1, 0x007F0100, 4);
  expectScriptDone();
}

TEST_F(MasterGoldenTest, SegmentedUploadTogglesAndStopsAtTheLastSegment) {
  // 0x1008 "PowerBall ERB" (13 bytes, size indicated): 7 bytes, then 6 with n = 1 and c = 1.
  device_.expect("605#4008100000000000", {"585#410810000D000000"});
  device_.expect("605#6000000000000000", {"585#00506F7765724261"});
  device_.expect("605#7000000000000000", {"585#136C6C2045524200"});
  EXPECT_EQ(master_.uploadString(5, 0x1008, 0), "PowerBall ERB");
  expectScriptDone();
}

TEST_F(MasterGoldenTest, SegmentedUploadWithAWrongToggleIsAborted) {
  device_.expect("605#4008100000000000", {"585#410810000D000000"});
  device_.expect("605#6000000000000000", {"585#10506F7765724261"});  // toggle 1: wrong
  device_.expect("605#8008100000000305", {});                        // abort 0x05030000
  try {
    master_.uploadString(5, 0x1008, 0);
    FAIL() << "a segment with the wrong toggle bit was taken";
  } catch (const SdoError& e) {
    EXPECT_EQ(e.abort_code, 0x05030000u);
  }
  expectScriptDone();
}

TEST_F(MasterGoldenTest, SegmentedDownloadAnnouncesTheSizeAndAlternatesTheToggle) {
  // Ten bytes to the domain 0x2000: initiate with size 10, a full segment, a last one of 3
  // bytes (n = 4 unused, c = 1) with toggle 1.
  device_.expect("605#210020000A000000", {"585#6000200000000000"});
  device_.expect("605#0000010203040506", {"585#2000000000000000"});
  device_.expect("605#1907080900000000", {"585#3000000000000000"});
  master_.sdoDownload(5, 0x2000, 0, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
  expectScriptDone();
}

TEST_F(MasterGoldenTest, AbortFromTheDeviceIsThrownWithItsCode) {
  device_.expect("605#4000200100000000", {"585#8000200100000206"});
  try {
    master_.uploadUnsigned(5, 0x2000, 1);
    FAIL() << "no abort";
  } catch (const SdoError& e) {
    EXPECT_EQ(e.abort_code, 0x06020000u);
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  expectScriptDone();
}

TEST_F(MasterGoldenTest, TpdoConfigurationFollowsTheStandardsFiveStepsWithoutRtr) {
  canopen::PdoConfig tpdo;
  tpdo.number = 1;
  tpdo.transmission_type = 1;
  tpdo.mapping = {{0x6041, 0, 16}, {0x6064, 0, 32}};
  // 1. invalidate (bit 31) with RTR not allowed (bit 30): 0xC0000185
  device_.expect("605#23001801850100C0", {"585#6000180100000000"});
  device_.expect("605#2F00180201000000", {"585#6000180200000000"});  // synchronous, every SYNC
  device_.expect("605#2F001A0000000000", {"585#60001A0000000000"});  // 2. clear the mapping
  device_.expect("605#23001A0110004160", {"585#60001A0100000000"});  // 3. 0x6041/0, 16 bits
  device_.expect("605#23001A0220006460", {"585#60001A0200000000"});  //    0x6064/0, 32 bits
  device_.expect("605#2F001A0002000000", {"585#60001A0000000000"});  // 4. two entries
  device_.expect("605#2300180185010040", {"585#6000180100000000"});  // 5. valid, no RTR
  master_.configureTpdo(5, tpdo);
  expectScriptDone();
}

TEST_F(MasterGoldenTest, RpdoConfigurationKeepsBit30Clear) {
  canopen::PdoConfig rpdo;
  rpdo.number = 1;
  rpdo.transmission_type = 1;
  rpdo.mapping = {{0x6040, 0, 16}, {0x60C1, 1, 32}};
  device_.expect("605#2300140105020080", {"585#6000140100000000"});  // 0x80000205
  device_.expect("605#2F00140201000000", {"585#6000140200000000"});
  device_.expect("605#2F00160000000000", {"585#6000160000000000"});
  device_.expect("605#2300160110004060", {"585#6000160100000000"});  // 0x6040/0, 16 bits
  device_.expect("605#230016022001C160", {"585#6000160200000000"});  // 0x60C1/1, 32 bits
  device_.expect("605#2F00160002000000", {"585#6000160000000000"});
  device_.expect("605#2300140105020000", {"585#6000140100000000"});  // 0x00000205
  master_.configureRpdo(5, rpdo);
  expectScriptDone();
}

TEST_F(MasterGoldenTest, LateAnswerToATimedOutRequestIsNotTakenForTheNextOne) {
  master_.setSdoTimeout(milliseconds(100));
  // The device answers nothing to the first download (0x1017) and the master gives up with
  // an abort "SDO protocol timed out" (0x05040000). The answer comes late, when the master
  // already writes 0x6060: it must not be taken for that one, whose true answer is an abort.
  device_.expect("605#2B17100064000000", {});
  device_.expect("605#8017100000000405", {});
  device_.expect("605#2F60600007000000",
                 {"585#6017100000000000", "585#8060600030000906"});  // late, then the true one
  try {
    master_.downloadValue(5, 0x1017, 0, 100, 2);
    FAIL() << "no timeout";
  } catch (const SdoError& e) {
    EXPECT_EQ(e.abort_code, 0x05040000u);
  }
  try {
    master_.downloadValue(5, 0x6060, 0, 7, 1);
    FAIL() << "the late confirmation of 0x1017 was taken for 0x6060";
  } catch (const SdoError& e) {
    EXPECT_EQ(e.abort_code, 0x06090030u) << e.what();
    EXPECT_EQ(e.index, 0x6060);
  }
  EXPECT_EQ(master_.stats().sdo_stray, 1u);
  expectScriptDone();
}

TEST_F(MasterGoldenTest, LateUploadAnswerAndAnAbortOfAnotherObjectAreIgnored) {
  master_.setSdoTimeout(milliseconds(100));
  device_.expect("605#4000100000000000", {});
  device_.expect("605#8000100000000405", {});
  device_.expect("605#4018100400000000",
                 {"585#4300100092010200", "585#8099100000000206", "585#43181004D2040000"});
  EXPECT_THROW(master_.uploadUnsigned(5, 0x1000, 0), SdoError);
  EXPECT_EQ(master_.uploadUnsigned(5, 0x1018, 4), 1234u);
  EXPECT_EQ(master_.stats().sdo_stray, 2u);
  expectScriptDone();
}

TEST_F(MasterGoldenTest, HeartbeatStatesAndBootUpBecomeEvents) {
  std::mutex m;
  std::vector<MasterEvent> events;
  master_.onEvent([&](const MasterEvent& e) {
    std::lock_guard<std::mutex> lock(m);
    events.push_back(e);
  });
  for (const char* hb : {"705#00", "705#7F", "705#05", "705#05", "705#7F", "705#04", "705#00"}) {
    bus_->deliver(frame(hb), -1);
  }
  ASSERT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> lock(m);
    return events.size() >= 5;
  }));
  std::lock_guard<std::mutex> lock(m);
  using T = MasterEvent::Type;
  ASSERT_EQ(events.size(), 5u);
  EXPECT_EQ(events[0].type, T::kBootUp);  // 00: boot-up, now pre-operational
  EXPECT_EQ(events[1].type, T::kNmtStateChanged);
  EXPECT_EQ(events[1].nmt_state, NmtState::kOperational);  // the repeated 05 is no change
  EXPECT_EQ(events[2].nmt_state, NmtState::kPreOperational);
  EXPECT_EQ(events[2].nmt_previous, NmtState::kOperational);
  EXPECT_EQ(events[3].nmt_state, NmtState::kStopped);
  EXPECT_EQ(events[4].type, T::kBootUp);
  EXPECT_EQ(events[4].nmt_previous, NmtState::kStopped);
  EXPECT_NE(events[4].text.find("boot-up"), std::string::npos) << events[4].text;
  EXPECT_EQ(master_.nmtState(5), NmtState::kPreOperational);
}

// --- The simulated drive against scripted requests ------------------------------------------

TEST_F(DriveGoldenTest, BootUpMessageHeartbeatAndNmtStates) {
  drive_.reboot();
  auto boot = next(milliseconds(2000), false);
  ASSERT_TRUE(boot.has_value());
  EXPECT_EQ(toString(*boot), "705#00");                      // boot-up: state 0
  exchange("605#2B17100032000000", "585#6017100000000000");  // heartbeat every 50 ms
  EXPECT_EQ(nextHeartbeat(), "705#7F");                      // pre-operational
  bus_->deliver(frame("000#0105"), id_);                     // start node 5
  EXPECT_EQ(heartbeatOtherThan("705#7F"), "705#05");         // operational
  bus_->deliver(frame("000#0205"), id_);                     // stop
  EXPECT_EQ(heartbeatOtherThan("705#05"), "705#04");         // stopped
  bus_->deliver(frame("000#8000"), id_);                     // all nodes to pre-operational
  EXPECT_EQ(heartbeatOtherThan("705#04"), "705#7F");
  drive_.enterPreOperational();           // no change, still 7F
  bus_->deliver(frame("000#8105"), id_);  // reset node: boot-up, and 0x1017 back to 0
  EXPECT_EQ(heartbeatOtherThan("705#7F"), "705#00");
}

TEST_F(DriveGoldenTest, SdoUploadsDownloadsAndAborts) {
  exchange("605#4000100000000000", "585#4300100092010200");  // device type 0x00020192
  exchange("605#4017100000000000", "585#4B17100000000000");  // heartbeat time, 2 bytes
  exchange("605#2B17100000000000", "585#6017100000000000");
  exchange("605#4000200100000000", "585#8000200111000906");  // 0x2000 has no sub 1
  exchange("605#4000300000000000", "585#8000300000000206");  // no object 0x3000
  exchange("605#2300100000000000", "585#8000100002000106");  // 0x1000 is read-only
  exchange("605#2317100000000000", "585#8017100012000706");  // 4 bytes to a 2-byte object
  exchange("605#2F60600009000000", "585#8060600030000906");  // mode 9: value range
  exchange("605#4061600000000000", "585#4F61600000000000");  // mode display 0
}

TEST_F(DriveGoldenTest, ExpeditedDownloadWithoutSizeTakesTheObjectsSize) {
  // CiA 301: e = 1, s = 0 leaves the size unspecified; four data bytes come, the object's
  // own size (2 bytes for 0x1017, 1 for 0x6060) counts.
  exchange("605#2217100064000000", "585#6017100000000000");
  exchange("605#4017100000000000", "585#4B17100064000000");
  exchange("605#2260600003000000", "585#6060600000000000");
  exchange("605#4060600000000000", "585#4F60600003000000");
}

TEST_F(DriveGoldenTest, SegmentedUploadOfTheDeviceName) {
  // "PowerBall ERB (simulated)": 25 bytes in segments of 7, 7, 7 and 4 (n = 3, c = 1).
  exchange("605#4008100000000000", "585#4108100019000000");
  exchange("605#6000000000000000", "585#00506F7765724261");
  exchange("605#7000000000000000", "585#106C6C2045524220");
  exchange("605#6000000000000000", "585#002873696D756C61");
  exchange("605#7000000000000000", "585#1774656429000000");
  // A segment request with no transfer open: command specifier not valid (0x05040001).
  exchange("605#6000000000000000", "585#8000000001000405");
}

TEST_F(DriveGoldenTest, SegmentedDownloadToADomainThenUploadIt) {
  exchange("605#210020000A000000", "585#6000200000000000");
  exchange("605#0000010203040506", "585#2000000000000000");
  exchange("605#1907080900000000", "585#3000000000000000");  // toggle 1, 3 bytes, last
  exchange("605#4000200000000000", "585#410020000A000000");
  exchange("605#6000000000000000", "585#0000010203040506");
  exchange("605#7000000000000000", "585#1907080900000000");
}

TEST_F(DriveGoldenTest, SegmentWithTheWrongToggleIsAborted) {
  exchange("605#210020000A000000", "585#6000200000000000");
  exchange("605#1000010203040506", "585#8000200000000305");  // toggle 1 first: 0x05030000
}

TEST_F(DriveGoldenTest, Cia402StateMachineOverSdo) {
  // Quick stop option 6: stay in Quick stop active.
  exchange("605#2B5A600006000000", "585#605A600000000000");
  const auto statusword = [&]() -> uint16_t {
    bus_->deliver(frame("605#4041600000000000"), id_);
    const auto got = next();
    EXPECT_TRUE(got.has_value());
    if (!got) return 0xFFFF;
    EXPECT_EQ(got->data[0], 0x4B) << toString(*got);
    EXPECT_EQ(got->data[1], 0x41);
    EXPECT_EQ(got->data[2], 0x60);
    return uint16_t(got->data[4] | got->data[5] << 8);
  };
  // CiA 402 statusword state bits (mask 0x6F): Switch on disabled x1xx 0000 (0x40), Ready to
  // switch on x01x 0001 (0x21), Switched on x01x 0011 (0x23), Operation enabled x01x 0111
  // (0x27), Quick stop active x00x 0111 (0x07).
  EXPECT_EQ(statusword() & 0x4F, 0x40);
  exchange("605#2B40600006000000", "585#6040600000000000");  // shutdown (2)
  EXPECT_EQ(statusword() & 0x6F, 0x21);
  exchange("605#2B40600007000000", "585#6040600000000000");  // switch on (3)
  EXPECT_EQ(statusword() & 0x6F, 0x23);
  exchange("605#2B4060000F000000", "585#6040600000000000");  // enable operation (4)
  EXPECT_EQ(statusword() & 0x6F, 0x27);
  exchange("605#2B40600002000000", "585#6040600000000000");  // quick stop (11)
  EXPECT_EQ(statusword() & 0x6F, 0x07);
  exchange("605#2B40600000000000", "585#6040600000000000");  // disable voltage (12)
  EXPECT_EQ(statusword() & 0x4F, 0x40);
}

TEST_F(DriveGoldenTest, RemoteRequestsOnlyWhereTheCobIdAllowsThem) {
  exchange("605#4000180100000000", "585#4300180185010040");  // TPDO1 0x185, no RTR (bit 30)
  // Operational: the event-driven TPDO1 (statusword 0x0240, Switch on disabled) sends at once.
  exchange("000#0105", "185#4002");
  noAnswer("185#R");                                         // RTR not allowed
  exchange("605#2300180185010000", "585#6000180100000000");  // RTR allowed
  exchange("185#R", "185#4002");  // answered with the statusword (Switch on disabled)
  noAnswer("285#R");              // TPDO2 is not valid
}

TEST(SimulatedVelocityDrive, HasNoInterpolatedPositionObjects) {
  auto bus = std::make_shared<VirtualBus>("velocity_only");
  VirtualTransport transport(bus);
  CanopenMaster master(transport);
  SimDriveOptions options;
  options.interpolated_position = false;
  SimCia402Drive drive(bus, 1, options);
  master.start();
  drive.powerOn();
  ASSERT_TRUE(master.waitForBootUp(1, milliseconds(2000)));
  EXPECT_EQ(master.uploadUnsigned(1, 0x6502, 0), 0x05u);  // profile position and velocity
  try {
    master.downloadValue(1, 0x60C2, 1, 20, 1);
    FAIL() << "0x60C2 written to a velocity drive";
  } catch (const SdoError& e) {
    EXPECT_EQ(e.abort_code, canopen::abort_code::kNoObject);
  }
  try {
    master.downloadValue(1, 0x6060, 0, 7, 1);
    FAIL() << "interpolated position mode accepted";
  } catch (const SdoError& e) {
    EXPECT_EQ(e.abort_code, canopen::abort_code::kValueRange);
  }
  master.downloadValue(1, 0x6060, 0, 3, 1);  // profile velocity
  EXPECT_EQ(master.uploadSigned(1, 0x6060, 0), 3);
  master.stop();
}
