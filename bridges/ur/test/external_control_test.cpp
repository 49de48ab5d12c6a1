// External Control messages, byte-exact against the documented layouts.
#include "harc/ur/external_control.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace harc::ur::ec;

namespace {
std::vector<int32_t> words(const uint8_t* b, size_t n) {
  std::vector<int32_t> out;
  for (size_t i = 0; i < n; i += 4)
    out.push_back(static_cast<int32_t>((uint32_t(b[i]) << 24) | (uint32_t(b[i + 1]) << 16) |
                                       (uint32_t(b[i + 2]) << 8) | uint32_t(b[i + 3])));
  return out;
}
}  // namespace

TEST(FixedPoint, RoundsAndRejectsUnrepresentable) {
  EXPECT_EQ(to_fixed(1.5), 1500000);
  EXPECT_EQ(to_fixed(-0.0000014), -1);
  EXPECT_EQ(to_fixed(2147.483647), 2147483647);
  EXPECT_FALSE(to_fixed(2147.5));
  EXPECT_FALSE(to_fixed(std::nan("")));
  EXPECT_FALSE(to_fixed(std::numeric_limits<double>::infinity()));
  EXPECT_DOUBLE_EQ(from_fixed(-3141593), -3.141593);
}

TEST(Reverse, ServojMessageBytes) {
  auto m = make_joint_message(ControlMode::kServoj, {0.1, -0.2, 0.3, -1.0, 0.0, 3.14159}, 20);
  ASSERT_TRUE(m);
  const auto b = encode(*m);
  const std::vector<uint8_t> head = {0, 0, 0, 20, 0x00, 0x01, 0x86, 0xA0};  // 20 ms, 100000
  EXPECT_TRUE(std::equal(head.begin(), head.end(), b.begin()));
  EXPECT_EQ(words(b.data(), b.size()),
            (std::vector<int32_t>{20, 100000, -200000, 300000, -1000000, 0, 3141590, 1}));
  const auto back = decode_reverse(b.data());
  EXPECT_EQ(back.mode, ControlMode::kServoj);
  EXPECT_EQ(back.words[5], 3141590);
  EXPECT_FALSE(make_joint_message(ControlMode::kServoj, {0, 0, std::nan(""), 0, 0, 0}, 20));
}

TEST(Reverse, TrajectoryControlAndModes) {
  const auto b = encode(make_trajectory_control(TrajectoryAction::kStart, 12, 20));
  EXPECT_EQ(words(b.data(), b.size()), (std::vector<int32_t>{20, 1, 12, 0, 0, 0, 0, 3}));
  const auto c = encode(make_trajectory_control(TrajectoryAction::kCancel, 0, 20));
  EXPECT_EQ(words(c.data(), c.size()), (std::vector<int32_t>{20, -1, 0, 0, 0, 0, 0, 3}));
  const auto s = encode(make_mode_message(ControlMode::kStopped, 20));
  EXPECT_EQ(std::vector<uint8_t>(s.end() - 4, s.end()),
            (std::vector<uint8_t>{0xFF, 0xFF, 0xFF, 0xFE}));
}

TEST(TrajectoryPointCodec, TwentyOneWords) {
  TrajectoryPoint p;
  p.positions = {1, 2, 3, 4, 5, 6};
  p.velocities = {0.1, 0, 0, 0, 0, -0.1};
  p.accelerations = {};
  p.duration = 0.5;
  auto b = encode(p);
  ASSERT_TRUE(b);
  EXPECT_EQ(words(b->data(), b->size()),
            (std::vector<int32_t>{1000000, 2000000, 3000000, 4000000, 5000000, 6000000, 100000,
                                  0,       0,       0,       0,       -100000, 0,       0,
                                  0,       0,       0,       0,       500000,  1,       51}));
  p.motion = MotionType::kMoveJ;
  p.blend_radius = 0.01;
  b = encode(p);
  ASSERT_TRUE(b);
  EXPECT_EQ(words(b->data(), b->size())[19], 10000);
  EXPECT_EQ(words(b->data(), b->size())[20], 0);
  p.duration = -1;
  EXPECT_FALSE(encode(p));
  p.duration = 1;
  p.velocities[2] = std::nan("");
  EXPECT_FALSE(encode(p));
}

TEST(ScriptCommandCodec, PayloadAndZeroFt) {
  auto c = make_set_payload(1.25, {0.0, 0.01, 0.05});
  ASSERT_TRUE(c);
  auto b = encode(*c);
  auto w = words(b.data(), b.size());
  ASSERT_EQ(w.size(), 28u);
  EXPECT_EQ(std::vector<int32_t>(w.begin(), w.begin() + 5),
            (std::vector<int32_t>{1, 1250000, 0, 10000, 50000}));
  EXPECT_EQ(words(encode(make_zero_ft_sensor()).data(), 112), std::vector<int32_t>(28, 0));
  EXPECT_FALSE(make_set_payload(-1, {0, 0, 0}));
}
