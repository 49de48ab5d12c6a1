#include "harc/launch/deployment.hpp"

#include <harc/base/yaml.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <functional>
#include <optional>
#include <queue>
#include <set>

namespace harc::launch {

DeploymentError::DeploymentError(std::string file, int line, const std::string& message)
    : DeploymentError(std::move(file), line, 0, message) {}

DeploymentError::DeploymentError(std::string file, int line, int column, const std::string& message)
    : ConfigError(file + (line > 0 ? ":" + std::to_string(line) : std::string()) +
                  (line > 0 && column > 0 ? ":" + std::to_string(column) : std::string()) + ": " +
                  message),
      file_(std::move(file)),
      line_(line),
      column_(line > 0 ? column : 0),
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
  if (process_index.size() == processes.size()) {  // kept by the parser
    const auto it = process_index.find(process_name);
    return it == process_index.end() ? nullptr : &processes[it->second];
  }
  for (const auto& p : processes) {
    if (p.name == process_name) return &p;
  }
  return nullptr;
}

namespace {

namespace yaml = harc::yaml;

// The reading is harc::yaml's (shapes, keys, numbers; messages "FILE:L:C: PATH: why"); the
// checks that only a deployment knows throw DeploymentError at the node they are about, in
// the words an operator knows ("process 'walker' respawn: ...").
[[noreturn]] void fail(const yaml::Node& at, const std::string& message) {
  throw DeploymentError(at.file(), at.line(), at.column(), message);
}

// A harc::yaml error as a DeploymentError: its text is "FILE:LINE:COL: rest" or
// "FILE: rest", and FILE is the name we gave, so the position reads back unambiguously.
DeploymentError as_deployment_error(const yaml::Error& e) {
  return DeploymentError(e.file(), e.line(), e.column(), e.message());
}

// Deployment, host and process names become file names (the profile "<name>-<host>.xml")
// and `--process` arguments: short enough for both.
constexpr std::size_t kMaxDeploymentName = 100;

bool is_name(const std::string& s) {
  return !s.empty() && s.size() <= kMaxDeploymentName &&
         std::all_of(s.begin(), s.end(), [](char c) {
           return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
         });
}

std::string name(const yaml::Node& n, const std::string& what) {
  auto s = n.as_string();
  if (s.size() > kMaxDeploymentName) {
    fail(n, what + ": " + std::to_string(s.size()) + " characters, more than the limit of " +
                std::to_string(kMaxDeploymentName));
  }
  if (!is_name(s)) fail(n, what + ": '" + s + "' is not a name (letters, digits, _ - . only)");
  return s;
}

bool is_ipv4(const std::string& s) {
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

std::string host_list(const Deployment& d) {
  std::string s;
  for (const auto& h : d.hosts) s += (s.empty() ? "" : ", ") + h.name;
  return s;
}

// `components: walker` is a list of one.
std::vector<std::string> string_list(const yaml::Node& n) { return n.as_string_list(true); }

// Entry `k` of a list given as a list or as one scalar, for messages about that entry.
yaml::Node list_entry(const yaml::Node& n, std::size_t k) { return n.is_sequence() ? n[k] : n; }

DiscoveryMode mode(const yaml::Node& n) {
  const auto s = n.as_string();
  if (s == "multicast") return DiscoveryMode::kMulticast;
  if (s == "unicast") return DiscoveryMode::kUnicast;
  if (s == "server") return DiscoveryMode::kServer;
  fail(n, "discovery.mode: '" + s + "' is not one of multicast, unicast, server");
}

void parse_discovery(const yaml::Node& n, Discovery* out) {
  if (n.is_scalar()) {  // `discovery: unicast`
    out->mode = mode(n);
  } else {
    n.expect_map(
        "{mode: multicast|unicast|server, host: NAME, port: 11811, id: 0, shared_memory: true}");
    n.allow_keys({"mode", "host", "port", "id", "lease_duration_s", "announcement_period_s",
                  "shared_memory"});
    if (const auto m = n.find("mode")) out->mode = mode(*m);
    if (const auto h = n.find("host")) out->server_host = name(*h, "discovery.host");
    out->server_port = static_cast<int>(n.get_int("port", out->server_port, 1, 65535));
    out->server_id = static_cast<int>(n.get_int("id", out->server_id, 0, 255));
    out->lease_duration_s = n.get_double("lease_duration_s", out->lease_duration_s, 1.0, 3600.0);
    out->announcement_period_s =
        n.get_double("announcement_period_s", out->announcement_period_s, 0.1, 600.0);
    out->shared_memory = n.get_bool("shared_memory", out->shared_memory);
    if (out->announcement_period_s >= out->lease_duration_s) {
      fail(n, "discovery: announcement_period_s must be shorter than lease_duration_s");
    }
  }
  if (out->mode == DiscoveryMode::kServer && out->server_host.empty()) {
    fail(n, "discovery: mode 'server' needs 'host: NAME' (the host running the server)");
  }
}

void parse_hosts(const yaml::Node& n, Deployment* d) {
  n.expect_map("{nuc: {address: 10.0.0.1, role: compute}}");
  const auto entries = n.entries();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const yaml::Node key = n.key_node(i);
    const yaml::Node& body = entries[i].second;
    Host h;
    h.name = name(key, "host name");
    h.line = key.line();
    const std::string what = "host '" + h.name + "'";
    if (body.is_null()) fail(key, what + ": expected {address: IP, role: TEXT}");
    body.expect_map("{address: 10.0.0.1, role: compute}");
    body.allow_keys({"address", "role"});
    const auto address = body.find("address");
    if (!address) fail(body, what + ": missing 'address' (an IPv4 address)");
    h.address = address->as_string();
    if (!is_ipv4(h.address))
      fail(*address, what + ": address '" + h.address + "' is not an IPv4 address");
    h.role = body.get_string("role", "");
    if (d->find_host(h.name)) fail(key, "host '" + h.name + "' is defined twice");
    d->hosts.push_back(std::move(h));
  }
  if (d->hosts.empty()) fail(n, "hosts: at least one host is needed");
}

RespawnPolicy policy(const yaml::Node& n, const std::string& what) {
  const auto s = n.as_string();
  if (s == "never" || s == "false") return RespawnPolicy::kNever;
  if (s == "on_failure" || s == "true") return RespawnPolicy::kOnFailure;
  if (s == "always") return RespawnPolicy::kAlways;
  fail(n, what + ": policy '" + s + "' is not one of never, on_failure, always");
}

Respawn respawn(const yaml::Node& n, const std::string& process) {
  Respawn r;
  const std::string what = process + " respawn";
  if (n.is_scalar()) {  // `respawn: true|false|on_failure|always|never`
    r.policy = policy(n, what);
    return r;
  }
  n.expect_map("{policy: on_failure, max_restarts: 3, backoff_ms: 500, backoff_max_ms: 8000}");
  n.allow_keys({"policy", "max_restarts", "backoff_ms", "backoff_max_ms"});
  const auto p = n.find("policy");
  r.policy = p ? policy(*p, what) : RespawnPolicy::kOnFailure;
  r.max_restarts = static_cast<int>(n.get_int("max_restarts", r.max_restarts, 0, 1000000));
  r.backoff_ms = static_cast<int>(n.get_int("backoff_ms", r.backoff_ms, 0, 3600000));
  r.backoff_max_ms = static_cast<int>(n.get_int("backoff_max_ms", r.backoff_max_ms, 0, 3600000));
  if (r.backoff_max_ms < r.backoff_ms) {
    fail(n, what + ": backoff_max_ms (" + std::to_string(r.backoff_max_ms) +
                ") is below backoff_ms (" + std::to_string(r.backoff_ms) + ")");
  }
  return r;
}

// Parameter files are relative to the deployment file, so a deploy/ folder moves whole.
std::string resolve(const std::string& path, const std::string& file) {
  namespace fs = std::filesystem;
  if (path.empty() || fs::path(path).is_absolute() || file == "<string>") return path;
  return (fs::path(file).parent_path() / path).lexically_normal().string();
}

// A list longer than this in one process entry is refused (a file is at most
// yaml::kDefaultMaxFileBytes anyway; this keeps the error to the point).
constexpr std::size_t kMaxListEntries = 4096;

std::vector<std::string> bounded_list(const yaml::Node& n, const std::string& what) {
  if (n.is_sequence() && n.size() > kMaxListEntries) {
    fail(n, what + ": " + std::to_string(n.size()) + " entries, more than the limit of " +
                std::to_string(kMaxListEntries));
  }
  return string_list(n);
}

// SROS2's enclave names (harc/security/documents.hpp checks the same at start-up).
bool valid_enclave(const std::string& e) {
  if (e.size() < 2 || e.size() > 200 || e[0] != '/' || e.back() == '/') return false;
  for (std::size_t i = 1; i < e.size(); ++i) {
    const char c = e[i];
    if (c == '/' ? e[i - 1] == '/' : !(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      return false;
  }
  return true;
}

void parse_processes(const yaml::Node& n, Deployment* d) {
  n.expect_sequence("[{name: walker, host: nuc, components: [x]}]");
  if (n.size() > kMaxProcesses) {
    fail(n, "processes: " + std::to_string(n.size()) + " processes, more than the limit of " +
                std::to_string(kMaxProcesses));
  }
  d->processes.reserve(n.size());
  for (const auto& body : n.items()) {
    body.expect_map("{name: walker, host: nuc, components: [walker_arbitration]}");
    Process p;
    p.line = body.line();
    const auto name_node = body.find("name");
    if (!name_node) fail(body, "process: missing 'name'");
    p.name = name(*name_node, "process name");
    const std::string what = "process '" + p.name + "'";
    body.allow_keys({"name", "host", "components", "command", "parameters", "args", "env",
                     "respawn", "depends_on", "stop_timeout_s", "stop_after_dependents",
                     "enclave"});
    if (d->find_process(p.name)) fail(*name_node, "process '" + p.name + "' is defined twice");
    const auto host = body.find("host");
    if (host) {
      p.host = name(*host, what + " host");
      if (!d->find_host(p.host)) {
        fail(*host, what + ": unknown host '" + p.host + "' (hosts: " + host_list(*d) + ")");
      }
    } else if (d->hosts.size() == 1) {
      p.host = d->hosts.front().name;  // one host: nothing to choose
    } else {
      fail(body, what + ": missing 'host' (one of the hosts above)");
    }
    if (const auto c = body.find("components"))
      p.components = bounded_list(*c, what + " components");
    if (const auto c = body.find("command")) p.command = bounded_list(*c, what + " command");
    if (p.components.empty() == p.command.empty()) {
      fail(body,
           what +
               ": give exactly one of 'components: [NAME, ...]' or 'command: [PROGRAM, ARG, ...]'");
    }
    if (const auto params = body.find("parameters")) {
      for (auto& f : bounded_list(*params, what + " parameters")) {
        p.parameters.push_back(resolve(f, d->file));
      }
    }
    if (const auto args = body.find("args")) p.args = bounded_list(*args, what + " args");
    if (!p.command.empty() && (!p.parameters.empty() || !p.args.empty())) {
      fail(body, what +
                     ": 'parameters' and 'args' apply to components; put arguments of a 'command' "
                     "into the command list");
    }
    if (const auto env = body.find("env")) {
      env->expect_map("{NAME: value}");
      for (const auto& [key, value] : env->entries()) p.env[key] = value.as_string();
    }
    if (const auto r = body.find("respawn")) p.respawn = respawn(*r, what);
    if (const auto deps = body.find("depends_on")) {
      p.depends_on = bounded_list(*deps, what + " depends_on");
    }
    p.stop_timeout_s = body.get_double("stop_timeout_s", p.stop_timeout_s, 0.1, 600.0);
    p.stop_after_dependents = body.get_bool("stop_after_dependents", false);
    if (const auto e = body.find("enclave")) {
      p.enclave = e->as_string();
      if (!valid_enclave(p.enclave)) {
        fail(*e, what + ": enclave '" + p.enclave.substr(0, 64) +
                     "' is not an absolute name of [A-Za-z0-9_] tokens (e.g. /walker)");
      }
    }
    d->process_index.emplace(p.name, d->processes.size());
    d->processes.push_back(std::move(p));
  }
  if (d->processes.empty()) fail(n, "processes: the list is empty");
}

void validate(const yaml::Node& root, Deployment* d) {
  const auto& disc = d->discovery;
  if (disc.mode == DiscoveryMode::kServer && !d->find_host(disc.server_host)) {
    const yaml::Node discovery = root.at("discovery");
    fail(discovery.is_map() ? discovery.at("host") : discovery,
         "discovery.host: unknown host '" + disc.server_host + "' (hosts: " + host_list(*d) + ")");
  }
  const auto procs = root.at("processes").items();  // one per d->processes, in order
  for (std::size_t i = 0; i < d->processes.size(); ++i) {
    const auto& p = d->processes[i];
    for (std::size_t k = 0; k < p.depends_on.size(); ++k) {
      const auto& dep = p.depends_on[k];
      const yaml::Node at = list_entry(procs[i].at("depends_on"), k);
      if (dep == p.name) fail(at, "process '" + p.name + "' depends on itself");
      if (!d->find_process(dep)) {
        fail(at, "process '" + p.name + "': depends_on names unknown process '" + dep + "'");
      }
    }
  }
  // Cycle check by an iterative depth-first search (a 60 000-long chain must not exhaust
  // the stack), each process and edge visited once; the error names the cycle in order.
  enum : char { kNew, kOnStack, kDone };
  const std::size_t count = d->processes.size();
  std::vector<std::vector<std::size_t>> deps(count);
  for (std::size_t i = 0; i < count; ++i) {
    for (const auto& dep : d->processes[i].depends_on) {
      deps[i].push_back(d->process_index.at(dep));
    }
  }
  std::vector<char> state(count, kNew);
  std::vector<std::pair<std::size_t, std::size_t>> stack;  // (process, next dependency)
  for (std::size_t root_index = 0; root_index < count; ++root_index) {
    if (state[root_index] != kNew) continue;
    stack.push_back({root_index, 0});
    state[root_index] = kOnStack;
    while (!stack.empty()) {
      auto& [at, next] = stack.back();
      if (next == deps[at].size()) {
        state[at] = kDone;
        stack.pop_back();
        continue;
      }
      const std::size_t dep = deps[at][next++];
      if (state[dep] == kOnStack) {
        std::string cycle;
        std::size_t k = stack.size();
        while (stack[k - 1].first != dep) --k;
        const std::size_t length = stack.size() - k + 1;
        for (std::size_t shown = 0; k <= stack.size(); ++k, ++shown) {
          if (length > 16 && shown == 8) {  // a message, not a dump of a 60 000-long cycle
            cycle += "... (" + std::to_string(length - 16) + " more) -> ";
            k += length - 16;
          }
          cycle += d->processes[stack[k - 1].first].name + " -> ";
        }
        cycle += d->processes[dep].name;
        fail(procs[at], "dependency cycle: " + cycle);
      }
      if (state[dep] == kNew) {
        state[dep] = kOnStack;
        stack.push_back({dep, 0});  // `at`, `next` are not used after this
      }
    }
  }
}

Deployment parse(const yaml::Node& root, const std::string& file) {
  Deployment d;
  d.file = file;
  if (!root.is_map()) {
    fail(root, "expected a mapping with keys name, domain_id, discovery, hosts, processes");
  }
  root.allow_keys({"name", "domain_id", "discovery", "hosts", "processes", "security"});
  if (const auto n = root.find("name")) d.name = name(*n, "name");
  d.domain_id = static_cast<int>(root.get_int("domain_id", d.domain_id, 0, 232));
  if (const auto n = root.find("discovery")) parse_discovery(*n, &d.discovery);
  if (const auto n = root.find("security")) {
    n->expect_map("{keystore: PATH}");
    n->allow_keys({"keystore"});
    const auto ks = n->find("keystore");
    if (!ks) fail(*n, "security: missing 'keystore' (the keystore directory)");
    const std::string path = ks->as_string();
    if (path.empty()) fail(*ks, "security: keystore: an empty path");
    d.keystore = resolve(path, file);
  }
  const auto hosts = root.find("hosts");
  if (!hosts) fail(root, "missing 'hosts' (expected hosts: {NAME: {address: IP, role: TEXT}})");
  parse_hosts(*hosts, &d);
  const auto processes = root.find("processes");
  if (!processes) fail(root, "missing 'processes' (expected a list of {name, host, components})");
  parse_processes(*processes, &d);
  validate(root, &d);
  return d;
}

// Runs one read, turning harc::yaml's errors into DeploymentErrors (same file, line, column).
template <class F>
Deployment reading(F&& read) {
  try {
    return read();
  } catch (const yaml::Error& e) {
    throw as_deployment_error(e);
  }
}

}  // namespace

Deployment parse_deployment(const std::string& text, const std::string& file) {
  return reading([&] { return parse(yaml::load_string(text, file), file); });
}

Deployment load_deployment(const std::string& path) {
  return reading([&] {
    std::optional<yaml::Node> root;
    try {
      root = yaml::load_file(path);
    } catch (const yaml::Error& e) {
      if (e.line() > 0) throw as_deployment_error(e);  // a syntax error, at its position
      throw DeploymentError(path, 0, "cannot read the deployment file: " + e.message());
    }
    return parse(*root, path);
  });
}

std::string enclave_of(const Process& process) {
  return process.enclave.empty() ? "/" + process.name : process.enclave;
}

std::vector<const Process*> start_order(const Deployment& deployment, const std::string& host) {
  if (!host.empty() && !deployment.find_host(host)) {
    std::string hosts;
    for (const auto& h : deployment.hosts) hosts += (hosts.empty() ? "" : ", ") + h.name;
    throw DeploymentError(deployment.file, 0, "unknown host '" + host + "' (hosts: " + hosts + ")");
  }
  // Kahn's algorithm over the whole graph, taking the earliest ready process in file order
  // each time (a min-heap of indexes), so that independent processes keep the order the
  // file gives them. O((processes + edges) log processes).
  const auto& all = deployment.processes;
  std::vector<std::size_t> waiting(all.size(), 0);  // unplaced dependencies
  std::vector<std::vector<std::size_t>> dependents(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    std::set<std::size_t> distinct;  // `depends_on: [a, a]` waits for a once
    for (const auto& dep : all[i].depends_on) {
      const Process* p = deployment.find_process(dep);
      if (!p) throw DeploymentError(deployment.file, 0, "unknown process '" + dep + "'");
      distinct.insert(static_cast<std::size_t>(p - all.data()));
    }
    waiting[i] = distinct.size();
    for (const auto k : distinct) dependents[k].push_back(i);
  }
  std::priority_queue<std::size_t, std::vector<std::size_t>, std::greater<>> ready;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (waiting[i] == 0) ready.push(i);
  }
  std::vector<const Process*> order;
  order.reserve(all.size());
  while (!ready.empty()) {
    const std::size_t i = ready.top();
    ready.pop();
    order.push_back(&all[i]);
    for (const auto k : dependents[i]) {
      if (--waiting[k] == 0) ready.push(k);
    }
  }
  if (order.size() < all.size()) {
    throw DeploymentError(deployment.file, 0, "dependency cycle");  // parse rejects these
  }
  if (host.empty()) return order;
  std::vector<const Process*> mine;
  for (const auto* p : order) {
    if (p->host == host) mine.push_back(p);
  }
  return mine;
}

}  // namespace harc::launch
