// harc node list|info: components per process and host, from the participants' properties
// (harc.process, harc.components, harc.host, harc.pid) and /harc/health.
#include <harc/cli/command.hpp>
#include <harc/introspection/cdr_codec.hpp>
#include <harc/introspection/cli_support.hpp>
#include <harc/introspection/session.hpp>
#include <harc/runtime/signals.hpp>

#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>

namespace harc::cli {
namespace {

using namespace harc::introspection;

constexpr const char* kUsage =
    "usage: harc node list [-v] [--json]\n"
    "       harc node info NAME [--json]\n"
    "NAME is a component instance (demo_talker or /demo_talker).\n"
    "common options: --domain N, --wait S (at most this long for every component's health,\n"
    "default 3 s; health arrives at 1 Hz)\n";

struct NodeView {
  std::string name, process, host;
  int pid = 0;
  std::string participant_guid;
  std::optional<Value> health;  // the latest /harc/health sample of this component
};

const char* state_name(uint64_t s) {
  switch (s) {
    case 1: return "active";
    case 2: return "degraded";
    case 3: return "error";
    case 4: return "finalizing";
    default: return "unknown";
  }
}

/// The nodes on the domain with their health. `wanted` (node info): discovery goes on until
/// that node is among them too, since the others may all have reported before it is seen.
std::map<std::string, NodeView> collect(const Args& a, const std::string& tool,
                                        const std::string& wanted = "") {
  SessionOptions so;
  so.domain_id = a.domain();
  so.tool_name = tool;
  Session s(so);
  std::mutex m;
  std::map<std::string, Value> health;
  std::unique_ptr<Session::Subscription> sub;
  std::string why;
  const auto type = resolve_type("harc_msgs::msg::dds_::Health_", &why);
  if (type) {
    // Best effort, volatile: matches the sensor QoS health is published with.
    sub = s.subscribe("rt/harc/health", "harc_msgs::msg::dds_::Health_", qos::sensor(100),
                      [&](RawSample&& r) {
                        try {
                          auto v = decode_cdr(*type, r.data.data(), r.data.size());
                          auto node = select(v, "node");
                          if (!node) return;
                          std::lock_guard<std::mutex> g(m);
                          health[node->s] = std::move(v);
                        } catch (const CodecError&) {
                          // A malformed health sample shows as "no health", it does not end the
                          // listing.
                        }
                      });
  }
  // Until every discovered component has sent health (1 Hz), at most --wait.
  const auto start = std::chrono::steady_clock::now();
  s.settle(wait_option(a, 3.0), [&](const Graph& graph) {
    if (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(500)) return false;
    std::lock_guard<std::mutex> g(m);
    bool any = false;
    bool found = wanted.empty();
    for (const auto& [guid, p] : graph.participants()) {
      if (p.is_tool) continue;
      for (const auto& c : p.components) {
        any = true;
        found = found || c == wanted;
        if (!health.count(c)) return false;
      }
    }
    return any && found;
  });
  const auto g = s.graph();
  sub.reset();
  std::map<std::string, NodeView> nodes;
  for (const auto& [guid, p] : g.participants()) {
    if (p.is_tool) continue;
    for (const auto& c : p.components) {
      NodeView n;
      n.name = c;
      n.process = p.process.empty() ? p.name : p.process;
      n.host = p.host;
      n.pid = p.pid;
      n.participant_guid = guid;
      nodes[c] = n;
    }
  }
  std::lock_guard<std::mutex> lk(m);
  for (auto& [name, v] : health) {
    auto it = nodes.find(name);
    if (it == nodes.end()) {
      // Health from a participant whose properties we did not see (foreign or late).
      NodeView n;
      n.name = name;
      if (auto p = select(v, "process")) n.process = p->s;
      if (auto h = select(v, "host")) n.host = h->s;
      if (auto pid = select(v, "pid")) n.pid = static_cast<int>(pid->i);
      it = nodes.emplace(name, n).first;
    }
    it->second.health = v;
  }
  return nodes;
}

std::string health_line(const NodeView& n) {
  if (!n.health) return "no health received";
  const auto& h = *n.health;
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s, up %.1f s, %llu callbacks (mean %.3f ms, max %.3f ms)",
                state_name(select(h, "state")->u), select(h, "uptime_s")->f,
                static_cast<unsigned long long>(select(h, "callbacks")->u),
                select(h, "callback_mean_ms")->f, select(h, "callback_max_ms")->f);
  std::string out = buf;
  const auto err = select(h, "last_error");
  if (err && !err->s.empty()) out += ", last error: " + err->s;
  return out;
}

std::string json_node(const NodeView& n) {
  std::string s = "{\"name\":" + to_json(Value::string("/" + n.name)) +
                  ",\"process\":" + to_json(Value::string(n.process)) +
                  ",\"host\":" + to_json(Value::string(n.host)) +
                  ",\"pid\":" + std::to_string(n.pid);
  if (n.health) s += ",\"health\":" + to_json(*n.health);
  return s + "}";
}

int list(const Args& a) {
  const auto nodes = collect(a, "harc node list");
  if (a.flag("--json")) {
    std::cout << "[";
    bool first = true;
    for (const auto& [name, n] : nodes) {
      std::cout << (first ? "" : ",") << json_node(n);
      first = false;
    }
    std::cout << "]\n";
    return 0;
  }
  for (const auto& [name, n] : nodes) {
    std::cout << "/" << name;
    if (a.flag("-v")) {
      std::cout << "  process " << n.process << " (pid " << n.pid << ") on "
                << (n.host.empty() ? "?" : n.host) << ": " << health_line(n);
    }
    std::cout << "\n";
  }
  return 0;
}

int info(const Args& a) {
  if (a.positionals().size() != 2) throw UsageError("node info needs exactly one NAME");
  std::string name = a.positionals()[1];
  if (!name.empty() && name[0] == '/') name = name.substr(1);
  const auto nodes = collect(a, "harc node info", name);
  auto it = nodes.find(name);
  if (it == nodes.end()) {
    std::vector<std::string> names;
    for (const auto& [n, v] : nodes) names.push_back(n);
    std::cerr << "unknown node /" << name;
    const auto near = closest_names(name, names);
    if (!near.empty()) {
      std::cerr << "; did you mean:";
      for (const auto& x : near) std::cerr << " /" << x;
    }
    std::cerr << "\n";
    return 1;
  }
  const auto& n = it->second;
  if (a.flag("--json")) {
    std::cout << json_node(n) << "\n";
    return 0;
  }
  std::cout << "/" << n.name << "\n  process: " << n.process << " (pid " << n.pid
            << ")\n  host: " << n.host << "\n  health: " << health_line(n) << "\n";
  if (n.health) {
    const auto counters = select(*n.health, "counters");
    if (counters && !counters->items.empty()) {
      std::cout << "  counters:\n";
      for (const auto& c : counters->items) {
        std::cout << "    " << select(c, "key")->s << ": " << select(c, "value")->i << "\n";
      }
    }
  }
  return 0;
}

int node_main(const std::vector<std::string>& argv) {
  return run_subcommand("node", argv, {"-v", "--json", "-h", "--help"}, {"--domain", "--wait"},
                        kUsage, {{"list", list}, {"info", info}});
}

}  // namespace
}  // namespace harc::cli

HARC_REGISTER_COMMAND("node", "list components and their health", harc::cli::node_main)
