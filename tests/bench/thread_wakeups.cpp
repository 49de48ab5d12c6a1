#include "thread_wakeups.hpp"

#include <harc/base/error.hpp>
#include <harc/base/file.hpp>

#include <dirent.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <map>

namespace harc::bench {

namespace {

constexpr size_t kProcFileLimit = 16u << 20;  // a maps file of a large process is ~100 KiB

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\n') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
    if (i < line.size() && line[i] == '\n') break;
  }
  return out;
}

std::optional<uint64_t> number(std::string_view text, int base) {
  if (text.empty()) return std::nullopt;
  const std::string s(text);
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s.c_str(), &end, base);
  if (*end != '\0') return std::nullopt;
  return static_cast<uint64_t>(v);
}

/// Calls `fn` with each line of `text` (without its newline) until it returns false.
template <class Fn>
void for_each_line(std::string_view text, Fn fn) {
  while (!text.empty()) {
    const size_t nl = text.find('\n');
    if (!fn(text.substr(0, nl))) return;
    if (nl == std::string_view::npos) return;
    text.remove_prefix(nl + 1);
  }
}

/// What the mapping holding `addr` is: a file's name (/dev/shm/ left off), "heap", "stack",
/// "anon"; "?" when no mapping holds it.
std::string mapping_of(std::string_view maps, uint64_t addr) {
  std::string out = "?";
  for_each_line(maps, [&](std::string_view line) {
    const auto w = words(line);
    if (w.empty()) return true;
    const size_t dash = w[0].find('-');
    if (dash == std::string_view::npos) return true;
    const auto lo = number(w[0].substr(0, dash), 16), hi = number(w[0].substr(dash + 1), 16);
    if (!lo || !hi || addr < *lo || addr >= *hi) return true;
    if (w.size() < 6) {
      out = "anon";
    } else {
      std::string path(w[5]);
      if (path == "[heap]") out = "heap";
      else if (path.rfind("[stack", 0) == 0) out = "stack";
      else if (path.rfind("/dev/shm/", 0) == 0) out = path.substr(9);
      else out = path.substr(path.rfind('/') + 1);
    }
    return false;
  });
  return out;
}

std::string proc_text(const std::string& path) {
  try {
    return read_file(path, kProcFileLimit);
  } catch (const Error&) {
    return {};  // the thread or process ended, or we may not read it
  }
}

/// fd -> "udp :7411", "pipe", "eventfd", "socket", a path; "" when it cannot be read.
std::string describe_fd(int pid, int fd) {
  char target[512] = {0};
  const std::string link = "/proc/" + std::to_string(pid) + "/fd/" + std::to_string(fd);
  const ssize_t n = readlink(link.c_str(), target, sizeof(target) - 1);
  if (n <= 0) return "";
  const std::string t(target, static_cast<size_t>(n));
  if (t.rfind("socket:[", 0) == 0) {
    const auto inode = number(std::string_view(t).substr(8, t.size() - 9), 10);
    for (const char* table : {"/net/udp", "/net/udp6"}) {
      if (!inode) break;
      if (const auto port =
              udp_port_of_inode(proc_text("/proc/" + std::to_string(pid) + table), *inode))
        return "udp :" + std::to_string(*port);
    }
    return "socket";
  }
  if (t.rfind("pipe:", 0) == 0) return "pipe";
  if (t.rfind("anon_inode:", 0) == 0) return t.substr(11);
  return t;
}

}  // namespace

std::optional<std::pair<uint64_t, uint64_t>> parse_switches(std::string_view status) {
  std::optional<uint64_t> vol, invol;
  for_each_line(status, [&](std::string_view line) {
    const auto w = words(line);
    if (w.size() == 2 && w[0] == "voluntary_ctxt_switches:") vol = number(w[1], 10);
    if (w.size() == 2 && w[0] == "nonvoluntary_ctxt_switches:") invol = number(w[1], 10);
    return true;
  });
  if (!vol || !invol) return std::nullopt;
  return std::make_pair(*vol, *invol);
}

std::optional<int> udp_port_of_inode(std::string_view net_udp, uint64_t inode) {
  // "  sl  local_address rem_address   st tx_queue rx_queue tr tm->when retrnsmt   uid  timeout
  //  inode ...": local_address is ADDR:PORT in hex, inode the tenth field.
  std::optional<int> out;
  for_each_line(net_udp, [&](std::string_view line) {
    const auto w = words(line);
    if (w.size() < 10 || number(w[9], 10) != inode) return true;
    const size_t colon = w[1].rfind(':');
    if (colon == std::string_view::npos) return true;
    if (const auto port = number(w[1].substr(colon + 1), 16)) out = static_cast<int>(*port);
    return false;
  });
  return out;
}

