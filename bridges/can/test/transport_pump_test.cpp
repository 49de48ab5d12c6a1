#include "harc/can/transport_pump.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <thread>

namespace harc::can {
namespace {

using namespace std::chrono_literals;

// A transport that hands out `per_call` frames on every receive(), as a flooding peer would.
class FloodTransport final : public CanTransport {
 public:
  explicit FloodTransport(std::size_t per_call) : per_call_(per_call) {}
  SendResult send(const CanFrame&) override { return SendResult::kSent; }
  std::size_t receive(std::vector<CanFrame>& out, std::chrono::milliseconds) override {
    ++calls;
    for (std::size_t i = 0; i < per_call_; ++i) {
      CanFrame f = CanFrame::make(0x181, {});
      f.data[0] = static_cast<uint8_t>(next_++);
      out.push_back(f);
    }
    std::this_thread::sleep_for(100us);
    return per_call_;
  }
  std::string describe() const override { return "flood"; }
  bool fd_capable() const override { return false; }
  std::atomic<int> calls{0};

 private:
  std::size_t per_call_;
  uint64_t next_ = 0;
};

// However fast frames come and however slow the consumer is, the queue holds at most its
// capacity (what does not fit of a batch is counted), the consumer is signalled once per
// drain, and a full queue stops the reading: the flood waits in the socket buffer.
TEST(TransportPump, QueueIsBoundedSignalledOnceAndStopsReadingWhenFull) {
  FloodTransport flood(300);
  TransportPump pump;
  std::atomic<int> signals{0};
  pump.start(
      flood, [&] { ++signals; }, 1000);
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  while (pump.dropped() == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(1ms);
  EXPECT_EQ(pump.dropped(), 200u) << "the 4th batch of 300: 100 fit, 200 dropped";
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(flood.calls.load(), 4) << "no reading while the queue is full";
  EXPECT_EQ(signals.load(), 1) << "one pending drain, not one per batch";
  const std::vector<CanFrame> first = pump.take();
  ASSERT_EQ(first.size(), 1000u);
  for (std::size_t i = 0; i < first.size(); ++i) {
    ASSERT_EQ(first[i].data[0], static_cast<uint8_t>(i)) << "oldest kept, in order";
  }
  while (signals.load() < 2 && std::chrono::steady_clock::now() < deadline + 2s)
    std::this_thread::sleep_for(1ms);
  EXPECT_EQ(signals.load(), 2) << "after take(), reading resumes and the next arrival signals";
  EXPECT_GT(flood.calls.load(), 4);
  pump.stop();
  EXPECT_LE(pump.take().size(), 1000u);
}

TEST(TransportPump, ConsumerThatKeepsUpLosesNothing) {
  FloodTransport trickle(3);
  TransportPump pump;
  std::mutex m;
  std::size_t got = 0;
  pump.start(trickle, [&] {
    std::lock_guard<std::mutex> lock(m);
    got += pump.take().size();
  });
  std::this_thread::sleep_for(100ms);
  pump.stop();
  std::lock_guard<std::mutex> lock(m);
  got += pump.take().size();
  EXPECT_GT(got, 0u);
  EXPECT_EQ(pump.dropped(), 0u);
}

TEST(TransportPump, StopsPromptly) {
  FloodTransport flood(1000);
  TransportPump pump;
  pump.start(
      flood, [] {}, 64);
  std::this_thread::sleep_for(20ms);
  const auto t0 = std::chrono::steady_clock::now();
  pump.stop();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 500ms);
}

}  // namespace
}  // namespace harc::can
