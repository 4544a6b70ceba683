// typedParam, numberParam and integerParam against a real rosmaster: values of the wrong type,
// NaN, infinities, numbers out of range or not whole are refused naming the parameter; an
// unset parameter gives the fallback.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "shoring_common/ros_param.h"

namespace {

using shoring_common::integerParam;
using shoring_common::numberParam;

// The message of the std::invalid_argument that `read` throws ("" if none is thrown).
template <class F>
std::string refusal(F read) {
  try {
    read();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

class RosParam : public testing::Test {
 protected:
  void TearDown() override {
    for (const char* name : {"rate", "count", "port"}) pnh_.deleteParam(name);
  }
  ros::NodeHandle pnh_{"~"};
};

TEST_F(RosParam, NumberInRangeIsReadAndAnIntegerIsANumber) {
  pnh_.setParam("rate", 12.5);
  pnh_.setParam("count", 3);
  EXPECT_EQ(numberParam(pnh_, "rate", 1.0, 0.1, 100.0), 12.5);
  EXPECT_EQ(numberParam(pnh_, "count", 1.0, 0.0, 10.0), 3.0);
  // the bounds belong to the range
  EXPECT_EQ(numberParam(pnh_, "rate", 1.0, 12.5, 12.5), 12.5);
}

TEST_F(RosParam, UnsetNumberIsTheFallback) {
  EXPECT_EQ(numberParam(pnh_, "missing", 2.5, 0.0, 10.0), 2.5);
  EXPECT_EQ(integerParam<int>(pnh_, "missing", 7, 0, 10), 7);
}

TEST_F(RosParam, NotFiniteOrOutOfRangeIsRefusedNamingTheParameterAndTheRange) {
  const std::string name = pnh_.resolveName("rate");
  pnh_.setParam("rate", std::nan(""));
  EXPECT_EQ(refusal([&] { numberParam(pnh_, "rate", 1.0, 0.1, 100.0); }),
            name + " is nan: give a finite number in [0.1, 100]");
  pnh_.setParam("rate", std::numeric_limits<double>::infinity());
  EXPECT_EQ(refusal([&] { numberParam(pnh_, "rate", 1.0, 0.1, 100.0); }),
            name + " is inf: give a finite number in [0.1, 100]");
  pnh_.setParam("rate", -std::numeric_limits<double>::infinity());
  EXPECT_EQ(refusal([&] { numberParam(pnh_, "rate", 1.0, -1e300, 100.0); }),
            name + " is -inf: give a finite number in [-1e+300, 100]");
  pnh_.setParam("rate", 0.05);
  EXPECT_EQ(refusal([&] { numberParam(pnh_, "rate", 1.0, 0.1, 100.0); }),
            name + " is 0.05: give a finite number in [0.1, 100]");
  pnh_.setParam("rate", 100.5);
  EXPECT_EQ(refusal([&] { numberParam(pnh_, "rate", 1.0, 0.1, 100.0); }),
            name + " is 100.5: give a finite number in [0.1, 100]");
  // a fallback out of range is refused as well (a range that depends on another parameter)
  EXPECT_NE(refusal([&] { numberParam(pnh_, "missing", 30.0, 60.0, 100.0); }), "");
}

TEST_F(RosParam, WrongTypeIsRefusedNotTakenForTheFallback) {
  const std::string name = pnh_.resolveName("rate");
  pnh_.setParam("rate", std::string("fast"));
  EXPECT_EQ(refusal([&] { numberParam(pnh_, "rate", 1.0, 0.0, 10.0); }),
            name + " must be a number");
  EXPECT_EQ(refusal([&] { integerParam<int>(pnh_, "rate", 1, 0, 10); }),
            name + " must be a number");
  pnh_.setParam("rate", true);
  EXPECT_EQ(refusal([&] { numberParam(pnh_, "rate", 1.0, 0.0, 10.0); }),
            name + " must be a number");
  pnh_.setParam("rate", std::vector<double>{1.0, 2.0});
  EXPECT_EQ(refusal([&] { numberParam(pnh_, "rate", 1.0, 0.0, 10.0); }),
            name + " must be a number");
}

TEST_F(RosParam, IntegerMustBeWholeAndInRangeBeforeItIsNarrowed) {
  const std::string name = pnh_.resolveName("port");
  pnh_.setParam("port", 2111);
  EXPECT_EQ(integerParam<uint16_t>(pnh_, "port", 1, 1, 65535), 2111);
  pnh_.setParam("port", 2111.0);  // a whole number written as a double
  EXPECT_EQ(integerParam<uint16_t>(pnh_, "port", 1, 1, 65535), 2111);
  pnh_.setParam("port", 2111.7);  // roscpp's getParam(int&) would give 2112
  EXPECT_EQ(refusal([&] { integerParam<uint16_t>(pnh_, "port", 1, 1, 65535); }),
            name + " is 2111.7: give an integer in [1, 65535]");
  pnh_.setParam("port", 65536);  // one beyond uint16_t
  EXPECT_EQ(refusal([&] { integerParam<uint16_t>(pnh_, "port", 1, 1, 65535); }),
            name + " is 65536: give an integer in [1, 65535]");
  pnh_.setParam("port", std::nan(""));
  EXPECT_EQ(refusal([&] { integerParam<uint16_t>(pnh_, "port", 1, 1, 65535); }),
            name + " is nan: give an integer in [1, 65535]");
}

TEST_F(RosParam, IntegerBeyondTheTypesWidthIsRefusedNotWrapped) {
  const std::string name = pnh_.resolveName("count");
  const int most = std::numeric_limits<int>::max();
  pnh_.setParam("count", most);
  EXPECT_EQ(integerParam<int>(pnh_, "count", 0, 0, most), most);
  // XmlRpc's integers are 32 bits: a larger count arrives as a double
  pnh_.setParam("count", 1e10);
  EXPECT_EQ(refusal([&] { integerParam<int>(pnh_, "count", 0, 0, most); }),
            name + " is 1e+10: give an integer in [0, 2147483647]");
  pnh_.setParam("count", 4294967296.0);  // 2^32: would wrap to 0 as a uint32_t
  EXPECT_EQ(refusal([&] { integerParam<uint32_t>(pnh_, "count", 0, 0, 0xFFFFFFFFu); }),
            name + " is 4294967296: give an integer in [0, 4294967295]");
  pnh_.setParam("count", -1);  // would wrap to 65535 as a uint16_t
  EXPECT_EQ(refusal([&] { integerParam<uint16_t>(pnh_, "count", 0, 0, 65535); }),
            name + " is -1: give an integer in [0, 65535]");
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_ros_param");
  return RUN_ALL_TESTS();
}
