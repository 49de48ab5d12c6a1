#include "harc/can/zmq_protocol.hpp"

#include <gtest/gtest.h>

namespace harc::can::zmq_protocol {
namespace {

TEST(ZmqProtocol, ParsesEveryRequest) {
  std::string err;
  EXPECT_EQ(parse_request("enable", err)->kind, Request::Kind::kEnable);
  EXPECT_EQ(parse_request("disable", err)->kind, Request::Kind::kDisable);
  EXPECT_EQ(parse_request("fault_reset", err)->kind, Request::Kind::kFaultReset);
  EXPECT_EQ(parse_request("  state  ", err)->kind, Request::Kind::kState);
  const auto t = parse_request("torque 0.25 -1e-1", err);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->kind, Request::Kind::kTorque);
  EXPECT_DOUBLE_EQ(t->tau_right, 0.25);
  EXPECT_DOUBLE_EQ(t->tau_left, -0.1);
}

TEST(ZmqProtocol, RejectsMalformedRequestsWithReasons) {
  std::string err;
  EXPECT_FALSE(parse_request("", err));
  EXPECT_EQ(err, "empty request");
  EXPECT_FALSE(parse_request("steer 1 2", err));
  EXPECT_NE(err.find("unknown request 'steer'"), std::string::npos);
  EXPECT_FALSE(parse_request("torque 0.1", err));
  EXPECT_NE(err.find("usage"), std::string::npos);
  EXPECT_FALSE(parse_request("torque 0.1 0.2 0.3", err));
  EXPECT_FALSE(parse_request("torque 0.1 abc", err));
  EXPECT_NE(err.find("must be numbers"), std::string::npos);
  EXPECT_FALSE(parse_request("torque nan 0", err));
  EXPECT_NE(err.find("finite"), std::string::npos);
  EXPECT_FALSE(parse_request("torque inf 0", err));
  EXPECT_FALSE(parse_request("enable now", err));
}

TEST(ZmqProtocol, FormatsWheelState) {
  WheelValues w;
  w.stamp = Duration(1'500'000'000);
  w.alpha = {0.1, -0.2};
  w.ticks = {42, -7};
  w.drive_state = {DriveState::kOperationEnabled, DriveState::kFault};
  w.enabled = true;
  const std::string s = format_wheel_state(w);
  EXPECT_NE(s.find("stamp=1.500000000"), std::string::npos) << s;
  EXPECT_NE(s.find("alpha_right=0.100000 alpha_left=-0.200000"), std::string::npos) << s;
  EXPECT_NE(s.find("ticks_right=42 ticks_left=-7"), std::string::npos) << s;
  EXPECT_NE(s.find("drive_state_right=5 drive_state_left=8 enabled=1"), std::string::npos) << s;
}

}  // namespace
}  // namespace harc::can::zmq_protocol
