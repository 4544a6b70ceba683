#include <gtest/gtest.h>

#include "shoring_common/bus_uri.h"

using shoring_common::BusUri;
using shoring_common::BusUriError;
using Scheme = BusUri::Scheme;

TEST(BusUri, ParsesEachScheme) {
  const BusUri can = BusUri::parse("socketcan:can0");
  EXPECT_EQ(can.scheme, Scheme::kSocketCan);
  EXPECT_EQ(can.interface, "can0");
  const BusUri virt = BusUri::parse("virtual:arm");
  EXPECT_EQ(virt.scheme, Scheme::kVirtual);
  EXPECT_TRUE(virt.isVirtual());
  EXPECT_EQ(virt.name, "arm");
  const BusUri udp = BusUri::parse("udp:47311/arm_bus_1");
  EXPECT_EQ(udp.scheme, Scheme::kUdp);
  EXPECT_EQ(udp.port, 47311);
  EXPECT_EQ(udp.name, "arm_bus_1");
  const BusUri udp_unnamed = BusUri::parse("udp:1024");
  EXPECT_EQ(udp_unnamed.port, 1024);
  EXPECT_EQ(udp_unnamed.name, "");
  const BusUri replay = BusUri::parse("replay:/tmp/logs/arm run.log");
  EXPECT_EQ(replay.scheme, Scheme::kReplay);
  EXPECT_TRUE(replay.isReplay());
  EXPECT_EQ(replay.path, "/tmp/logs/arm run.log");  // a path keeps its spaces and colons
  EXPECT_EQ(BusUri::parse("replay:a:b").path, "a:b");
}

TEST(BusUri, RoundTripsThroughItsText) {
  for (const char* text : {"socketcan:vcan0", "virtual:gripper", "udp:65535/base", "udp:2000",
                           "replay:/var/log/can.log"}) {
    const BusUri uri = BusUri::parse(text);
    EXPECT_EQ(uri.str(), text);
    EXPECT_EQ(BusUri::parse(uri.str()), uri);
  }
  EXPECT_NE(BusUri::parse("virtual:a"), BusUri::parse("virtual:b"));
}

TEST(BusUri, RefusesBadTextNamingIt) {
  auto message = [](const std::string& text) {
    try {
      BusUri::parse(text);
    } catch (const BusUriError& e) {
      return std::string(e.what());
    }
    return std::string("(parsed)");
  };
  EXPECT_NE(message("can0").find("'can0': no scheme"), std::string::npos) << message("can0");
  EXPECT_NE(message("tcp:1").find("unknown scheme 'tcp'"), std::string::npos);
  EXPECT_NE(message("socketcan:").find("no interface"), std::string::npos);
  EXPECT_NE(message("socketcan:a_very_long_name0").find("15 characters"), std::string::npos);
  EXPECT_NE(message("socketcan:can 0").find("space"), std::string::npos);
  EXPECT_NE(message("virtual:").find("no bus name"), std::string::npos);
  for (const char* port : {"udp:80/x", "udp:port/x", "udp:70000", "udp:/x", "udp:", "udp:-1",
                           "udp:123456", "udp:1e4/x"}) {
    EXPECT_NE(message(port).find("1024..65535"), std::string::npos) << port;
  }
  EXPECT_NE(message("replay:").find("no log file"), std::string::npos);
  // Every message lists the accepted forms.
  EXPECT_NE(message("x:y").find("udp:PORT/NAME"), std::string::npos);
}
