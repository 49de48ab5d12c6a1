#include "harc/launch/deployment.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

namespace harc::launch {

DeploymentError::DeploymentError(std::string file, int line, const std::string& message)
    : ConfigError(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                         message),
      file_(std::move(file)),
      line_(line),
      message_(message) {}

const char* to_string(DiscoveryMode mode) {
  switch (mode) {
    case DiscoveryMode::kMulticast: return "multicast";
    case DiscoveryMode::kUnicast: return "unicast";
    case DiscoveryMode::kServer: return "server";
  }
  return "?";
}

const char* to_string(RespawnPolicy policy) {
  switch (policy) {
    case RespawnPolicy::kNever: return "never";
    case RespawnPolicy::kOnFailure: return "on_failure";
    case RespawnPolicy::kAlways: return "always";
  }
  return "?";
}

const Host* Deployment::find_host(const std::string& host_name) const {
  for (const auto& h : hosts) {
    if (h.name == host_name) return &h;
  }
  return nullptr;
}

const Process* Deployment::find_process(const std::string& process_name) const {
  for (const auto& p : processes) {
    if (p.name == process_name) return &p;
  }
  return nullptr;
}

namespace {

// One parse: carries the file name so every helper can throw file:line errors.
class Parser {
 public:
  explicit Parser(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const {
    throw DeploymentError(file_, line_of(at), message);
  }

  static int line_of(const YAML::Node& n) {
    if (!n.IsDefined()) return 0;
    const auto mark = n.Mark();
    return mark.line < 0 ? 0 : mark.line + 1;
  }

  void expect_map(const YAML::Node& n, const std::string& what, const std::string& shape) const {
    if (!n.IsMap()) fail(n, what + ": expected a mapping, e.g. " + shape);
  }

  // Unknown keys are errors: a typo ("depend_on") must not silently drop a setting.
  void check_keys(const YAML::Node& map, const std::string& what,
                  const std::vector<std::string>& allowed) const {
    for (const auto& kv : map) {
      const auto key = kv.first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, what + ": unknown key '" + key + "' (expected one of: " + list + ")");
      }
    }
  }

  std::string scalar(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + ": expected a plain value (string or number)");
    return n.Scalar();
  }

