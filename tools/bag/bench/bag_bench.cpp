// Recording and playback benchmark for `harc bag` (issue 3):
//  1. record: the real `harc bag record` process records /bench/small (1 kHz, 16-byte
//     payload) and /bench/large (100 Hz, 64 KiB) published by this program; drops are
//     counted from the sequence numbers in the bag, the recorder's CPU time from wait4();
//  2. play: the real `harc bag play` replays the bag while this program subscribes and
//     compares arrival spacing with the recorded spacing (end-to-end timing error), next
//     to the send-time error `harc bag play` reports itself;
//  3. writer: McapWriter alone, 64 KiB messages to a file (MB/s), no DDS.
//   bag_bench [--harc PATH] [--seconds S] [--quick] [--json FILE]
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <harc/bag/mcap_reader.hpp>
#include <harc/bag/mcap_writer.hpp>
#include <harc/bag/playback.hpp>
#include <harc/introspection/session.hpp>
#include <harc/msg/system.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
using namespace harc::introspection;
namespace fs = std::filesystem;

const char* kType = "harc_msgs::msg::dds_::BenchPayload_";

// CDR of BenchPayload_ {uint64 seq; int64 sent_ns; sequence<uint8> data}: little-endian.
RawBytes payload(uint64_t seq, std::size_t size) {
  RawBytes b = {0x00, 0x01, 0x00, 0x00};
  b.resize(4 + 8 + 8 + 4 + size, 0);
  const int64_t now =
      std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
  std::memcpy(&b[4], &seq, 8);
  std::memcpy(&b[12], &now, 8);
  const uint32_t n = static_cast<uint32_t>(size);
  std::memcpy(&b[20], &n, 4);
  return b;
}
uint64_t seq_of(const uint8_t* d, std::size_t n) {
  uint64_t s = 0;
  if (n >= 12) std::memcpy(&s, d + 4, 8);
  return s;
}

struct Child {
  pid_t pid = -1;
  std::string log;
};

