// WSG command set: packet framing, CRC-16, reassembly from CAN frames, and the gripper client
// against the simulated gripper (thesis 5.3.3: 60 N, open 110 mm, closed 50 mm).
#include <gtest/gtest.h>

#include <thread>

#include "shoring_can_driver/sim_runner.h"
#include "shoring_can_driver/sim_wsg_gripper.h"
#include "shoring_can_driver/virtual_bus.h"
#include "shoring_can_driver/wsg.h"

using namespace shoring_can_driver;
using namespace shoring_can_driver::wsg;

TEST(WsgCrc, Crc16CcittOfTheCheckString) {
  const std::string check = "123456789";
  EXPECT_EQ(crc16(reinterpret_cast<const uint8_t*>(check.data()), check.size()), 0x29B1);
  EXPECT_EQ(crc16(nullptr, 0), 0xFFFF);
}

TEST(WsgFraming, PacketLayoutIsPreambleIdSizePayloadCrc) {
  const auto bytes = encode({command::kHoming, {0x00}});
  ASSERT_EQ(bytes.size(), 9u);
  EXPECT_EQ(bytes[0], 0xAA);
  EXPECT_EQ(bytes[1], 0xAA);
  EXPECT_EQ(bytes[2], 0xAA);
  EXPECT_EQ(bytes[3], 0x20);
  EXPECT_EQ(bytes[4], 0x01);
  EXPECT_EQ(bytes[5], 0x00);
  EXPECT_EQ(bytes[6], 0x00);
  const uint16_t crc = crc16(bytes.data(), 7);
  EXPECT_EQ(bytes[7], uint8_t(crc));
  EXPECT_EQ(bytes[8], uint8_t(crc >> 8));
}

TEST(WsgFraming, SplitsIntoEightByteCanFramesAndReassembles) {
  Packet move{command::kPrePosition, {0x00}};
  appendFloat(move.payload, 110.0f);
  appendFloat(move.payload, 50.0f);
  const auto frames = toFrames(move, 0x300);
  ASSERT_EQ(frames.size(), 3u);  // 6 + 9 + 2 = 17 bytes
  EXPECT_EQ(frames[0].dlc, 8);
  EXPECT_EQ(frames[2].dlc, 1);
  PacketDecoder decoder;
  std::vector<Packet> got;
  const uint8_t garbage[] = {0x12, 0xAA, 0x34};
  decoder.feed(garbage, sizeof(garbage));
  for (const auto& f : frames) {
    for (auto& p : decoder.feed(f.data.data(), f.dlc)) got.push_back(p);
  }
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], move);
  EXPECT_FLOAT_EQ(readFloat(&got[0].payload[1]), 110.0f);
}

TEST(WsgFraming, BadCrcIsDroppedAndTheNextPacketStillDecodes) {
  auto bad = encode({command::kStop, {}});
  bad.back() ^= 0x01;
  const auto good = encode({command::kGetForce, {0, 0, 0}});
  PacketDecoder decoder;
  auto first = decoder.feed(bad.data(), bad.size());
  EXPECT_TRUE(first.empty());
  EXPECT_EQ(decoder.crcErrors(), 1u);
  EXPECT_NE(decoder.lastError().find("CRC"), std::string::npos);
  auto second = decoder.feed(good.data(), good.size());
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].id, command::kGetForce);
}

TEST(WsgStatus, NamesFollowTheCommandSet) {
  EXPECT_EQ(statusName(E_SUCCESS), "E_SUCCESS");
  EXPECT_EQ(statusName(E_CMD_PENDING), "E_CMD_PENDING");
  EXPECT_EQ(statusName(E_AXIS_BLOCKED), "E_AXIS_BLOCKED");
  EXPECT_EQ(statusName(999), "status 999");
}

namespace {
class GripperTest : public ::testing::Test {
 protected:
  GripperTest()
      : bus_(std::make_shared<VirtualBus>("gripper_test")),
        sim_(bus_, 0x300, 0x301),
        transport_(bus_),
        master_(transport_),
        gripper_(master_, 0x300, 0x301, fastLimits()) {
    runner_.add([this](auto now) { sim_.tick(now); });
    runner_.start();
    master_.start();
  }
  ~GripperTest() override {
    master_.stop();
    runner_.stop();
  }
  static GripperLimits fastLimits() {
    GripperLimits l;
    l.speed_mm_s = 400.0;
    return l;
  }
  std::shared_ptr<VirtualBus> bus_;
  SimWsgGripper sim_;
  SimulationRunner runner_;
  VirtualTransport transport_;
  CanopenMaster master_;
  WsgGripper gripper_;
};
}  // namespace