std::string describe_wait(std::string_view syscall, std::string_view maps,
                          const std::function<std::string(int fd)>& fd_name) {
  const auto w = words(syscall);
  if (w.empty()) return "?";
  if (w[0] == "running") return "running";
  if (w[0] == "-1") return "blocked outside a syscall";
  const auto nr = number(w[0], 10);
  if (!nr) return "?";
  const auto arg = [&](size_t i) -> uint64_t {  // i = 1..6
    if (i >= w.size()) return 0;
    return number(w[i].substr(w[i].rfind('x') + 1), 16).value_or(0);
  };
  const auto on_fd = [&](const char* what) {
    const std::string name = fd_name(static_cast<int>(arg(1)));
    return std::string(what) + (name.empty() ? "" : " " + name);
  };
  const long n = static_cast<long>(*nr);
  switch (n) {
    case SYS_futex: return "futex " + mapping_of(maps, arg(1)) + (arg(4) != 0 ? " timed" : "");
    case SYS_recvfrom: return on_fd("recvfrom");
    case SYS_recvmsg: return on_fd("recvmsg");
    case SYS_recvmmsg: return on_fd("recvmmsg");
    case SYS_read: return on_fd("read");
    case SYS_readv: return on_fd("readv");
    case SYS_nanosleep:
    case SYS_clock_nanosleep: return "sleep";
    case SYS_ppoll:
#ifdef SYS_poll
    case SYS_poll:
#endif
      return "poll";
    case SYS_epoll_pwait:
#ifdef SYS_epoll_wait
    case SYS_epoll_wait:
#endif
#ifdef SYS_epoll_pwait2
    case SYS_epoll_pwait2:
#endif
      return "epoll";
    case SYS_pselect6:
#ifdef SYS_select
    case SYS_select:
#endif
      return "select";
    case SYS_wait4: return "wait4";
    default: return "syscall " + std::to_string(n);
  }
}

std::vector<ThreadSample> snapshot_threads(int pid) {
  const std::string base = "/proc/" + std::to_string(pid);
  std::vector<ThreadSample> out;
  DIR* dir = opendir((base + "/task").c_str());
  if (dir == nullptr) return out;
  std::vector<int> tids;
  while (const dirent* e = readdir(dir)) {
    if (const auto tid = number(e->d_name, 10)) tids.push_back(static_cast<int>(*tid));
  }
  closedir(dir);
  std::sort(tids.begin(), tids.end());
  const std::string maps = proc_text(base + "/maps");
  const auto fd_name = [pid](int fd) { return describe_fd(pid, fd); };
  for (const int tid : tids) {
    const std::string task = base + "/task/" + std::to_string(tid);
    const auto switches = parse_switches(proc_text(task + "/status"));
    if (!switches) continue;
    ThreadSample s;
    s.tid = tid;
    s.comm = proc_text(task + "/comm");
    if (!s.comm.empty() && s.comm.back() == '\n') s.comm.pop_back();
    s.voluntary = switches->first;
    s.involuntary = switches->second;
    // The calling thread is busy reading these files: its syscall is that read.
    s.waits_in = pid == getpid() && tid == static_cast<int>(syscall(SYS_gettid))
                     ? "(this thread: taking the snapshot)"
                     : describe_wait(proc_text(task + "/syscall"), maps, fd_name);
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<ThreadWakeups> wakeups_between(const std::vector<ThreadSample>& before,
                                           const std::vector<ThreadSample>& after, double per) {
  std::map<int, const ThreadSample*> earlier;
  for (const auto& s : before) earlier[s.tid] = &s;
  std::vector<ThreadWakeups> out;
  for (const auto& s : after) {
    const auto it = earlier.find(s.tid);
    const ThreadSample* b = it == earlier.end() ? nullptr : it->second;
    ThreadWakeups w;
    w.tid = s.tid;
    w.comm = s.comm;
    w.waits_in = s.waits_in == "running" && b != nullptr ? b->waits_in : s.waits_in;
    w.voluntary = static_cast<double>(s.voluntary - (b != nullptr ? b->voluntary : 0)) / per;
    w.involuntary = static_cast<double>(s.involuntary - (b != nullptr ? b->involuntary : 0)) / per;
    out.push_back(std::move(w));
  }
  std::stable_sort(out.begin(), out.end(), [](const ThreadWakeups& a, const ThreadWakeups& b) {
    return a.voluntary > b.voluntary;
  });
  return out;
}

}  // namespace harc::bench
