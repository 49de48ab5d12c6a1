// harc bag record|play|info: MCAP bags of live topics (tools/bag for the format).
#include <harc/bag/mcap_reader.hpp>
#include <harc/bag/mcap_writer.hpp>
#include <harc/bag/playback.hpp>
#include <harc/bag/recorded_qos.hpp>
#include <harc/base/time.hpp>
#include <harc/cli/command.hpp>
#include <harc/introspection/cli_support.hpp>
#include <harc/introspection/dds_types.hpp>
#include <harc/introspection/session.hpp>
#include <harc/introspection/topic_stats.hpp>
#include <harc/introspection/value.hpp>
#include <harc/runtime/names.hpp>
#include <harc/runtime/signals.hpp>

#include <sys/stat.h>

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

namespace harc::cli {
namespace {

using namespace harc::introspection;
using namespace harc::bag;
using Clock = std::chrono::steady_clock;

constexpr const char* kUsage =
    "usage: harc bag record (-a | TOPIC...) -o FILE [--overwrite|-f] [--duration S] [--chunk-kb "
    "K]\n"
    "                       [--max-queue-mb M]\n"
    "       harc bag play FILE [--rate R] [--loop] [--topics T1,T2,...] [--wait S] [--max-gap S]\n"
    "       harc bag info FILE [--json]\n"
    "Bags are MCAP files as rosbag2 writes them: CDR messages, each channel's schema as .msg\n"
    "text (ros2msg), readable by Foxglove, rosbag2 and the mcap tools; play also reads\n"
    "rosbag2's bags (ros2msg or ros2idl schemas, zstd chunks). options: --domain N, --wait S\n"
    "record refuses an existing FILE unless --overwrite (-f). play shortens a pause between\n"
    "two messages to --max-gap S (default 5) and plays a message whose log time goes back at\n"
    "once; it skips damaged records, plays the rest and then exits 1 (info too).\n";

const std::set<std::string> kFlags = {"-a", "--all",  "--loop",      "--json",
                                      "-h", "--help", "--overwrite", "-f"};
const std::set<std::string> kOptions = {"--domain",   "--wait",        "-o",       "--output",
                                        "--duration", "--rate",        "--topics", "--chunk-kb",
                                        "--max-gap",  "--max-queue-mb"};

// ------------------------------------------------------------------ record
struct Pending {
  uint16_t channel;
  RawSample sample;
};

// DDS threads push, one writer thread pops: the disk never blocks a DDS thread.
class RecordQueue {
 public:
  explicit RecordQueue(std::size_t max_bytes) : max_bytes_(max_bytes) {}
  void push(Pending&& p) {
    {
      std::lock_guard<std::mutex> g(m_);
      if (bytes_ + p.sample.data.size() > max_bytes_) {
        ++dropped_;  // counted and reported, never silent
        return;
      }
      bytes_ += p.sample.data.size();
      q_.push_back(std::move(p));
    }
    cv_.notify_one();
  }
  bool pop(std::deque<Pending>& out, std::chrono::milliseconds wait) {
    std::unique_lock<std::mutex> lk(m_);
    cv_.wait_for(lk, wait, [&] { return !q_.empty(); });
    if (q_.empty()) return false;
    out.swap(q_);
    bytes_ = 0;
    return true;
  }
  uint64_t dropped() const { return dropped_; }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<Pending> q_;
  std::size_t bytes_ = 0;
  std::size_t max_bytes_;
  std::atomic<uint64_t> dropped_{0};
};

std::string qos_metadata(const Qos& q) {
  return std::string(q.reliability == Qos::Reliability::kReliable ? "reliable" : "best_effort") +
         "," + (q.durability == Qos::Durability::kTransientLocal ? "transient_local" : "volatile");
}

int record(const Args& a) {
  const auto out = a.value("-o") ? a.value("-o") : a.value("--output");
  if (!out) throw UsageError("bag record needs -o FILE");
  const bool all = a.flag("-a") || a.flag("--all");
  std::vector<std::string> wanted;
  for (std::size_t i = 1; i < a.positionals().size(); ++i)
    wanted.push_back(to_dds_topic(a.positionals()[i]));
  if (all == !wanted.empty()) throw UsageError("bag record needs either -a or a list of topics");
  // As `ros2 bag record`: an existing output is never replaced by accident.
  struct stat existing {};
  if (::lstat(out->c_str(), &existing) == 0 && !(a.flag("--overwrite") || a.flag("-f"))) {
    throw UsageError(*out + " already exists; pass --overwrite (-f) to replace it");
  }
  const double max_mb = a.number("--max-queue-mb", 512, 1, 1 << 20);
  WriterOptions wo;
  wo.chunk_size = static_cast<std::size_t>(a.integer("--chunk-kb", 1024, 1, 1 << 20)) * 1024;
  SessionOptions so;
  so.domain_id = a.domain();
  so.tool_name = "harc bag record";
  Session session(so);
  McapWriter writer(*out, wo);
  RecordQueue queue(static_cast<std::size_t>(max_mb * 1e6));
  std::map<std::string, std::unique_ptr<Session::Subscription>> subs;
  std::map<std::string, uint16_t> channels;
  std::map<std::string, uint16_t> schemas;
  std::mutex writer_mutex;  // channels are added on this thread while the writer thread writes
  std::atomic<bool> stop{false};
  std::atomic<uint64_t> written{0};
  std::thread disk([&] {
    std::deque<Pending> batch;
    while (!stop || queue.pop(batch, std::chrono::milliseconds(0))) {
      if (batch.empty() && !queue.pop(batch, std::chrono::milliseconds(100))) continue;
      std::lock_guard<std::mutex> g(writer_mutex);
      for (auto& p : batch) {
        writer.write(p.channel, static_cast<uint64_t>(p.sample.reception_ns),
                     static_cast<uint64_t>(p.sample.source_ns), p.sample.data.data(),
                     p.sample.data.size());
        ++written;
      }
      batch.clear();
    }
  });
  // Subscribes to every wanted topic as soon as a writer for it is discovered.
  const auto subscribe_new = [&] {
    const auto g = session.graph();
    for (const auto& t : g.topics(false)) {
      if (subs.count(t.topic)) continue;
      if (!all && std::find(wanted.begin(), wanted.end(), t.topic) == wanted.end()) continue;
      if (t.topic == "rt/rosout" || t.publishers == 0) continue;
      const auto type = writer_type(g, t.topic);
      const auto eps = g.endpoints(t.topic);
      const auto qos = reader_qos_for(eps, 1000);
      uint16_t channel = 0;
      {
        std::lock_guard<std::mutex> lk(writer_mutex);
        uint16_t schema = 0;
        if (auto it = schemas.find(type); it != schemas.end()) {
          schema = it->second;
        } else {
          if (const auto found = session.mcap_schema_for(type))
            schema = writer.add_schema(display_type(type), found->encoding, found->text);
          schemas[type] = schema;
        }
        channel = writer.add_channel(
            schema, display_topic(t.topic), "cdr",
            {{"dds_topic", t.topic},
             {"dds_type", type},
             {"qos", qos_metadata(qos)},
             {"offered_qos_profiles",  // for `ros2 bag play`
              rosbag2_qos_profiles({qos.reliability == Qos::Reliability::kReliable,
                                    qos.durability == Qos::Durability::kTransientLocal, ""})}});
      }
      channels[t.topic] = channel;
      subs[t.topic] = session.subscribe(t.topic, type, qos, [&queue, channel](RawSample&& s) {
        queue.push(Pending{channel, std::move(s)});
      });
      std::cerr << "recording " << display_topic(t.topic) << " [" << display_type(type) << "]"
                << (schemas[type] ? "" : " (no schema: not a harc type)") << "\n";
    }
  };
  const auto start = Clock::now();
  const double duration = a.number("--duration", 0, 0, 1e9);  // 0: until Ctrl-C
  const auto first_wait = Clock::now() + wait_option(a);
  while (!shutdown_requested()) {
    subscribe_new();
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    if (duration > 0 && elapsed >= duration) break;
    if (!all && subs.size() < wanted.size() && Clock::now() > first_wait) {
      // Keep waiting (topics may start later), but say which are still missing once.
      static bool said = false;
      if (!said) {
        for (const auto& w : wanted) {
          if (!subs.count(w))
            std::cerr << "waiting for a publisher on " << display_topic(w) << "\n";
        }
        said = true;
      }
    }
    wait_for_shutdown(std::chrono::milliseconds(200));
  }
  uint64_t lost = 0;
  for (auto& [t, s] : subs) lost += s->lost();
  subs.clear();  // no more callbacks
  stop = true;
  disk.join();
  writer.close();
  const auto& st = writer.statistics();
  std::cerr << "recorded " << st.message_count << " messages on " << channels.size()
            << " topics to " << *out << " ("
            << human_bytes(static_cast<double>(writer.bytes_written())) << ")";
  if (queue.dropped() || lost) {
    std::cerr << "; DROPPED " << queue.dropped() << " (queue full) and " << lost
              << " (lost in DDS)";
  }
  std::cerr << "\n";
  return queue.dropped() || lost ? 1 : 0;
}

// ------------------------------------------------------------------ info
std::string stamp_text(uint64_t ns) {
  const std::time_t s = static_cast<std::time_t>(ns / 1000000000ull);
  char buf[64];
  std::tm tm{};
  gmtime_r(&s, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
  char out[96];
  std::snprintf(out, sizeof out, "%s.%03u UTC", buf,
                static_cast<unsigned>((ns / 1000000ull) % 1000));
  return out;
}

int info(const Args& a) {
  if (a.positionals().size() != 2) throw UsageError("bag info needs exactly one FILE");
  const auto& path = a.positionals()[1];
  McapReader r(path);
  const auto& s = r.summary();
  const auto& st = s.statistics;
  const double duration =
      st.message_count ? static_cast<double>(st.message_end_time - st.message_start_time) * 1e-9
                       : 0.0;
  if (a.flag("--json")) {
    std::cout << "{\"file\":" << to_json(Value::string(path)) << ",\"size\":" << s.file_size
              << ",\"indexed\":" << (s.from_summary ? "true" : "false")
              << ",\"messages\":" << st.message_count << ",\"duration_s\":" << duration
              << ",\"start_ns\":" << st.message_start_time << ",\"end_ns\":" << st.message_end_time
              << ",\"chunks\":" << st.chunk_count << ",\"channels\":[";
    bool first = true;
    for (const auto& [id, c] : s.channels) {
      const auto it = st.channel_message_counts.find(id);
      const auto sc = s.schemas.find(c.schema_id);
      std::cout << (first ? "" : ",") << "{\"topic\":" << to_json(Value::string(c.topic))
                << ",\"type\":"
                << to_json(Value::string(sc != s.schemas.end() ? sc->second.name : ""))
                << ",\"messages\":" << (it == st.channel_message_counts.end() ? 0 : it->second)
                << "}";
      first = false;
    }
    std::cout << "],\"problem\":" << to_json(Value::string(s.problem)) << "}\n";
    return s.problem.empty() ? 0 : 1;
  }
  std::cout << "Files:             " << path << "\n"
            << "Bag size:          " << human_bytes(static_cast<double>(s.file_size)) << "\n"
            << "Storage:           mcap (" << (s.profile.empty() ? "no profile" : s.profile)
            << ", written by " << (s.library.empty() ? "?" : s.library) << ")\n"
            << "Index:             "
            << (s.from_summary ? "summary section (no scan)" : "none usable: scanned the file")
            << "\n";
  char dur[32];
  std::snprintf(dur, sizeof dur, "%.3fs", duration);
  std::cout << "Duration:          " << dur << "\n";
  if (st.message_count) {
    std::cout << "Start:             " << stamp_text(st.message_start_time) << "\n"
              << "End:               " << stamp_text(st.message_end_time) << "\n";
  }
  std::cout << "Messages:          " << st.message_count << "\n"
            << "Chunks:            " << st.chunk_count << "\n"
            << "Topic information:\n";
  for (const auto& [id, c] : s.channels) {
    const auto it = st.channel_message_counts.find(id);
    const auto sc = s.schemas.find(c.schema_id);
    std::cout << "  Topic: " << c.topic
              << " | Type: " << (sc != s.schemas.end() ? sc->second.name : "(no schema)")
              << " | Count: " << (it == st.channel_message_counts.end() ? 0 : it->second)
              << " | Serialization Format: " << c.message_encoding << "\n";
  }
  if (!s.problem.empty()) {
    std::cout << "Problem:           " << s.problem << "\n";
    std::cerr << "harc bag info: " << path << ": " << s.problem << "\n";
    return 1;
  }
  return 0;
}

// ------------------------------------------------------------------ play
Qos qos_from_metadata(const std::string& topic, const std::map<std::string, std::string>& md) {
  const RecordedQos r = recorded_qos(md);  // harc's "qos" or rosbag2's offered_qos_profiles
  if (!r.problem.empty()) {
    std::cerr << "harc bag play: " << topic << ": " << r.problem << "; playing it reliable\n";
  }
  Qos q = qos::reliable(100);
  if (!r.reliable) q.best_effort();
  if (r.transient_local) q.transient_local();
  return q;
}

int play(const Args& a) {
  if (a.positionals().size() != 2) throw UsageError("bag play needs exactly one FILE");
  const auto& path = a.positionals()[1];
  const double rate = a.number("--rate", 1.0, 1e-3, 1e3);
  const auto max_gap = from_seconds(a.number("--max-gap", 5.0, 1e-3, 86400.0));
  std::set<std::string> only;
  for (const auto& list : a.values("--topics")) {  // repeatable and comma-separated
    std::stringstream ss(list);
    for (std::string t; std::getline(ss, t, ',');) {
      if (!t.empty()) only.insert(display_topic(to_dds_topic(t)));
    }
  }
  McapReader reader(path);
  const auto& s = reader.summary();
  SessionOptions so;
  so.domain_id = a.domain();
  so.tool_name = "harc bag play";
  Session session(so);
  std::map<uint16_t, std::unique_ptr<Session::Publication>> pubs;
  for (const auto& [id, c] : s.channels) {
    if (!only.empty() && !only.count(c.topic)) continue;
    std::string type;
    if (auto it = c.metadata.find("dds_type"); it != c.metadata.end()) type = it->second;
    if (type.empty()) {
      auto sc = s.schemas.find(c.schema_id);
      if (sc == s.schemas.end()) {
        std::cerr << "harc bag play: skipping " << c.topic << ": no type name in the bag\n";
        continue;
      }
      type = names::type_from_ros(sc->second.name);
    }
    std::string dds_topic;
    if (auto it = c.metadata.find("dds_topic"); it != c.metadata.end()) {
      dds_topic = it->second;
    }
    try {
      dds_topic = to_dds_topic(dds_topic.empty() ? c.topic : dds_topic);  // validates it
    } catch (const UsageError& e) {
      std::cerr << "harc bag play: skipping channel " << id << ": " << e.what() << "\n";
      continue;
    }
    pubs[id] = session.advertise(dds_topic, type, qos_from_metadata(c.topic, c.metadata));
  }
  if (pubs.empty()) {
    std::cerr << "harc bag play: nothing to play (no channel selected)\n";
    return 1;
  }
  // Let subscribers match before the first message, so the start of the bag is not lost.
  session.settle(wait_option(a, 1.0));
  uint64_t played = 0, refused = 0, shortened = 0, backward = 0;
  bool damaged = false;
  TimingStats timing;
  const auto t0 = Clock::now();
  do {
    std::optional<PlaybackClock> clock;
    reader.read_messages([&](const MessageView& m) {
      auto it = pubs.find(m.channel->id);
      if (it == pubs.end()) return !shutdown_requested();
      if (!clock) clock.emplace(m.log_time, Clock::now(), rate, max_gap);
      const auto due = clock->due(m.log_time);
      // Sleep until just before the due time (in slices, to notice Ctrl-C), then yield-spin
      // the last 100 us: timer slack makes a plain sleep ~50-100 us late, and a longer spin
      // would cost a core at 1 kHz.
      while (Clock::now() + std::chrono::microseconds(100) < due) {
        if (shutdown_requested()) return false;
        std::this_thread::sleep_until(std::min(due - std::chrono::microseconds(100),
                                               Clock::now() + std::chrono::milliseconds(100)));
      }
      while (Clock::now() < due) std::this_thread::yield();
      RawBytes payload(m.data, m.data + m.size);
      timing.add(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - due).count());
      if (it->second->publish(payload)) {
        ++played;
      } else {
        ++refused;
      }
      return !shutdown_requested();
    });
    if (clock) {
      shortened += clock->gaps_shortened();
      backward += clock->backward_jumps();
    }
    if (!reader.problem().empty() && !damaged) {  // once, not once per --loop pass
      std::cerr << "harc bag play: " << path << ": damaged: " << reader.problem() << "\n";
      damaged = true;
    }
  } while (a.flag("--loop") && !shutdown_requested());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // reliable delivery of the tail
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "played %llu messages in %.3f s (rate %.3g); timing error mean %.1f us, p99 %.1f "
                "us, max %.1f us\n",
                static_cast<unsigned long long>(played),
                std::chrono::duration<double>(Clock::now() - t0).count(), rate,
                timing.mean_abs_us(), timing.percentile_abs_us(99), timing.max_abs_us());
  std::cerr << buf;
  if (shortened || backward) {
    std::cerr << "harc bag play: log times: " << shortened << " gaps longer than "
              << to_seconds(max_gap) << " s shortened to it, " << backward
              << " jumps back in time played at once\n";
  }
  if (refused) std::cerr << "harc bag play: DDS refused " << refused << " messages\n";
  if (damaged) std::cerr << "harc bag play: the bag is damaged (see above): exit status 1\n";
  return refused || damaged ? 1 : 0;
}

int bag_main(const std::vector<std::string>& argv) {
  install_shutdown_handlers();
  try {
    return run_subcommand("bag", argv, kFlags, kOptions, kUsage,
                          {{"record", record}, {"play", play}, {"info", info}});
  } catch (const BagError& e) {
    std::cerr << "harc bag: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace
}  // namespace harc::cli

HARC_REGISTER_COMMAND("bag", "record, play and inspect MCAP bags", harc::cli::bag_main)