Child spawn(const std::vector<std::string>& argv, const std::string& log) {
  Child c;
  c.log = log;
  c.pid = fork();
  if (c.pid == 0) {
    FILE* f = std::fopen(log.c_str(), "w");
    if (f) {
      dup2(fileno(f), 1);
      dup2(fileno(f), 2);
    }
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  return c;
}

// Waits for the child; returns its user+system CPU seconds.
double reap(const Child& c, int* status) {
  rusage ru{};
  wait4(c.pid, status, 0, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1,
                    static_cast<std::size_t>(p / 100.0 * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  std::string harc =
      (fs::path(argv[0]).parent_path() / ".." / "bin" / "harc").lexically_normal().string();
  double seconds = 10;
  std::string json;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--harc" && i + 1 < argc) harc = argv[++i];
    else if (a == "--seconds" && i + 1 < argc) seconds = std::atof(argv[++i]);
    else if (a == "--quick") seconds = 3;
    else if (a == "--json" && i + 1 < argc) json = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--harc PATH] [--seconds S] [--quick] [--json FILE]\n",
                   argv[0]);
      return 2;
    }
  }
  const std::string domain = std::to_string(200 + getpid() % 30);
  setenv("HARC_DOMAIN_ID", domain.c_str(), 1);
  const fs::path dir = fs::temp_directory_path() / ("harc_bag_bench_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string bag = (dir / "bench.mcap").string();

  // ---- 1. record ---------------------------------------------------------------------------
  auto rec =
      spawn({harc, "bag", "record", "/bench/small", "/bench/large", "-o", bag, "--wait", "10"},
            (dir / "record.log").string());
  SessionOptions so;
  so.tool_name = "bag_bench";
  Session session(so);
  // One second of history on each writer: a reliable writer with KEEP_LAST overwrites what a
  // stalled reader has not acknowledged, and on this shared 2-core machine the recorder can
  // stall for over 100 ms.
  auto small = session.advertise("rt/bench/small", kType, harc::qos::reliable(1000));
  auto large = session.advertise("rt/bench/large", kType, harc::qos::reliable(100));
  const auto match_deadline = Clock::now() + std::chrono::seconds(20);
  while ((small->matched() == 0 || large->matched() == 0) && Clock::now() < match_deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (small->matched() == 0 || large->matched() == 0) {
    std::fprintf(stderr, "recorder did not subscribe within 20 s:\n%s\n", slurp(rec.log).c_str());
    kill(rec.pid, SIGKILL);
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto ticks = static_cast<uint64_t>(seconds * 1000);
  uint64_t sent_small = 0, sent_large = 0, refused = 0;
  const auto t0 = Clock::now();
  for (uint64_t i = 0; i < ticks; ++i) {
    std::this_thread::sleep_until(t0 + std::chrono::milliseconds(i));
    refused += !small->publish(payload(sent_small++, 16));
    if (i % 10 == 0) refused += !large->publish(payload(sent_large++, 64 * 1024));
  }
  const double pub_s = std::chrono::duration<double>(Clock::now() - t0).count();
  std::this_thread::sleep_for(std::chrono::seconds(1));  // reliable tail
  kill(rec.pid, SIGINT);
  int status = 0;
  const double rec_cpu = reap(rec, &status);
  const std::string rec_log = slurp(rec.log);

  std::map<std::string, std::vector<uint64_t>> seqs;
  std::map<std::string, std::vector<uint64_t>> log_times;
  harc::bag::McapReader reader(bag);
  reader.read_messages([&](const harc::bag::MessageView& m) {
    seqs[m.channel->topic].push_back(seq_of(m.data, m.size));
    log_times[m.channel->topic].push_back(m.log_time);
    return true;
  });
  const auto missing = [&](const std::string& topic, uint64_t sent) {
    auto v = seqs[topic];
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return sent - std::min<uint64_t>(sent, v.size());
  };
  const uint64_t miss_small = missing("/bench/small", sent_small),
                 miss_large = missing("/bench/large", sent_large);
  const double bag_mb = static_cast<double>(fs::file_size(bag)) / 1e6;
  std::printf(
      "record: %.1f s, published %llu small (1 kHz, 16 B) + %llu large (100 Hz, 64 KiB), refused "
      "%llu\n",
      pub_s, static_cast<unsigned long long>(sent_small),
      static_cast<unsigned long long>(sent_large), static_cast<unsigned long long>(refused));
  std::printf(
      "record: in the bag %zu small, %zu large; missing %llu small, %llu large; %.1f MB (%.2f "
      "MB/s); "
      "recorder CPU %.2f s (%.0f%% of one core)\n",
      seqs["/bench/small"].size(), seqs["/bench/large"].size(),
      static_cast<unsigned long long>(miss_small), static_cast<unsigned long long>(miss_large),
      bag_mb, bag_mb / pub_s, rec_cpu, 100.0 * rec_cpu / (pub_s + 1.5));
  std::printf("record: recorder said: %s", rec_log.substr(rec_log.rfind("recorded")).c_str());

  // ---- 1b. info: summary section vs a scan of the same bag without its last byte ------------
  double info_summary_ms = 0, info_scan_ms = 0;
  {
    const auto i0 = Clock::now();
    harc::bag::McapReader fast(bag);
    const auto n_fast = fast.summary().statistics.message_count;
    info_summary_ms = std::chrono::duration<double, std::milli>(Clock::now() - i0).count();
    const std::string cut = (dir / "cut.mcap").string();
    fs::copy_file(bag, cut);
    fs::resize_file(cut, fs::file_size(bag) - 1);
    const auto i1 = Clock::now();
    harc::bag::McapReader slow(cut);
    const auto n_slow = slow.summary().statistics.message_count;
    info_scan_ms = std::chrono::duration<double, std::milli>(Clock::now() - i1).count();
    std::printf(
        "info: %llu messages from the summary in %.2f ms; %llu by scanning (footer gone) in %.1f "
        "ms\n",
        static_cast<unsigned long long>(n_fast), info_summary_ms,
        static_cast<unsigned long long>(n_slow), info_scan_ms);
  }

  // ---- 2. play -------------------------------------------------------------------------------
  std::mutex m;
  std::map<uint64_t, int64_t> arrival_small;
  auto sub =
      session.subscribe("rt/bench/small", kType, harc::qos::reliable(1000), [&](RawSample&& s) {
        std::lock_guard<std::mutex> g(m);
        arrival_small.emplace(
            seq_of(s.data.data(), s.data.size()),
            std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
                .count());
      });
  auto play = spawn({harc, "bag", "play", bag, "--wait", "3"}, (dir / "play.log").string());
  const double play_cpu = reap(play, &status);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  sub.reset();
  const std::string play_log = slurp(play.log);
  // End-to-end: arrival offsets vs recorded offsets, both from the first message received.
  std::vector<double> err_us;
  {
    std::lock_guard<std::mutex> g(m);
    const auto& rec_seqs = seqs["/bench/small"];
    const auto& rec_times = log_times["/bench/small"];
    std::map<uint64_t, uint64_t> recorded;
    for (std::size_t i = 0; i < rec_seqs.size(); ++i) recorded[rec_seqs[i]] = rec_times[i];
    bool have_first = false;
    int64_t a0 = 0;
    uint64_t l0 = 0;
    for (const auto& [seq, t] : arrival_small) {
      auto it = recorded.find(seq);
      if (it == recorded.end()) continue;
      if (!have_first) {
        a0 = t;
        l0 = it->second;
        have_first = true;
        continue;
      }
      const double want = static_cast<double>(it->second - l0);
      const double got = static_cast<double>(t - a0);
      err_us.push_back((got - want) / 1e3);  // signed, for now
    }
  }
  // A constant delivery delay is not a timing error: measure against the median offset.
  const double offset_us = percentile(err_us, 50);
  for (auto& e : err_us) e = std::abs(e - offset_us);
  double mean_err = 0;
  for (double e : err_us) mean_err += e;
  mean_err = err_us.empty() ? 0 : mean_err / static_cast<double>(err_us.size());
  std::printf("play: %s", play_log.substr(play_log.rfind("played")).c_str());
  std::printf(
      "play: received %zu of %zu small messages; arrival schedule vs recorded (median offset %.1f "
      "us removed): "
      "error mean %.1f us, p50 %.1f us, p99 %.1f us, max %.1f us; player CPU %.2f s\n",
      arrival_small.size(), seqs["/bench/small"].size(), offset_us, mean_err,
      percentile(err_us, 50), percentile(err_us, 99), percentile(err_us, 100), play_cpu);

  // ---- 3. writer alone ---------------------------------------------------------------------
  double writer_mb_s = 0;
  {
    const std::string f = (dir / "writer.mcap").string();
    harc::bag::McapWriter w(f);
    const auto c = w.add_channel(0, "/x", "cdr");
    const RawBytes big = payload(0, 64 * 1024);
    const int n = 2000;
    const auto w0 = Clock::now();
    for (int i = 0; i < n; ++i) w.write(c, static_cast<uint64_t>(i), 0, big.data(), big.size());
    w.close();
    const double s = std::chrono::duration<double>(Clock::now() - w0).count();
    writer_mb_s = static_cast<double>(n) * static_cast<double>(big.size()) / 1e6 / s;
    std::printf("writer: %d x 64 KiB in %.3f s = %.0f MB/s (McapWriter alone, page cache)\n", n, s,
                writer_mb_s);
  }
  if (!json.empty()) {
    std::ofstream o(json);
    o << "{\"seconds\":" << pub_s << ",\"sent_small\":" << sent_small
      << ",\"sent_large\":" << sent_large << ",\"missing_small\":" << miss_small
      << ",\"missing_large\":" << miss_large << ",\"bag_mb\":" << bag_mb
      << ",\"recorder_cpu_s\":" << rec_cpu << ",\"play_received_small\":" << arrival_small.size()
      << ",\"play_error_mean_us\":" << mean_err
      << ",\"play_error_p99_us\":" << percentile(err_us, 99)
      << ",\"play_error_max_us\":" << percentile(err_us, 100) << ",\"writer_mb_s\":" << writer_mb_s
      << ",\"info_summary_ms\":" << info_summary_ms << ",\"info_scan_ms\":" << info_scan_ms
      << "}\n";
  }
  fs::remove_all(dir);
  return (miss_small || miss_large) ? 1 : 0;
}
