// Transports: frames and error frames, the virtual bus, candump logs, the SocketCAN socket.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>

#include "shoring_can_driver/bus_bridge.h"
#include "shoring_can_driver/candump_log.h"
#include "shoring_can_driver/socketcan_transport.h"
#include "shoring_can_driver/udp_bus_transport.h"
#include "shoring_can_driver/virtual_bus.h"

using namespace shoring_can_driver;
using std::chrono::milliseconds;

namespace {
std::string tempPath(const std::string& name) {
  return "/tmp/scd_" + std::to_string(getpid()) + "_" + name;
}
}  // namespace

TEST(CanFrame, FormatsLikeCanUtils) {
  EXPECT_EQ(toString(CanFrame(0x123, {0xDE, 0xAD, 0xBE, 0xEF})), "123#DEADBEEF");
  EXPECT_EQ(toString(CanFrame(0x80, {})), "080#");
  CanFrame ext(0x1ABCDEF0, {0x01});
  EXPECT_TRUE(ext.is_extended);
  EXPECT_EQ(toString(ext), "1ABCDEF0#01");
  CanFrame rtr(0x701, {});
  rtr.is_rtr = true;
  EXPECT_EQ(toString(rtr), "701#R");
  EXPECT_EQ(toString(makeErrorFrame(can_error::kBusOff)), "20000040#0000000000000000");
  EXPECT_THROW(CanFrame(0x1, {1, 2, 3, 4, 5, 6, 7, 8, 9}), std::invalid_argument);
}

TEST(CanFrame, ErrorFramesMoveTheBusState) {
  EXPECT_EQ(busStateAfterError(makeErrorFrame(can_error::kBusOff), BusState::kActive),
            BusState::kBusOff);
  EXPECT_EQ(busStateAfterError(makeErrorFrame(can_error::kController, can_error::kCtrlTxPassive),
                               BusState::kActive),
            BusState::kErrorPassive);
  EXPECT_EQ(busStateAfterError(makeErrorFrame(can_error::kRestarted), BusState::kBusOff),
            BusState::kActive);
  EXPECT_EQ(busStateAfterError(CanFrame(0x100, {}), BusState::kErrorPassive),
            BusState::kErrorPassive);
  EXPECT_NE(describeErrorFrame(makeErrorFrame(can_error::kBusOff)).find("bus-off"),
            std::string::npos);
  EXPECT_NE(describeErrorFrame(makeErrorFrame(can_error::kController, can_error::kCtrlRxPassive))
                .find("rx error-passive"),
            std::string::npos);
}

TEST(CanFrame, WorstCaseBitsOfAnEightByteStandardFrameAre135) {
  EXPECT_EQ(worstCaseFrameBits(CanFrame(0x181, {0, 0, 0, 0, 0, 0, 0, 0})), 135u);
  EXPECT_EQ(worstCaseFrameBits(CanFrame(0x080, {})), 55u);
}

TEST(VirtualBus, DeliversToEveryOtherAttachmentInOrder) {
  auto bus = std::make_shared<VirtualBus>("t1");
  VirtualTransport a(bus), b(bus), c(bus);
  a.open();
  b.open();
  c.open();
  ASSERT_TRUE(a.send(CanFrame(0x101, {1})));
  ASSERT_TRUE(a.send(CanFrame(0x102, {2})));
  CanFrame f;
  ASSERT_TRUE(b.receive(f, milliseconds(10)));
  EXPECT_EQ(f.id, 0x101u);
  ASSERT_TRUE(b.receive(f, milliseconds(10)));
  EXPECT_EQ(f.id, 0x102u);
  ASSERT_TRUE(c.receive(f, milliseconds(10)));
  EXPECT_FALSE(a.receive(f, milliseconds(1))) << "the sender does not hear itself";
  EXPECT_EQ(bus->framesDelivered(), 2u);
}

TEST(VirtualBus, FiltersDropFramesButNeverErrorFrames) {
  auto bus = std::make_shared<VirtualBus>("t2");
  VirtualTransport tx(bus), rx(bus);
  tx.open();
  rx.open();
  rx.setFilters({{0x180, 0x780}});  // TPDO1 of any node
  tx.send(CanFrame(0x185, {1}));
  tx.send(CanFrame(0x285, {2}));
  bus->injectError(makeErrorFrame(can_error::kBusOff));
  CanFrame f;
  ASSERT_TRUE(rx.receive(f, milliseconds(10)));
  EXPECT_EQ(f.id, 0x185u);
  ASSERT_TRUE(rx.receive(f, milliseconds(10)));
  EXPECT_TRUE(f.is_error);
  EXPECT_FALSE(rx.receive(f, milliseconds(1)));
}

