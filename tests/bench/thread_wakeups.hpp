#pragma once
// Per-thread wake-ups of a Linux process, read from /proc: how often each thread was switched
// out between two snapshots (voluntary: it blocked and had to be woken again; involuntary: it
// was preempted), with its name (comm) and where it waits — the blocking system call and what
// it waits on (a UDP port, a shared-memory segment such as Fast DDS's fastrtps_port7413, a
// pipe). pubsub_bench --threads prints these per round trip, so that "Fast DDS wakes more
// threads per hop than Cyclone" names the threads (issue 18). Linux only; another process's
// syscall file is readable by its owner (it needs ptrace access: same user, not Yama-blocked).
//
// The parsers take /proc text as values, so they are tested without a live process.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace harc::bench {

/// One thread at one moment.
struct ThreadSample {
  int tid = 0;
  std::string comm;          ///< the thread's name (/proc/.../comm), the process name if unnamed
  uint64_t voluntary = 0;    ///< voluntary_ctxt_switches: it blocked
  uint64_t involuntary = 0;  ///< nonvoluntary_ctxt_switches: it was preempted
  std::string waits_in;      ///< describe_wait() of the moment; "running" while it ran
};

/// {voluntary, involuntary} from a /proc/<pid>/task/<tid>/status text; nullopt when a field
/// is missing.
std::optional<std::pair<uint64_t, uint64_t>> parse_switches(std::string_view status);

/// The local port of the UDP socket with `inode`, from a /proc/net/udp (or udp6) text.
std::optional<int> udp_port_of_inode(std::string_view net_udp, uint64_t inode);

/// Where a thread waits, from its /proc/.../syscall text ("202 0x7f12... 0x80 0x0 ...":
/// number, six arguments, stack and instruction pointers; "running"; "-1 sp pc") and the
/// process's /proc/<pid>/maps text: "futex fastrtps_port7413" (a futex in a mapped file,
/// /dev/shm/ left off), "futex heap" / "futex anon" (private memory), "+ timed" when the wait
/// has a timeout; "recvmsg udp :7411" and "read pipe" through `fd_name` (fd -> "udp :7411",
/// "pipe", a path); "sleep", "poll", "epoll", "select"; "running"; "syscall N" otherwise.
std::string describe_wait(std::string_view syscall, std::string_view maps,
                          const std::function<std::string(int fd)>& fd_name);

/// Every thread of process `pid` now (threads that end while it reads are left out); the
/// calling thread, when it is one of them, waits in "(this thread: taking the snapshot)".
std::vector<ThreadSample> snapshot_threads(int pid);

/// One thread's switches between two snapshots, divided by `per` (e.g. round trips).
struct ThreadWakeups {
  int tid = 0;
  std::string comm;
  std::string waits_in;  ///< from the later snapshot, the earlier one while it ran then
  double voluntary = 0;
  double involuntary = 0;
};

/// after − before per thread, divided by `per` (> 0), most voluntary switches first; a
/// thread born in between counts from 0, one that ended is left out.
std::vector<ThreadWakeups> wakeups_between(const std::vector<ThreadSample>& before,
                                           const std::vector<ThreadSample>& after, double per);

}  // namespace harc::bench