  std::string name(const YAML::Node& n, const std::string& what) const {
    auto s = scalar(n, what);
    const bool ok = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
    });
    if (!ok) fail(n, what + ": '" + s + "' is not a name (letters, digits, _ - . only)");
    return s;
  }

  long long integer(const YAML::Node& n, const std::string& what, long long lo,
                    long long hi) const {
    const auto s = scalar(n, what);
    long long v = 0;
    std::size_t used = 0;
    try {
      v = std::stoll(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != s.size()) fail(n, what + ": expected an integer, got '" + s + "'");
    if (v < lo || v > hi) {
      fail(n, what + ": " + s + " is out of range [" + std::to_string(lo) + ", " +
                  std::to_string(hi) + "]");
    }
    return v;
  }

  double real(const YAML::Node& n, const std::string& what, double lo, double hi) const {
    const auto s = scalar(n, what);
    double v = 0.0;
    std::size_t used = 0;
    try {
      v = std::stod(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != s.size() || !(v == v)) {
      fail(n, what + ": expected a number, got '" + s + "'");
    }
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << what << ": " << s << " is out of range [" << lo << ", " << hi << "]";
      fail(n, os.str());
    }
    return v;
  }

  std::vector<std::string> string_list(const YAML::Node& n, const std::string& what) const {
    if (n.IsScalar()) return {n.Scalar()};   // `components: walker` is a list of one
    if (!n.IsSequence()) fail(n, what + ": expected a list, e.g. [a, b]");
    std::vector<std::string> out;
    for (const auto& e : n) out.push_back(scalar(e, what + " entry"));
    return out;
  }

  static bool is_ipv4(const std::string& s) {
    int parts = 0;
    std::size_t i = 0;
    while (i <= s.size()) {
      std::size_t j = s.find('.', i);
      if (j == std::string::npos) j = s.size();
      const auto part = s.substr(i, j - i);
      if (part.empty() || part.size() > 3 ||
          !std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
          std::stoi(part) > 255) {
        return false;
      }
      ++parts;
      i = j + 1;
    }
    return parts == 4;
  }

  Deployment parse(const std::string& text) {
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      throw DeploymentError(file_, e.mark.line + 1, "YAML syntax error: " + e.msg);
    }
    Deployment d;
    d.file = file_;
    if (!root.IsMap()) {
      throw DeploymentError(file_, root.IsDefined() ? line_of(root) : 1,
                            "expected a mapping with keys name, domain_id, discovery, hosts, "
                            "processes");
    }
    check_keys(root, "deployment", {"name", "domain_id", "discovery", "hosts", "processes"});
    if (root["name"]) d.name = name(root["name"], "name");
    if (root["domain_id"]) d.domain_id = static_cast<int>(integer(root["domain_id"], "domain_id", 0, 232));
    if (root["discovery"]) parse_discovery(root["discovery"], &d.discovery);
    if (!root["hosts"]) {
      throw DeploymentError(file_, 1, "missing 'hosts' (expected hosts: {NAME: {address: IP, role: TEXT}})");
    }
    parse_hosts(root["hosts"], &d);
    if (!root["processes"]) {
      throw DeploymentError(file_, 1,
                            "missing 'processes' (expected a list of {name, host, components})");
    }
    parse_processes(root["processes"], &d);
    validate(root, &d);
    return d;
  }

 private:
  void parse_discovery(const YAML::Node& n, Discovery* out) const {
    const std::string shape = "{mode: multicast|unicast|server, host: NAME, port: 11811, id: 0, shared_memory: true}";
    if (n.IsScalar()) {   // `discovery: unicast`
      out->mode = mode(n);
      return;
    }
    expect_map(n, "discovery", shape);
    check_keys(n, "discovery",
               {"mode", "host", "port", "id", "lease_duration_s", "announcement_period_s", "shared_memory"});
    if (n["mode"]) out->mode = mode(n["mode"]);
    if (n["host"]) out->server_host = name(n["host"], "discovery.host");
    if (n["port"]) out->server_port = static_cast<int>(integer(n["port"], "discovery.port", 1, 65535));
    if (n["id"]) out->server_id = static_cast<int>(integer(n["id"], "discovery.id", 0, 255));
    if (n["lease_duration_s"]) {
      out->lease_duration_s = real(n["lease_duration_s"], "discovery.lease_duration_s", 1.0, 3600.0);
    }
    if (n["announcement_period_s"]) {
      out->announcement_period_s =
          real(n["announcement_period_s"], "discovery.announcement_period_s", 0.1, 600.0);
    }
    if (n["shared_memory"]) {
      const auto& sm = n["shared_memory"];
      bool v = true;
      if (!sm.IsScalar() || !YAML::convert<bool>::decode(sm, v)) {
        fail(sm, "discovery.shared_memory: expected true or false");
      }
      out->shared_memory = v;
    }
    if (out->announcement_period_s >= out->lease_duration_s) {
      fail(n, "discovery: announcement_period_s must be shorter than lease_duration_s");
    }
    if (out->mode == DiscoveryMode::kServer && out->server_host.empty()) {
      fail(n, "discovery: mode 'server' needs 'host: NAME' (the host running the server)");
    }
  }

  DiscoveryMode mode(const YAML::Node& n) const {
    const auto s = scalar(n, "discovery.mode");
    if (s == "multicast") return DiscoveryMode::kMulticast;
    if (s == "unicast") return DiscoveryMode::kUnicast;
    if (s == "server") return DiscoveryMode::kServer;
    fail(n, "discovery.mode: '" + s + "' is not one of multicast, unicast, server");
  }

  void parse_hosts(const YAML::Node& n, Deployment* d) const {
    expect_map(n, "hosts", "{nuc: {address: 10.0.0.1, role: compute}}");
    for (const auto& kv : n) {
      Host h;
      h.name = name(kv.first, "host name");
      h.line = line_of(kv.first);
      const auto& body = kv.second;
      const std::string what = "host '" + h.name + "'";
      if (body.IsNull()) fail(kv.first, what + ": expected {address: IP, role: TEXT}");
      expect_map(body, what, "{address: 10.0.0.1, role: compute}");
      check_keys(body, what, {"address", "role"});
      if (!body["address"]) fail(body, what + ": missing 'address' (an IPv4 address)");
      h.address = scalar(body["address"], what + " address");
      if (!is_ipv4(h.address)) {
        fail(body["address"], what + ": address '" + h.address + "' is not an IPv4 address");
      }
      if (body["role"]) h.role = scalar(body["role"], what + " role");
      if (d->find_host(h.name)) fail(kv.first, "host '" + h.name + "' is defined twice");
      d->hosts.push_back(std::move(h));
    }
    if (d->hosts.empty()) fail(n, "hosts: at least one host is needed");
  }

  void parse_processes(const YAML::Node& n, Deployment* d) const {
    if (!n.IsSequence()) {
      fail(n, "processes: expected a list, e.g. [{name: walker, host: nuc, components: [x]}]");
    }
    for (const auto& body : n) {
      expect_map(body, "process", "{name: walker, host: nuc, components: [walker_arbitration]}");
      Process p;
      p.line = line_of(body);
      if (!body["name"]) fail(body, "process: missing 'name'");
      p.name = name(body["name"], "process name");
      const std::string what = "process '" + p.name + "'";
      check_keys(body, what,
                 {"name", "host", "components", "command", "parameters", "args", "env",
                  "respawn", "depends_on", "stop_timeout_s"});
      if (d->find_process(p.name)) fail(body["name"], "process '" + p.name + "' is defined twice");
      if (body["host"]) {
        p.host = name(body["host"], what + " host");
      } else if (d->hosts.size() == 1) {
        p.host = d->hosts.front().name;   // one host: nothing to choose
      } else {
        fail(body, what + ": missing 'host' (one of the hosts above)");
      }
      if (!d->find_host(p.host)) {
        fail(body["host"], what + ": unknown host '" + p.host + "' (hosts: " + host_list(*d) + ")");
      }
      if (body["components"]) p.components = string_list(body["components"], what + " components");
      if (body["command"]) p.command = string_list(body["command"], what + " command");
      if (p.components.empty() == p.command.empty()) {
        fail(body, what + ": give exactly one of 'components: [NAME, ...]' or 'command: [PROGRAM, ARG, ...]'");
      }
      if (body["parameters"]) {
        for (auto& f : string_list(body["parameters"], what + " parameters")) {
          p.parameters.push_back(resolve(f));
        }
      }
      if (body["args"]) p.args = string_list(body["args"], what + " args");
      if (!p.command.empty() && (!p.parameters.empty() || !p.args.empty())) {
        fail(body, what + ": 'parameters' and 'args' apply to components; put arguments of a 'command' into the command list");
      }
      if (body["env"]) {
        expect_map(body["env"], what + " env", "{NAME: value}");
        for (const auto& e : body["env"]) {
          p.env[scalar(e.first, what + " env name")] = scalar(e.second, what + " env value");
        }
      }
      if (body["respawn"]) p.respawn = respawn(body["respawn"], what);
      if (body["depends_on"]) p.depends_on = string_list(body["depends_on"], what + " depends_on");
      if (body["stop_timeout_s"]) {
        p.stop_timeout_s = real(body["stop_timeout_s"], what + " stop_timeout_s", 0.1, 600.0);
      }
      d->processes.push_back(std::move(p));
    }
    if (d->processes.empty()) fail(n, "processes: the list is empty");
  }

  Respawn respawn(const YAML::Node& n, const std::string& process) const {
    Respawn r;
    const std::string what = process + " respawn";
    if (n.IsScalar()) {   // `respawn: true|false|on_failure|always|never`
      r.policy = policy(n, what);
      return r;
    }
    expect_map(n, what, "{policy: on_failure, max_restarts: 3, backoff_ms: 500, backoff_max_ms: 8000}");
    check_keys(n, what, {"policy", "max_restarts", "backoff_ms", "backoff_max_ms"});
    r.policy = n["policy"] ? policy(n["policy"], what) : RespawnPolicy::kOnFailure;
    if (n["max_restarts"]) r.max_restarts = static_cast<int>(integer(n["max_restarts"], what + ".max_restarts", 0, 1000000));
    if (n["backoff_ms"]) r.backoff_ms = static_cast<int>(integer(n["backoff_ms"], what + ".backoff_ms", 0, 3600000));
    if (n["backoff_max_ms"]) r.backoff_max_ms = static_cast<int>(integer(n["backoff_max_ms"], what + ".backoff_max_ms", 0, 3600000));
    if (r.backoff_max_ms < r.backoff_ms) {
      fail(n, what + ": backoff_max_ms (" + std::to_string(r.backoff_max_ms) +
                  ") is below backoff_ms (" + std::to_string(r.backoff_ms) + ")");
    }
    return r;
  }

  RespawnPolicy policy(const YAML::Node& n, const std::string& what) const {
    const auto s = scalar(n, what + " policy");
    if (s == "never" || s == "false") return RespawnPolicy::kNever;
    if (s == "on_failure" || s == "true") return RespawnPolicy::kOnFailure;
    if (s == "always") return RespawnPolicy::kAlways;
    fail(n, what + ": policy '" + s + "' is not one of never, on_failure, always");
  }

  // Parameter files are relative to the deployment file, so a deploy/ folder moves whole.
  std::string resolve(const std::string& path) const {
    namespace fs = std::filesystem;
    if (path.empty() || fs::path(path).is_absolute() || file_ == "<string>") return path;
    return (fs::path(file_).parent_path() / path).lexically_normal().string();
  }

  static std::string host_list(const Deployment& d) {
    std::string s;
    for (const auto& h : d.hosts) s += (s.empty() ? "" : ", ") + h.name;
    return s;
  }

  void validate(const YAML::Node& root, Deployment* d) const {
    const auto& disc = d->discovery;
    if (disc.mode == DiscoveryMode::kServer && !d->find_host(disc.server_host)) {
      fail(root["discovery"]["host"], "discovery.host: unknown host '" + disc.server_host +
                                          "' (hosts: " + host_list(*d) + ")");
    }
    const auto procs = root["processes"];
    for (std::size_t i = 0; i < d->processes.size(); ++i) {
      const auto& p = d->processes[i];
      for (std::size_t k = 0; k < p.depends_on.size(); ++k) {
        const auto& dep = p.depends_on[k];
        if (dep == p.name) fail(procs[i]["depends_on"], "process '" + p.name + "' depends on itself");
        if (!d->find_process(dep)) {
          fail(procs[i]["depends_on"],
               "process '" + p.name + "': depends_on names unknown process '" + dep + "'");
        }
      }
    }
    // Cycle check by depth-first search; the error names the cycle in order.
    std::map<std::string, int> state;   // 0 new, 1 on stack, 2 done
    std::vector<std::string> stack;
    std::function<void(const Process&)> visit = [&](const Process& p) {
      state[p.name] = 1;
      stack.push_back(p.name);
      for (const auto& dep : p.depends_on) {
        if (state[dep] == 1) {
          std::string cycle;
          auto it = std::find(stack.begin(), stack.end(), dep);
          for (; it != stack.end(); ++it) cycle += *it + " -> ";
          cycle += dep;
          throw DeploymentError(file_, p.line, "dependency cycle: " + cycle);
        }
        if (state[dep] == 0) visit(*d->find_process(dep));
      }
      stack.pop_back();
      state[p.name] = 2;
    };
    for (const auto& p : d->processes) {
      if (state[p.name] == 0) visit(p);
    }
  }

  std::string file_;
};

}  // namespace

