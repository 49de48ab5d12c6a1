#include "harc/can/sdo_client.hpp"

#include <gtest/gtest.h>

namespace harc::can {
namespace {

using namespace std::chrono_literals;

TEST(SdoClient, OneTransferPerNodeInOrder) {
  SdoClient c(100ms, 0);
  c.enqueue(sdo_write(1, 0x1017, 0, 20, 2));
  c.enqueue(sdo_write(1, 0x6060, 0, 10, 1));
  c.enqueue(sdo_write(2, 0x1017, 0, 20, 2));
  std::vector<CanFrame> tx;
  c.poll(0ms, tx);
  ASSERT_EQ(tx.size(), 2u) << "one per node";
  EXPECT_EQ(tx[0], CanFrame::make(0x601, {0x2B, 0x17, 0x10, 0, 20, 0, 0, 0}));
  EXPECT_EQ(tx[1].id, 0x602u);
  tx.clear();
  c.poll(1ms, tx);
  EXPECT_TRUE(tx.empty()) << "node 1 still waiting";
  EXPECT_TRUE(c.on_frame(CanFrame::make(0x581, {0x60, 0x17, 0x10, 0, 0, 0, 0, 0}), 2ms));
  c.poll(2ms, tx);
  ASSERT_EQ(tx.size(), 1u);
  EXPECT_EQ(tx[0], CanFrame::make(0x601, {0x2F, 0x60, 0x60, 0, 10, 0, 0, 0}));
  auto res = c.take_results();
  ASSERT_EQ(res.size(), 1u);
  EXPECT_EQ(res[0].status, SdoResult::Status::kOk);
  EXPECT_FALSE(c.idle(1));
}

TEST(SdoClient, AbortIsReportedWithText) {
  SdoClient c(100ms, 0);
  c.enqueue(sdo_write(1, 0x6060, 0, 10, 1));
  std::vector<CanFrame> tx;
  c.poll(0ms, tx);
  c.on_frame(CanFrame::make(0x581, {0x80, 0x60, 0x60, 0x00, 0x30, 0x00, 0x09, 0x06}), 1ms);
  auto res = c.take_results();
  ASSERT_EQ(res.size(), 1u);
  EXPECT_EQ(res[0].status, SdoResult::Status::kAbort);
  EXPECT_EQ(res[0].abort_code, 0x06090030u);
  EXPECT_NE(res[0].message.find("invalid value for parameter"), std::string::npos)
      << res[0].message;
  EXPECT_NE(res[0].message.find("0x6060:00"), std::string::npos) << res[0].message;
  EXPECT_TRUE(c.idle(1));
}

TEST(SdoClient, TimeoutRetriesThenFailsAndAborts) {
  SdoClient c(100ms, 1);
  c.enqueue(sdo_read(3, 0x6041));
  std::vector<CanFrame> tx;
  c.poll(0ms, tx);
  c.poll(99ms, tx);
  EXPECT_EQ(tx.size(), 1u);
  c.poll(100ms, tx);
  EXPECT_EQ(tx.size(), 2u) << "one retry";
  EXPECT_EQ(tx[1], tx[0]);
  c.poll(200ms, tx);
  ASSERT_EQ(tx.size(), 3u);
  EXPECT_EQ(tx[2], CanFrame::make(0x603, {0x80, 0x41, 0x60, 0x00, 0x00, 0x00, 0x04, 0x05}))
      << "abort 0x05040000 sent to the server";
  auto res = c.take_results();
  ASSERT_EQ(res.size(), 1u);
  EXPECT_EQ(res[0].status, SdoResult::Status::kTimeout);
  EXPECT_NE(res[0].message.find("2 attempt"), std::string::npos) << res[0].message;
}

TEST(SdoClient, StrayAndMismatchedResponsesAreNotConsumed) {
  SdoClient c(100ms, 0);
  EXPECT_FALSE(c.on_frame(CanFrame::make(0x585, {0x60, 0, 0, 0, 0, 0, 0, 0}), 0ms));
  c.enqueue(sdo_write(1, 0x6060, 0, 10, 1));
  std::vector<CanFrame> tx;
  c.poll(0ms, tx);
  EXPECT_FALSE(c.on_frame(CanFrame::make(0x581, {0x60, 0x17, 0x10, 0, 0, 0, 0, 0}), 1ms))
      << "answer for another object";
  EXPECT_EQ(c.stray_responses(), 2u);
  EXPECT_TRUE(c.on_frame(CanFrame::make(0x581, {0x60, 0x60}), 1ms)) << "malformed, but ours";
  auto res = c.take_results();
  ASSERT_EQ(res.size(), 1u);
  EXPECT_EQ(res[0].status, SdoResult::Status::kMalformed);
}

TEST(SdoClient, UploadValueAndCancel) {
  SdoClient c(100ms, 0);
  const SdoRequest r = sdo_read(1, 0x6041);
  c.enqueue(r);
  std::vector<CanFrame> tx;
  c.poll(0ms, tx);
  c.on_frame(CanFrame::make(0x581, {0x4B, 0x41, 0x60, 0x00, 0x40, 0x02, 0, 0}), 1ms);
  auto res = c.take_results();
  ASSERT_EQ(res.size(), 1u);
  EXPECT_EQ(res[0].value, 0x0240u);
  c.enqueue(r);
  c.poll(2ms, tx);
  c.cancel(1);
  EXPECT_TRUE(c.idle(1));
}

}  // namespace
}  // namespace harc::can