TEST(VirtualBus, BusOffSilencesSendersUntilRecovered) {
  auto bus = std::make_shared<VirtualBus>("t3");
  VirtualTransport tx(bus), rx(bus);
  tx.open();
  rx.open();
  bus->injectError(makeErrorFrame(can_error::kBusOff));
  EXPECT_EQ(tx.state(), BusState::kBusOff);
  EXPECT_FALSE(tx.send(CanFrame(0x100, {})));
  tx.recover();
  EXPECT_EQ(tx.state(), BusState::kActive);
  EXPECT_TRUE(tx.send(CanFrame(0x100, {})));
}

TEST(VirtualBus, SameNameIsTheSameBus) {
  auto a = VirtualBus::get("shared_name");
  auto b = VirtualBus::get("shared_name");
  EXPECT_EQ(a.get(), b.get());
  EXPECT_NE(a.get(), VirtualBus::get("other_name").get());
}

TEST(CandumpLog, ParsesAndFormatsCanUtilsLines) {
  const LoggedFrame f = parseCandumpLine("(1436509052.249713) vcan0 123#DEADBEEF");
  EXPECT_DOUBLE_EQ(f.time_s, 1436509052.249713);
  EXPECT_EQ(f.interface, "vcan0");
  EXPECT_EQ(f.frame, CanFrame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}));
  EXPECT_EQ(formatCandumpLine(f), "(1436509052.249713) vcan0 123#DEADBEEF");
  const LoggedFrame ext = parseCandumpLine("(1.000000) can1 1F334455#1122");
  EXPECT_TRUE(ext.frame.is_extended);
  EXPECT_EQ(ext.frame.id, 0x1F334455u);
  const LoggedFrame rtr = parseCandumpLine("(2.5) can0 705#R");
  EXPECT_TRUE(rtr.frame.is_rtr);
  const LoggedFrame err = parseCandumpLine("(3.0) can0 20000040#0000000000000000");
  EXPECT_TRUE(err.frame.is_error);
  EXPECT_EQ(err.frame.id, can_error::kBusOff);
  EXPECT_EQ(parseCandumpLine("(0.1) can0 080#").frame.dlc, 0);
}

