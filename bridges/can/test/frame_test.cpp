#include "harc/can/frame.hpp"

#include <gtest/gtest.h>

namespace harc::can {
namespace {

TEST(CanFrame, RawIdRoundTripsFlags) {
  CanFrame f;
  f.set_raw_id(0x80000123u | kRtrFlag);
  EXPECT_TRUE(f.extended);
  EXPECT_TRUE(f.rtr);
  EXPECT_FALSE(f.error);
  EXPECT_EQ(f.id, 0x123u);
  EXPECT_EQ(f.raw_id(), 0xC0000123u);
  f.set_raw_id(0x7FFu | 0x800u);  // standard id: bits above 11 are dropped
  EXPECT_EQ(f.id, 0x7FFu);
  f.set_raw_id(kErrFlag | err::kBusOff);
  EXPECT_TRUE(f.error);
  EXPECT_EQ(f.id, err::kBusOff);
  EXPECT_EQ(f.raw_id(), 0x20000040u);
}

TEST(CanFrame, ValidateRejectsImpossibleFrames) {
  EXPECT_FALSE(validate(CanFrame::make(0x181, {1, 2, 3})));
  CanFrame f = CanFrame::make(0x800, {});
  EXPECT_TRUE(validate(f));
  f = CanFrame::make(0x100, {});
  f.len = 9;
  EXPECT_TRUE(validate(f));
  f.fd = true;
  EXPECT_TRUE(validate(f)) << "9 is not an FD length";
  f.len = 12;
  EXPECT_FALSE(validate(f));
  f.rtr = true;
  EXPECT_TRUE(validate(f)) << "FD has no RTR";
  CanFrame c = CanFrame::make(0x100, {1});
  c.fd_flags = kFdBrs;
  EXPECT_TRUE(validate(c)) << "FD flags on a classic frame";
  CanFrame e;
  e.extended = true;
  e.id = 0x20000000;
  EXPECT_TRUE(validate(e));
}

TEST(CanFrame, EqualityIgnoresUnusedBytesAndTimestamp) {
  CanFrame a = CanFrame::make(0x201, {1, 2});
  CanFrame b = a;
  b.data[5] = 99;
  b.timestamp_ns = 5;
  EXPECT_EQ(a, b);
  b.data[1] = 3;
  EXPECT_NE(a, b);
}

TEST(CanFrame, ToStringLikeCandump) {
  EXPECT_EQ(to_string(CanFrame::make(0x123, {0xDE, 0xAD})), "123#DEAD");
  CanFrame x;
  x.extended = true;
  x.id = 0x1ABCDE;
  EXPECT_EQ(to_string(x), "001ABCDE#");
  CanFrame r = CanFrame::make(0x700, {});
  r.rtr = true;
  r.len = 1;
  EXPECT_EQ(to_string(r), "700#R1");
  CanFrame fd = CanFrame::make(0x10, {0xAA});
  fd.fd = true;
  fd.fd_flags = kFdBrs;
  EXPECT_EQ(to_string(fd), "010##1AA");
}

TEST(CanFrame, FdLengths) {
  for (int l : {0, 1, 8, 12, 16, 20, 24, 32, 48, 64})
    EXPECT_TRUE(is_fd_length(static_cast<uint8_t>(l))) << l;
  for (int l : {9, 10, 13, 33, 63, 65}) EXPECT_FALSE(is_fd_length(static_cast<uint8_t>(l))) << l;
}

}  // namespace
}  // namespace harc::can