Deployment parse_deployment(const std::string& text, const std::string& file) {
  return Parser(file).parse(text);
}

Deployment load_deployment(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DeploymentError(path, 0, "cannot read the deployment file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_deployment(ss.str(), path);
}

std::vector<const Process*> start_order(const Deployment& deployment, const std::string& host) {
  if (!host.empty() && !deployment.find_host(host)) {
    std::string hosts;
    for (const auto& h : deployment.hosts) hosts += (hosts.empty() ? "" : ", ") + h.name;
    throw DeploymentError(deployment.file, 0, "unknown host '" + host + "' (hosts: " + hosts + ")");
  }
  // Kahn's algorithm over the whole graph, picking the earliest ready process in file
  // order each time, so that independent processes keep the order the file gives them.
  std::vector<const Process*> all;
  for (const auto& p : deployment.processes) all.push_back(&p);
  std::set<std::string> placed;
  std::vector<const Process*> order;
  while (order.size() < all.size()) {
    bool progressed = false;
    for (const auto* p : all) {
      if (placed.count(p->name)) continue;
      const bool ready = std::all_of(p->depends_on.begin(), p->depends_on.end(),
                                     [&](const std::string& dep) { return placed.count(dep) > 0; });
      if (ready) {
        placed.insert(p->name);
        order.push_back(p);
        progressed = true;
        break;
      }
    }
    if (!progressed) throw DeploymentError(deployment.file, 0, "dependency cycle");   // parse rejects these
  }
  if (host.empty()) return order;
  std::vector<const Process*> mine;
  for (const auto* p : order) {
    if (p->host == host) mine.push_back(p);
  }
  return mine;
}

}  // namespace harc::launch
