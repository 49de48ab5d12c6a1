// Primary interface parsing against packets built by hand from the documented layout.
#include "harc/ur/primary_codec.hpp"

#include <gtest/gtest.h>

#include "harc/ur/byte_io.hpp"

using namespace harc::ur;
using namespace harc::ur::primary;

namespace {

std::vector<uint8_t> packet(uint8_t type, const std::vector<uint8_t>& body) {
  ByteWriter w;
  w.i32(static_cast<int32_t>(body.size() + 5));
  w.u8(type);
  w.bytes(body.data(), body.size());
  return w.take();
}

std::vector<uint8_t> sub(uint8_t subtype, const std::vector<uint8_t>& body) {
  ByteWriter w;
  w.u32(static_cast<uint32_t>(body.size() + 5));
  w.u8(subtype);
  w.bytes(body.data(), body.size());
  return w.take();
}

std::vector<uint8_t> robot_mode_body(uint8_t mode, bool protective) {
  ByteWriter w;
  w.u64(123456);
  for (bool b : {true, true, true, false, protective, true, false}) w.u8(b);
  w.u8(mode);
  w.u8(0);
  w.f64(1.0);
  w.f64(0.5);
  w.f64(1.0);
  w.u8(0);  // e-Series reserved byte: longer sub-packages are accepted
  return w.take();
}

Frame frame_of(const std::vector<uint8_t>& b) {
  Frame f;
  size_t used = 0;
  EXPECT_EQ(next_frame(b.data(), b.size(), &f, &used), Status::kOk);
  EXPECT_EQ(used, b.size());
  return f;
}

}  // namespace

TEST(PrimaryFraming, SizeLimits) {
  Frame f;
  size_t used = 0;
  const std::vector<uint8_t> too_small = {0, 0, 0, 4, 16};
  EXPECT_EQ(next_frame(too_small.data(), too_small.size(), &f, &used), Status::kMalformed);
  const std::vector<uint8_t> negative = {0xFF, 0xFF, 0xFF, 0xFF, 16};
  EXPECT_EQ(next_frame(negative.data(), negative.size(), &f, &used), Status::kMalformed);
  const std::vector<uint8_t> huge = {0, 0x10, 0, 1, 16};
  EXPECT_EQ(next_frame(huge.data(), huge.size(), &f, &used), Status::kMalformed);
  const std::vector<uint8_t> partial = {0, 0, 0, 9, 16, 1};
  EXPECT_EQ(next_frame(partial.data(), partial.size(), &f, &used), Status::kIncomplete);
}

TEST(PrimaryRobotState, ParsesModeJointsCartesianAndSkipsOthers) {
  ByteWriter joints;
  for (int j = 0; j < 6; ++j) {
    joints.f64(0.1 * j);
    joints.f64(0.2 * j);
    joints.f64(-0.1 * j);
    joints.f32(1.5f);
    joints.f32(48.0f);
    joints.f32(30.0f);
    joints.f32(35.0f);
    joints.u8(253);
  }
  ByteWriter cart;
  for (int i = 0; i < 12; ++i) cart.f64(i * 0.01);
  std::vector<uint8_t> body;
  for (const auto& s : {sub(0, robot_mode_body(7, true)), sub(1, joints.take()), sub(3, {1, 2, 3}),
                        sub(4, cart.take())})
    body.insert(body.end(), s.begin(), s.end());
  const auto pkt = packet(kRobotState, body);

  RobotState st;
  ASSERT_EQ(parse_robot_state(frame_of(pkt), &st), Status::kOk);
  ASSERT_TRUE(st.mode && st.joints && st.cartesian);
  EXPECT_EQ(st.mode->timestamp, 123456u);
  EXPECT_TRUE(st.mode->protective_stopped);
  EXPECT_FALSE(st.mode->emergency_stopped);
  EXPECT_TRUE(st.mode->program_running);
  EXPECT_EQ(st.mode->robot_mode, 7);
  EXPECT_DOUBLE_EQ(st.mode->speed_scaling, 0.5);
  EXPECT_DOUBLE_EQ((*st.joints)[3].q_actual, 0.1 * 3);
  EXPECT_DOUBLE_EQ((*st.joints)[5].qd_actual, -0.1 * 5);
  EXPECT_FLOAT_EQ((*st.joints)[0].v_actual, 48.0f);
  EXPECT_EQ((*st.joints)[2].joint_mode, 253);
  EXPECT_DOUBLE_EQ(st.cartesian->tcp[2], 0.02);
  EXPECT_DOUBLE_EQ(st.cartesian->tcp_offset[0], 0.06);
  EXPECT_EQ(st.skipped_subpackages, 1);
}

TEST(PrimaryRobotState, TruncatedSubPackagesRejected) {
  auto short_mode = robot_mode_body(7, false);
  short_mode.resize(20);
  RobotState st;
  EXPECT_EQ(parse_robot_state(frame_of(packet(kRobotState, sub(0, short_mode))), &st),
            Status::kTruncated);
  // sub-package size pointing past the packet
  auto s = sub(0, robot_mode_body(7, false));
  s[3] = 0xFF;
  EXPECT_EQ(parse_robot_state(frame_of(packet(kRobotState, s)), &st), Status::kTruncated);
  // sub-package size smaller than its own header
  EXPECT_EQ(parse_robot_state(frame_of(packet(kRobotState, {0, 0, 0, 2, 0})), &st),
            Status::kTruncated);
  EXPECT_EQ(parse_robot_state(frame_of(packet(kRobotMessage, {})), &st), Status::kUnknownType);
}

TEST(PrimaryRobotMessage, VersionMessage) {
  ByteWriter w;
  w.u64(42);
  w.i8(-2);
  w.u8(kVersionMessage);
  w.i8(5);
  w.bytes("URSim");
  w.u8(5);
  w.u8(15);
  w.i32(1);
  w.i32(1234);
  w.bytes("10-12-2026, 11:00:00");
  RobotMessage m;
  ASSERT_EQ(parse_robot_message(frame_of(packet(kRobotMessage, w.take())), &m), Status::kOk);
  ASSERT_TRUE(m.version.has_value());
  EXPECT_EQ(m.timestamp, 42u);
  EXPECT_EQ(m.source, -2);
  EXPECT_EQ(m.version->project_name, "URSim");
  EXPECT_EQ(m.version->major, 5);
  EXPECT_EQ(m.version->minor, 15);
  EXPECT_EQ(m.version->bugfix, 1);
  EXPECT_EQ(m.version->build, 1234);
  EXPECT_EQ(m.version->build_date, "10-12-2026, 11:00:00");
}

TEST(PrimaryRobotMessage, TextAndTruncation) {
  ByteWriter w;
  w.u64(1);
  w.i8(0);
  w.u8(kTextMessage);
  w.bytes("hello");
  RobotMessage m;
  ASSERT_EQ(parse_robot_message(frame_of(packet(kRobotMessage, w.take())), &m), Status::kOk);
  EXPECT_EQ(m.text, "hello");
  EXPECT_FALSE(m.version);

  ByteWriter v;
  v.u64(1);
  v.i8(0);
  v.u8(kVersionMessage);
  v.i8(30);  // project name longer than the packet
  v.bytes("UR");
  EXPECT_EQ(parse_robot_message(frame_of(packet(kRobotMessage, v.take())), &m), Status::kTruncated);
  EXPECT_EQ(parse_robot_message(frame_of(packet(kRobotMessage, {1, 2, 3})), &m),
            Status::kTruncated);
}