TEST_F(GripperTest, MotionBeforeHomingIsRefused) {
  try {
    gripper_.move(80.0, 50.0);
    FAIL() << "moved without homing";
  } catch (const WsgError& e) {
    EXPECT_EQ(e.status, E_NOT_INITIALIZED);
    EXPECT_NE(std::string(e.what()).find("move failed: E_NOT_INITIALIZED"), std::string::npos);
  }
}

TEST_F(GripperTest, FailedHomingsNameTheCauseAndALaterOneSucceeds) {
  sim_.failHomings(1, E_AXIS_BLOCKED);
  try {
    gripper_.homing();
    FAIL() << "homed although the fingers were blocked";
  } catch (const WsgError& e) {
    EXPECT_EQ(e.status, E_AXIS_BLOCKED);
    EXPECT_NE(std::string(e.what()).find("homing failed: E_AXIS_BLOCKED"), std::string::npos);
  }
  EXPECT_FALSE(sim_.homed());
  sim_.failHomings(1, E_TIMEOUT);  // no reply at all
  try {
    gripper_.homing(std::chrono::milliseconds(200));
    FAIL() << "homed without a reply";
  } catch (const WsgError& e) {
    EXPECT_EQ(e.status, E_TIMEOUT);
    EXPECT_NE(std::string(e.what()).find("no reply on the bus"), std::string::npos);
  }
  gripper_.homing();  // the faults are used up
  EXPECT_TRUE(sim_.homed());
}

TEST_F(GripperTest, OpenAndCloseWithoutAPartReachTheThesisWidths) {
  gripper_.homing();
  EXPECT_TRUE(sim_.homed());
  gripper_.open();
  EXPECT_NEAR(gripper_.openingWidthMm(), 110.0, 1e-3);
  EXPECT_FALSE(gripper_.close()) << "no part between the fingers";
  EXPECT_NEAR(sim_.widthMm(), 50.0, 1e-3);
  EXPECT_EQ(gripper_.graspingState(), GraspingState::kNoPartFound);
}

TEST_F(GripperTest, CloseOnABlockStopsAtTheForceLimit) {
  gripper_.homing();
  gripper_.open();
  sim_.setPart(80.0);  // an 8 cm block
  EXPECT_TRUE(gripper_.close());
  EXPECT_NEAR(gripper_.openingWidthMm(), 80.0, 1e-3);
  EXPECT_NEAR(gripper_.forceN(), 60.0, 1e-3) << "60 N limit of thesis 5.3.3";
  EXPECT_EQ(gripper_.graspingState(), GraspingState::kHolding);
  gripper_.open();  // release while holding
  EXPECT_NEAR(sim_.widthMm(), 110.0, 1e-3);
  EXPECT_EQ(gripper_.graspingState(), GraspingState::kIdle);
}

TEST_F(GripperTest, GraspWithALowerForceAndTheLimitIsEnforced) {
  gripper_.homing();
  sim_.setPart(70.0);
  EXPECT_TRUE(gripper_.graspWithForce(25.0));
  EXPECT_NEAR(sim_.forceN(), 25.0, 1e-3);
  EXPECT_THROW(gripper_.graspWithForce(75.0), WsgError) << "above the 60 N limit";
  EXPECT_THROW(gripper_.setForceLimit(-1.0), WsgError);
}

TEST_F(GripperTest, RangeErrorsAndLostReplies) {
  gripper_.homing();
  try {
    gripper_.move(150.0, 50.0);
    FAIL();
  } catch (const WsgError& e) {
    EXPECT_EQ(e.status, E_RANGE_ERROR);
  }
  const Reply unknown = gripper_.execute(0x7E, {}, std::chrono::milliseconds(200));
  EXPECT_EQ(unknown.status, E_CMD_UNKNOWN);
  const Reply bad_format =
      gripper_.execute(command::kGrasp, {1, 2}, std::chrono::milliseconds(200));
  EXPECT_EQ(bad_format.status, E_CMD_FORMAT_ERROR);
  WsgGripper nobody(master_, 0x310, 0x311);
  const Reply lost = nobody.execute(command::kStop, {}, std::chrono::milliseconds(50));
  EXPECT_EQ(lost.status, E_TIMEOUT);
}
