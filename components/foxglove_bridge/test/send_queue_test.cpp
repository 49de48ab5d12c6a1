#include <harc/foxglove_bridge/send_queue.hpp>

#include <gtest/gtest.h>

namespace harc::foxglove {
namespace {

Frame frame(std::size_t bytes, bool droppable, char fill = 'x') {
  return Frame{true, droppable, std::make_shared<const std::string>(bytes, fill)};
}

TEST(FoxgloveSendQueue, DropsTheOldestMessagesPastTheFrameLimit) {
  SendQueue q({3, 1000, 4000});
  for (char c = 'a'; c <= 'e'; ++c) q.push(frame(1, true, c));
  EXPECT_EQ(q.frames(), 3u);
  EXPECT_EQ(q.dropped(), 2u);
  EXPECT_EQ(*q.pop()->bytes, "c");  // the freshest three remain, in order
  EXPECT_EQ(*q.pop()->bytes, "d");
  EXPECT_EQ(*q.pop()->bytes, "e");
  EXPECT_FALSE(q.pop());
}

TEST(FoxgloveSendQueue, DropsByBytesAndKeepsControlFrames) {
  SendQueue q({100, 250, 1000});
  q.push(frame(100, false, 'c'));  // an advertisement
  q.push(frame(100, true, 'm'));
  EXPECT_EQ(q.push(frame(100, true, 'n')), 1u);  // 300 > 250: the oldest message goes
  EXPECT_EQ(q.bytes(), 200u);
  EXPECT_EQ(q.pop()->bytes->front(), 'c');
  EXPECT_EQ(q.pop()->bytes->front(), 'n');
  EXPECT_FALSE(q.overflowed());
}

TEST(FoxgloveSendQueue, ControlFramesAlonePastTheOverflowLimitOverflow) {
  SendQueue q({100, 250, 500});
  for (int i = 0; i < 5; ++i) q.push(frame(100, false));
  EXPECT_FALSE(q.overflowed());
  q.push(frame(100, false));
  EXPECT_TRUE(q.overflowed());
  EXPECT_EQ(q.dropped(), 0u);
}

}  // namespace
}  // namespace harc::foxglove
