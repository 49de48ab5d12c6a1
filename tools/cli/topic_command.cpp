// harc topic list|info|echo|hz|bw|delay|pub|type|find: looks at DDS topics from a terminal, without
// compile-time knowledge of their types (see tools/introspection).
#include <harc/base/file.hpp>
#include <harc/base/yaml.hpp>
#include <harc/cli/command.hpp>
#include <harc/introspection/cdr_codec.hpp>
#include <harc/introspection/cli_support.hpp>
#include <harc/introspection/session.hpp>
#include <harc/introspection/topic_stats.hpp>
#include <harc/runtime/names.hpp>
#include <harc/runtime/signals.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

namespace harc::cli {
namespace {

using namespace harc::introspection;
using Clock = std::chrono::steady_clock;

constexpr const char* kUsage =
    "usage: harc topic list [-v] [--all] [--json]\n"
    "       harc topic info TOPIC [--json]\n"
    "       harc topic echo TOPIC [-n N] [--field a.b.c] [--json] [--max-elements K] [--timeout "
    "S]\n"
    "       harc topic hz TOPIC [--window N] [--duration S]\n"
    "       harc topic bw TOPIC [--window N] [--duration S]\n"
    "       harc topic delay TOPIC [--window N] [--duration S]\n"
    "       harc topic pub TOPIC TYPE YAML [--rate HZ | --once] [-n N] [--qos "
    "reliable|sensor|latched|control[:MS]]\n"
    "       harc topic type TOPIC\n"
    "       harc topic find TYPE\n"
    "common options: --domain N, --wait S (discovery time, default 2 s)\n"
    "TOPIC is a ROS-style name (/walker/odom); TYPE is pkg/msg/Name or a wire name;\n"
    "YAML is the message (`harc topic pub TOPIC TYPE --template` prints its shape).\n";

const std::set<std::string> kFlags = {"-v",         "--all", "--json", "--once",
                                      "--template", "-h",    "--help"};
const std::set<std::string> kOptions = {"--domain",       "--wait",    "-n",       "--field",
                                        "--max-elements", "--timeout", "--window", "--duration",
                                        "--rate",         "--qos",     "--file"};

SessionOptions session_options(const Args& a, const std::string& what) {
  SessionOptions o;
  o.domain_id = a.domain();
  o.tool_name = "harc topic " + what;
  return o;
}

std::string json_string(const std::string& s) { return to_json(Value::string(s)); }

// Waits for discovery; returns early once `topic` has a writer (when given).
Graph discover(Session& s, const Args& a, const std::string& dds_topic = "") {
  const auto wait = wait_option(a);
  if (dds_topic.empty()) {
    s.settle(wait);
  } else {
    s.settle(wait, [&](const Graph& g) {
      for (const auto& e : g.endpoints(dds_topic)) {
        if (e.is_writer) return true;
      }
      return false;
    });
    s.settle(std::chrono::milliseconds(200));  // let the other endpoints of the topic arrive too
  }
  return s.graph();
}

int list(const Args& a) {
  Session s(session_options(a, "list"));
  const auto g = discover(s, a);
  const auto topics = g.topics(a.flag("--all"));
  if (a.flag("--json")) {
    std::cout << "[";
    for (std::size_t i = 0; i < topics.size(); ++i) {
      const auto& t = topics[i];
      std::cout << (i ? "," : "") << "{\"name\":" << json_string(display_topic(t.topic))
                << ",\"types\":[";
      for (std::size_t k = 0; k < t.types.size(); ++k)
        std::cout << (k ? "," : "") << json_string(display_type(t.types[k]));
      std::cout << "],\"publishers\":" << t.publishers << ",\"subscribers\":" << t.subscribers
                << ",\"hosts\":[";
      for (std::size_t k = 0; k < t.hosts.size(); ++k)
        std::cout << (k ? "," : "") << json_string(t.hosts[k]);
      std::cout << "]}";
    }
    std::cout << "]\n";
    return 0;
  }
  for (const auto& t : topics) {
    std::cout << display_topic(t.topic);
    if (a.flag("-v")) {
      std::cout << " [";
      for (std::size_t k = 0; k < t.types.size(); ++k)
        std::cout << (k ? ", " : "") << display_type(t.types[k]);
      std::cout << "] " << t.publishers << " publisher" << (t.publishers == 1 ? "" : "s") << ", "
                << t.subscribers << " subscriber" << (t.subscribers == 1 ? "" : "s") << ", hosts:";
      for (const auto& h : t.hosts) std::cout << " " << h;
      if (t.types.size() > 1) std::cout << "  (TYPE MISMATCH: these endpoints cannot match)";
    }
    std::cout << "\n";
  }
  return 0;
}

int info(const Args& a) {
  if (a.positionals().size() != 2) throw UsageError("topic info needs exactly one TOPIC");
  const auto topic = to_dds_topic(a.positionals()[1]);
  Session s(session_options(a, "info"));
  const auto g = discover(s, a);  // the whole wait: info shows every endpoint, not the first
  if (g.endpoints(topic).empty()) return unknown_topic(std::cerr, g, topic);
  const auto bad = g.incompatibilities(topic);
  if (a.flag("--json")) {
    std::cout << "{\"name\":" << json_string(display_topic(topic)) << ",\"endpoints\":[";
    const auto eps = g.endpoints(topic);
    for (std::size_t i = 0; i < eps.size(); ++i) {
      const auto& e = eps[i];
      const auto* p = g.participant(e.participant_guid);
      std::cout << (i ? "," : "") << "{\"kind\":\"" << (e.is_writer ? "publisher" : "subscription")
                << "\",\"type\":" << json_string(display_type(e.type_name))
                << ",\"host\":" << json_string(g.host_of(e))
                << ",\"process\":" << json_string(p ? p->process : "")
                << ",\"pid\":" << (p ? p->pid : 0) << ",\"guid\":" << json_string(e.guid)
                << ",\"qos\":" << json_string(e.qos.describe()) << "}";
    }
    std::cout << "],\"incompatible\":[";
    for (std::size_t i = 0; i < bad.size(); ++i) {
      std::cout << (i ? "," : "") << "{\"publisher\":" << json_string(bad[i].writer.guid)
                << ",\"subscription\":" << json_string(bad[i].reader.guid) << ",\"reasons\":[";
      for (std::size_t k = 0; k < bad[i].reasons.size(); ++k)
        std::cout << (k ? "," : "") << json_string(bad[i].reasons[k]);
      std::cout << "]}";
    }
    std::cout << "]}\n";
    return 0;
  }
  std::cout << "Topic: " << display_topic(topic) << "\n";
  bool conflict = false;
  std::cout << "Type: " << display_type(writer_type(g, topic, &conflict))
            << (conflict ? " (writers disagree!)" : "") << "\n";
  print_endpoints(std::cout, g, topic);
  if (!bad.empty()) {
    std::cout << "\nIncompatible pairs (these never exchange data):\n";
    for (const auto& b : bad) {
      const auto* wp = g.participant(b.writer.participant_guid);
      const auto* rp = g.participant(b.reader.participant_guid);
      std::cout << "  publisher in " << (wp ? wp->process : "?") << "@" << g.host_of(b.writer)
                << " -> subscription in " << (rp ? rp->process : "?") << "@" << g.host_of(b.reader)
                << ":\n";
      for (const auto& r : b.reasons) std::cout << "    " << r << "\n";
    }
  }
  return 0;
}

// Shared by echo/hz/bw/delay: discover the topic, subscribe raw with matching QoS.
struct Tap {
  std::unique_ptr<Session> session;
  Graph graph;
  std::string topic, type;
  std::unique_ptr<Session::Subscription> sub;
  std::mutex m;
  std::condition_variable cv;
  std::deque<RawSample> queue;
};

int open_tap(Tap& tap, const Args& a, const std::string& what) {
  if (a.positionals().size() != 2) throw UsageError("topic " + what + " needs exactly one TOPIC");
  tap.topic = to_dds_topic(a.positionals()[1]);
  tap.session = std::make_unique<Session>(session_options(a, what));
  tap.graph = discover(*tap.session, a, tap.topic);
  tap.type = writer_type(tap.graph, tap.topic);
  if (tap.type.empty()) return unknown_topic(std::cerr, tap.graph, tap.topic);
  const auto qos = reader_qos_for(tap.graph.endpoints(tap.topic), 100);
  tap.sub = tap.session->subscribe(tap.topic, tap.type, qos, [&tap](RawSample&& s) {
    {
      std::lock_guard<std::mutex> g(tap.m);
      tap.queue.push_back(std::move(s));
      if (tap.queue.size() > 10000) tap.queue.pop_front();  // a slow terminal must not grow memory
    }
    tap.cv.notify_one();
  });
  return 0;
}

// Pops the next sample, or nullopt at the deadline / on Ctrl-C.
std::optional<RawSample> next(Tap& tap, std::optional<Clock::time_point> deadline) {
  std::unique_lock<std::mutex> lk(tap.m);
  while (tap.queue.empty()) {
    if (shutdown_requested()) return std::nullopt;
    if (deadline && Clock::now() >= *deadline) return std::nullopt;
    tap.cv.wait_for(lk, std::chrono::milliseconds(50));
  }
  auto s = std::move(tap.queue.front());
  tap.queue.pop_front();
  return s;
}

std::optional<Clock::time_point> deadline_from(const Args& a, const char* option) {
  if (!a.value(option)) return std::nullopt;
  return Clock::now() +
         std::chrono::milliseconds(static_cast<long long>(a.number(option, 0, 0, 1e6) * 1000));
}

int echo(const Args& a) {
  Tap tap;
  if (int rc = open_tap(tap, a, "echo")) return rc;
  std::string why;
  const auto desc = resolve_type(tap.type, &why, tap.session.get());
  if (!desc) {
    std::cerr << "harc topic echo: " << why << "\n";
    std::cout << "Topic: " << display_topic(tap.topic) << "\n";
    print_endpoints(std::cout, tap.graph, tap.topic);
    return 1;
  }
  const long long n = a.integer("-n", 0, 0, 1LL << 40);
  PrintOptions po;
  po.max_elements = static_cast<std::size_t>(a.integer("--max-elements", 0, 0, 1LL << 32));
  const auto field = a.value("--field");
  const bool json = a.flag("--json");
  const auto deadline = deadline_from(a, "--timeout");
  long long printed = 0, bad = 0;
  while (n == 0 || printed < n) {
    auto s = next(tap, deadline);
    if (!s) break;
    try {
      auto v = decode_cdr(*desc, s->data.data(), s->data.size());
      if (field) {
        auto sel = select(v, *field);
        if (!sel) {
          std::cerr << "harc topic echo: no field '" << *field << "' in " << display_type(tap.type)
                    << "\n";
          return 1;
        }
        v = *sel;
      }
      if (json) {
        std::cout << to_json(v, po) << "\n";
      } else {
        std::cout << to_yaml(v, po) << "---\n";
      }
      std::cout.flush();
      ++printed;
    } catch (const CodecError& e) {
      ++bad;
      std::cerr << "harc topic echo: undecodable sample (" << s->data.size()
                << " bytes): " << e.what() << "\n";
    }
  }
  if (bad) std::cerr << "harc topic echo: " << bad << " samples could not be decoded\n";
  if (n > 0 && printed < n) {
    std::cerr << "harc topic echo: received " << printed << " of " << n << " samples\n";
    return 1;
  }
  return 0;
}

int meter(const Args& a, const std::string& what) {
  Tap tap;
  if (int rc = open_tap(tap, a, what)) return rc;
  const auto window =
      static_cast<std::size_t>(a.integer("--window", what == "hz" ? 100 : 100, 2, 1000000));
  TypeDescPtr desc;
  if (what == "delay") {
    std::string why;
    desc = resolve_type(tap.type, &why, tap.session.get());
    if (!desc) {
      std::cerr << "harc topic delay: " << why << "\n";
      return 1;
    }
  }
  RateMeter rate(window);
  BandwidthMeter bw(window);
  Window delay(window);
  const auto deadline = deadline_from(a, "--duration");
  auto next_report = Clock::now() + std::chrono::seconds(1);
  std::size_t count = 0;
  for (;;) {
    auto s = next(tap, std::min(deadline.value_or(next_report), next_report));
    if (s) {
      ++count;
      rate.arrival(s->reception_ns);
      bw.sample(s->reception_ns, s->data.size());
      if (desc) {
        try {
          const auto v = decode_cdr(*desc, s->data.data(), s->data.size());
          const auto sec = select(v, "header.stamp.sec"), nsec = select(v, "header.stamp.nanosec");
          if (!sec || !nsec) {
            std::cerr << "harc topic delay: " << display_type(tap.type) << " has no header.stamp\n";
            return 1;
          }
          const double stamp = static_cast<double>(sec->i) + static_cast<double>(nsec->u) * 1e-9;
          delay.add(static_cast<double>(s->reception_ns) * 1e-9 - stamp);
        } catch (const CodecError& e) {
          std::cerr << "harc topic delay: undecodable sample: " << e.what() << "\n";
        }
      }
    }
    const auto now = Clock::now();
    if (now >= next_report || (deadline && now >= *deadline)) {
      next_report = now + std::chrono::seconds(1);
      if (count == 0) {
        std::cout << "no new messages\n";
      } else if (what == "hz") {
        std::cout << rate.report() << "\n";
      } else if (what == "bw") {
        std::cout << bw.report() << "\n";
      } else {
        const auto d = delay.stats();
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "average delay: %.6fs\n  min: %.6fs max: %.6fs std dev: %.6fs window: %zu",
                      d.mean, d.min, d.max, d.stddev, d.samples);
        std::cout << buf << "\n";
      }
      std::cout.flush();
    }
    if (shutdown_requested() || (deadline && Clock::now() >= *deadline)) break;
  }
  return count > 0 ? 0 : 1;
}

// The runtime's presets by name; control[:MS] is qos::control (reliable, deadline MS,
// default 50, and the preset's liveliness lease), so that a terminal can feed a control
// topic. The tool's writer keeps the last 10 samples whatever the preset.
Qos qos_named(const std::string& name) {
  Qos q;
  if (name == "reliable") {
    q = qos::reliable();
  } else if (name == "latched") {
    q = qos::latched();
  } else if (name == "control" || name.rfind("control:", 0) == 0) {
    double ms = 50;
    if (name.size() > 8) {
      char* end = nullptr;
      ms = std::strtod(name.c_str() + 8, &end);
      if (*end != '\0' || !(ms >= 1 && ms <= 60000)) {
        throw UsageError("--qos " + name + ": the deadline is milliseconds in [1, 60000]");
      }
    }
    q = qos::control(Duration(std::llround(ms * 1e6)));
  } else if (name == "sensor") {
    q = qos::sensor();
  } else {
    throw UsageError("--qos: '" + name + "' is not one of reliable, sensor, latched, control[:MS]");
  }
  return q.keep_last(10);
}

int pub(const Args& a) {
  const auto& p = a.positionals();
  if (p.size() < 3) throw UsageError("topic pub needs TOPIC TYPE YAML");
  const auto topic = to_dds_topic(p[1]);
  const auto type = names::type_from_ros(p[2]);
  std::string why;
  const auto desc = resolve_type(type, &why);
  if (!desc) {
    std::cerr << "harc topic pub: " << why << "\n";
    return 1;
  }
  if (a.flag("--template")) {
    std::cout << yaml_template(*desc) << "\n";
    return 0;
  }
  std::string text, source = "<command line>";
  if (auto file = a.value("--file")) {
    try {  // bounded, and only a regular file: a directory, FIFO or /dev/zero is refused
      text = read_file(*file, yaml::kDefaultMaxFileBytes);
    } catch (const harc::Error& e) {
      throw UsageError(std::string("--file: ") + e.what());
    }
    source = *file;
  } else if (p.size() == 4) {
    text = p[3];
  } else if (p.size() == 3) {
    text = "{}";
  } else {
    throw UsageError("topic pub: too many arguments (quote the YAML message)");
  }
  RawBytes payload;
  try {
    payload = encode_cdr_yaml(*desc, text, source);
  } catch (const CodecError& e) {
    std::cerr << "harc topic pub: " << e.what() << "\n";
    return 2;
  }
  const bool once = a.flag("--once");
  const double rate = a.number("--rate", 1.0, 0.001, 100000.0);
  const long long n = once ? 1 : a.integer("-n", 0, 0, 1LL << 40);
  Session s(session_options(a, "pub"));
  const Qos qos = qos_named(a.value("--qos").value_or("reliable"));
  if (qos.deadline && !once && 1.0 / rate > to_seconds(*qos.deadline)) {
    std::cerr
        << "harc topic pub: warning: --rate " << rate << " Hz misses the "
        << to_seconds(*qos.deadline) * 1e3
        << " ms deadline; subscribers will report it (and a watchdog may stop its actuator)\n";
  }
  auto pub = s.advertise(topic, type, qos);
  // Give subscribers a moment to match, so a single message is not published into the void.
  const auto match_deadline = Clock::now() + wait_option(a);
  while (pub->matched() == 0 && Clock::now() < match_deadline && !shutdown_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::cout << "publisher: beginning loop (" << pub->matched() << " subscriber"
            << (pub->matched() == 1 ? "" : "s") << " matched)\n";
  const auto period = std::chrono::nanoseconds(static_cast<long long>(1e9 / rate));
  auto due = Clock::now();
  for (long long i = 0; n == 0 || i < n; ++i) {
    if (shutdown_requested()) break;
    if (!pub->publish(payload)) {
      std::cerr << "harc topic pub: DDS refused the sample\n";
      return 1;
    }
    std::cout << "publishing #" << i + 1 << ": "
              << to_json(decode_cdr(*desc, payload.data(), payload.size())) << "\n";
    std::cout.flush();
    if (n != 0 && i + 1 == n) break;
    due += period;
    while (Clock::now() < due && !shutdown_requested()) {
      std::this_thread::sleep_for(
          std::min<Clock::duration>(due - Clock::now(), std::chrono::milliseconds(50)));
    }
  }
  // Reliable delivery of the last samples before the participant goes away.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  return 0;
}

int type(const Args& a) {
  if (a.positionals().size() != 2) throw UsageError("topic type needs exactly one TOPIC");
  const auto topic = to_dds_topic(a.positionals()[1]);
  Session s(session_options(a, "type"));
  const auto g = discover(s, a, topic);
  const auto endpoints = g.endpoints(topic);
  if (endpoints.empty()) return unknown_topic(std::cerr, g, topic);
  std::set<std::string> types;
  for (const auto& e : endpoints) types.insert(display_type(e.type_name));
  for (const auto& t : types) std::cout << t << "\n";
  return 0;
}

int find(const Args& a) {
  if (a.positionals().size() != 2) throw UsageError("topic find needs exactly one TYPE");
  const std::string& wanted = a.positionals()[1];  // pkg/msg/Name or the wire name
  Session s(session_options(a, "find"));
  const auto g = discover(s, a);
  for (const auto& t : g.topics()) {
    for (const auto& type : t.types) {
      if (type == wanted || display_type(type) == wanted) {
        std::cout << display_topic(t.topic) << "\n";
        break;
      }
    }
  }
  return 0;
}

int topic_main(const std::vector<std::string>& argv) {
  install_shutdown_handlers();
  const auto meter_as = [](const char* what) {
    return [what](const Args& a) { return meter(a, what); };
  };
  return run_subcommand("topic", argv, kFlags, kOptions, kUsage,
                        {{"list", list},
                         {"info", info},
                         {"echo", echo},
                         {"hz", meter_as("hz")},
                         {"bw", meter_as("bw")},
                         {"delay", meter_as("delay")},
                         {"pub", pub},
                         {"type", type},
                         {"find", find}});
}

}  // namespace
}  // namespace harc::cli

HARC_REGISTER_COMMAND("topic", "list, inspect, echo, measure and publish topics",
                      harc::cli::topic_main)