TEST(CandumpLog, ReadsTheDirectionColumnPythonCanWrites) {
  // Lines as python-can's CanutilsLogWriter writes them (python-can 4.6): " T" for a frame the
  // writer sent, " R" for one it received, also after a remote request and an empty frame.
  const std::string path = tempPath("python_can.log");
  std::ofstream(path) << "(1700000000.123456) can0 601#4000100000000000 T\n"
                         "(1700000000.124000) can0 581#4300100092010200 R\n"
                         "(1700000000.125000) can0 705#R R\n"
                         "(1700000000.126000) can0 1F334455#1122 R\n"
                         "(1700000000.127000) can0 080# R\n"
                         "(1700000000.128000) can0 20000040#0000000000000000\n";
  const auto frames = readCandumpLog(path);
  ASSERT_EQ(frames.size(), 6u);
  EXPECT_EQ(frames[0].direction, 'T');
  EXPECT_EQ(frames[0].frame, CanFrame(0x601, {0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(frames[1].direction, 'R');
  EXPECT_EQ(frames[1].frame, CanFrame(0x581, {0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00}));
  EXPECT_TRUE(frames[2].frame.is_rtr);
  EXPECT_EQ(frames[2].frame.id, 0x705u);
  EXPECT_EQ(frames[2].direction, 'R');
  EXPECT_TRUE(frames[3].frame.is_extended);
  EXPECT_EQ(frames[4].frame.dlc, 0);
  EXPECT_EQ(frames[5].direction, 0);
  EXPECT_TRUE(frames[5].frame.is_error);
  EXPECT_EQ(formatCandumpLine(frames[0]), "(1700000000.123456) can0 601#4000100000000000 T");
  // Replayed, both directions were on the bus.
  ReplayTransport replay(path, 0.0);
  replay.open();
  CanFrame f;
  int count = 0;
  while (replay.receive(f, milliseconds(10))) count++;
  EXPECT_EQ(count, 6);
  std::remove(path.c_str());
  EXPECT_THROW(parseCandumpLine("(1.0) can0 123#00 X"), std::invalid_argument);
  EXPECT_THROW(parseCandumpLine("(1.0) can0 123#00 R T"), std::invalid_argument);
}

TEST(CandumpLog, MalformedLinesNameTheProblem) {
  auto message = [](const std::string& line) {
    try {
      parseCandumpLine(line);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("123#00").find("expected"), std::string::npos);
  EXPECT_NE(message("(1.0) can0 12#00").find("3 or 8 hex digits"), std::string::npos);
  EXPECT_NE(message("(1.0) can0 123#0").find("odd number"), std::string::npos);
  EXPECT_NE(message("(1.0) can0 123#001122334455667788").find("more than 8"), std::string::npos);
  EXPECT_NE(message("(1.0) can0 123##1001122").find("CAN FD"), std::string::npos);
  EXPECT_NE(message("(1.0) can0 12G#00").find("not hexadecimal"), std::string::npos);
  EXPECT_NE(message("(x) can0 123#00").find("time stamp"), std::string::npos);
  const std::string path = tempPath("bad.log");
  std::ofstream(path) << "(1.0) can0 123#00\n(2.0) can0 ZZZ#00\n";
  try {
    readCandumpLog(path);
    FAIL() << "a bad line was accepted";
  } catch (const CanError& e) {
    EXPECT_NE(std::string(e.what()).find(":2:"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
  EXPECT_THROW(readCandumpLog("/nonexistent/x.log"), CanError);
}

TEST(CandumpLog, RecordingThenReplayGivesTheSameFramesInOrder) {
  const std::string path = tempPath("rec.log");
  auto bus = std::make_shared<VirtualBus>("rec");
  VirtualTransport peer(bus);
  peer.open();
  {
    RecordingTransport rec(std::make_unique<VirtualTransport>(bus), path);
    rec.open();
    rec.send(CanFrame(0x601, {0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}));
    peer.send(CanFrame(0x581, {0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00}));
    CanFrame f;
    ASSERT_TRUE(rec.receive(f, milliseconds(10)));
    rec.close();
  }
  // Each line says which way its frame went.
  const auto logged = readCandumpLog(path);
  ASSERT_EQ(logged.size(), 2u);
  EXPECT_EQ(logged[0].direction, 'T');
  EXPECT_EQ(logged[1].direction, 'R');
  ReplayTransport replay(path, 0.0);
  replay.open();
  EXPECT_FALSE(replay.canTransmit());
  CanFrame f;
  ASSERT_TRUE(replay.receive(f, milliseconds(10)));
  EXPECT_EQ(f.id, 0x601u);
  ASSERT_TRUE(replay.receive(f, milliseconds(10)));
  EXPECT_EQ(f, CanFrame(0x581, {0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00}));
  EXPECT_FALSE(replay.receive(f, milliseconds(1)));
  EXPECT_TRUE(replay.finished());
  std::remove(path.c_str());
}

TEST(CandumpLog, ReplayKeepsTheRecordedPacing) {
  std::vector<LoggedFrame> frames = {{10.0, "can0", CanFrame(0x80, {})},
                                     {10.1, "can0", CanFrame(0x80, {})}};
  ReplayTransport replay(frames, 1.0, "memory");
  replay.open();
  CanFrame f;
  const auto start = std::chrono::steady_clock::now();
  ASSERT_TRUE(replay.receive(f, milliseconds(50)));
  EXPECT_FALSE(replay.receive(f, milliseconds(20))) << "second frame is due only after 100 ms";
  ASSERT_TRUE(replay.receive(f, milliseconds(200)));
  EXPECT_GE(std::chrono::steady_clock::now() - start, milliseconds(95));
}

TEST(TransportFactory, MakesEachSchemeAndRejectsUnknownOnes) {
  EXPECT_EQ(makeTransport("virtual:arm")->name(), "virtual:arm");
  EXPECT_EQ(makeTransport("socketcan:can0")->name(), "socketcan:can0");
  const std::string path = tempPath("f.log");
  std::ofstream(path) << "(1.0) can0 080#\n";
  EXPECT_EQ(makeTransport("replay:" + path)->name(), "replay:" + path);
  std::remove(path.c_str());
  EXPECT_THROW(makeTransport("pcan:usb0"), CanError);
  EXPECT_THROW(makeTransport("can0"), CanError);
}

TEST(SocketCan, OpenSendReceiveOnVcan) {
  std::string reason;
  if (!SocketCanTransport::kernelSupportsCan(&reason)) {
    GTEST_SKIP() << "SocketCAN test skipped: " << reason;
  }
  SocketCanTransport a("vcan0"), b("vcan0");
  try {
    a.open();
    b.open();
  } catch (const CanError& e) {
    GTEST_SKIP() << "SocketCAN test skipped: no vcan0 interface (" << e.what()
                 << "); create it with: ip link add dev vcan0 type vcan && ip link set up vcan0";
  }
  b.setFilters({{0x123, 0x7FF}});
  ASSERT_TRUE(a.send(CanFrame(0x124, {9})));
  ASSERT_TRUE(a.send(CanFrame(0x123, {1, 2, 3})));
  CanFrame f;
  ASSERT_TRUE(b.receive(f, milliseconds(100)));
  EXPECT_EQ(f, CanFrame(0x123, {1, 2, 3}));
  a.recover();
  EXPECT_TRUE(a.isOpen());
}

TEST(SocketCan, MissingInterfaceIsAClearError) {
  SocketCanTransport t("nosuchcan7");
  try {
    t.open();
    FAIL() << "opened a missing interface";
  } catch (const CanError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(what.find("AF_CAN") != std::string::npos ||
                what.find("no such CAN interface") != std::string::npos)
        << what;
  }
}

TEST(UdpBus, ProcessesShareABusByPortAndName) {
  UdpBusTransport a(47923, "t1"), b(47923, "t1"), other_name(47923, "t2");
  a.open();
  b.open();
  other_name.open();
  ASSERT_TRUE(a.send(CanFrame(0x123, {1, 2, 3})));
  CanFrame ext(0x1ABCDE, {9});
  ASSERT_TRUE(a.send(ext));
  CanFrame f;
  ASSERT_TRUE(b.receive(f, milliseconds(200)));
  EXPECT_EQ(f, CanFrame(0x123, {1, 2, 3}));
  ASSERT_TRUE(b.receive(f, milliseconds(200)));
  EXPECT_EQ(f, ext);
  EXPECT_FALSE(a.receive(f, milliseconds(20))) << "the sender does not hear itself";
  EXPECT_FALSE(other_name.receive(f, milliseconds(20))) << "another bus name";
  b.setFilters({{0x200, 0x700}});
  a.send(CanFrame(0x123, {}));
  a.send(CanFrame(0x203, {7}));
  ASSERT_TRUE(b.receive(f, milliseconds(200)));
  EXPECT_EQ(f.id, 0x203u);
}

TEST(UdpBus, BadPortIsAClearError) {
  EXPECT_THROW(UdpBusTransport(80, "x"), CanError);
  EXPECT_THROW(makeTransport("udp:80/x"), CanError);
  EXPECT_THROW(makeTransport("udp:port/x"), CanError);
  EXPECT_EQ(makeTransport("udp:47924/arm")->name(), "udp:47924/arm");
}

TEST(BusBridge, SimulatorsOnAVirtualBusAnswerThroughAnotherTransport) {
  auto bus = std::make_shared<VirtualBus>("bridge_test");
  VirtualTransport device_side(bus);
  device_side.open();
  UdpBusTransport outside_a(47925, "bridge"), driver(47925, "bridge");
  driver.open();
  BusBridge bridge(bus, outside_a);
  bridge.start();
  ASSERT_TRUE(driver.send(CanFrame(0x603, {0x40, 0, 0x10, 0, 0, 0, 0, 0})));
  CanFrame f;
  ASSERT_TRUE(device_side.receive(f, milliseconds(200))) << "outside -> virtual";
  EXPECT_EQ(f.id, 0x603u);
  device_side.send(CanFrame(0x583, {0x43, 0, 0x10, 0, 0x92, 0x01, 0x02, 0x00}));
  ASSERT_TRUE(driver.receive(f, milliseconds(200))) << "virtual -> outside";
  EXPECT_EQ(f.id, 0x583u);
  bridge.stop();
}
