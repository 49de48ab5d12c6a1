// thread_wakeups: the /proc parsers on recorded text, and a live snapshot of this process.
#include "thread_wakeups.hpp"

#include <gtest/gtest.h>

#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace harc::bench {
namespace {

TEST(ThreadWakeups, ParsesTheSwitchCountersOfAStatusFile) {
  const char* status =
      "Name:\tpubsub_bench\nState:\tS (sleeping)\nvoluntary_ctxt_switches:\t1234\n"
      "nonvoluntary_ctxt_switches:\t56\n";
  EXPECT_EQ(parse_switches(status), std::make_pair(uint64_t{1234}, uint64_t{56}));
  EXPECT_FALSE(parse_switches("Name:\tx\nvoluntary_ctxt_switches:\t3\n").has_value());
}

TEST(ThreadWakeups, FindsTheLocalPortOfAUdpSocketByInode) {
  const char* udp =
      "   sl  local_address rem_address   st tx_queue rx_queue tr tm->when retrnsmt   uid  "
      "timeout inode ref pointer drops\n"
      "  101: 00000000:1CE8 00000000:0000 07 00000000:00000000 00:00000000 00000000  1000        "
      "0 424242 2 0000000000000000 0\n"
      "  102: 0100007F:1CF3 00000000:0000 07 00000000:00000000 00:00000000 00000000  1000        "
      "0 424243 2 0000000000000000 0\n";
  EXPECT_EQ(udp_port_of_inode(udp, 424243), 0x1CF3);  // 7411
  EXPECT_EQ(udp_port_of_inode(udp, 424242), 0x1CE8);
  EXPECT_FALSE(udp_port_of_inode(udp, 1).has_value());
}

TEST(ThreadWakeups, NamesTheObjectAFutexWaitsOn) {
  const char* maps =
      "55d0c0000000-55d0c0100000 rw-p 00000000 00:00 0                          [heap]\n"
      "7f0000000000-7f0000800000 rw-s 00000000 00:1a 77                         "
      "/dev/shm/fastrtps_port7413\n"
      "7f1000000000-7f1000001000 rw-p 00000000 00:00 0 \n";
  const auto no_fd = [](int) { return std::string(); };
  const std::string futex = std::to_string(SYS_futex);
  EXPECT_EQ(describe_wait(futex + " 0x7f0000000040 0x89 0x0 0x0 0x0 0xffffffff 0x7ffd 0x7f01", maps,
                          no_fd),
            "futex fastrtps_port7413");
  EXPECT_EQ(describe_wait(futex + " 0x55d0c0000010 0x189 0x0 0x7f1000000100 0x0 0x0 0x1 0x2", maps,
                          no_fd),
            "futex heap timed");
  EXPECT_EQ(describe_wait(futex + " 0x7f1000000010 0x80 0x0 0x0 0x0 0x0 0x1 0x2", maps, no_fd),
            "futex anon");
  EXPECT_EQ(describe_wait("running", maps, no_fd), "running");
}

TEST(ThreadWakeups, NamesTheDescriptorABlockingReceiveWaitsOn) {
  const auto fds = [](int fd) { return fd == 17 ? std::string("udp :7411") : std::string(); };
  EXPECT_EQ(
      describe_wait(std::to_string(SYS_recvmsg) + " 0x11 0x7f00 0x0 0x0 0x0 0x0 0x1 0x2", "", fds),
      "recvmsg udp :7411");
  EXPECT_EQ(describe_wait(std::to_string(SYS_clock_nanosleep) + " 0x1 0x0 0x7f 0x0 0x0 0x0 0x1 0x2",
                          "", fds),
            "sleep");
}

// A live process: a thread blocked on a pipe is seen there, and a thread woken 50 times
// (each time only once it is blocked again: the hand-shake holds the mutex until it waits)
// shows about 50 voluntary switches between two snapshots.
TEST(ThreadWakeups, SeesWhereThisProcessesThreadsWaitAndCountsTheirWakeUps) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  std::atomic<int> reader_tid{0};
  std::thread reader([&] {
    reader_tid = static_cast<int>(syscall(SYS_gettid));
    char c;
    (void)!read(fds[0], &c, 1);
  });
  constexpr int kWakeUps = 50;
  std::mutex m;
  std::condition_variable to_woken, to_main;
  int turn = 0, seen = 0;
  std::atomic<int> woken_tid{0};
  std::thread woken([&] {
    woken_tid = static_cast<int>(syscall(SYS_gettid));
    std::unique_lock<std::mutex> lock(m);
    for (int expected = 1; expected <= kWakeUps + 1; ++expected) {
      to_woken.wait(lock, [&] { return turn >= expected; });
      seen = expected;
      to_main.notify_one();
    }
  });
  while (reader_tid == 0 || woken_tid == 0) std::this_thread::yield();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // both blocked by now

  const auto before = snapshot_threads(getpid());
  const auto find = [](const std::vector<ThreadSample>& v, int tid) {
    return std::find_if(v.begin(), v.end(), [tid](const ThreadSample& s) { return s.tid == tid; });
  };
  ASSERT_NE(find(before, reader_tid), before.end());
  ASSERT_NE(find(before, woken_tid), before.end());
  EXPECT_EQ(find(before, reader_tid)->waits_in, "read pipe");
  EXPECT_EQ(find(before, woken_tid)->waits_in.rfind("futex", 0), 0u)
      << find(before, woken_tid)->waits_in;
  EXPECT_FALSE(find(before, getpid())->comm.empty());
  EXPECT_EQ(find(before, static_cast<int>(syscall(SYS_gettid)))->waits_in,
            "(this thread: taking the snapshot)");

  const auto wake = [&](int i) {
    std::unique_lock<std::mutex> lock(m);
    turn = i;
    to_woken.notify_one();
    to_main.wait(lock, [&] { return seen >= i; });
  };
  for (int i = 1; i <= kWakeUps; ++i) {
    wake(i);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));  // it is back in its wait
  }
  const auto after = snapshot_threads(getpid());
  const auto wakeups = wakeups_between(before, after, 1.0);
  const auto w = std::find_if(wakeups.begin(), wakeups.end(),
                              [&](const ThreadWakeups& t) { return t.tid == woken_tid; });
  ASSERT_NE(w, wakeups.end());
  // A wake-up that races its own futex wait costs no switch: allow a few of those.
  EXPECT_GE(w->voluntary, 0.8 * kWakeUps);
  EXPECT_LT(w->voluntary, 10.0 * kWakeUps);

  wake(kWakeUps + 1);
  woken.join();
  ASSERT_EQ(write(fds[1], "x", 1), 1);
  reader.join();
  close(fds[0]);
  close(fds[1]);
}

}  // namespace
}  // namespace harc::bench
