#pragma once
// Deployment file model: which hosts exist, which processes run where, how DDS discovers.
// A deployment file is YAML (see docs/cli.md for the full shape):
//
//   name: two_host
//   domain_id: 17
//   discovery: {mode: unicast}            # multicast | unicast | server
//   hosts:
//     nuc: {address: 10.77.0.1, role: compute}
//   processes:
//     - name: walker
//       host: nuc
//       components: [walker_arbitration]
//       parameters: [params/walker.yaml]   # relative to the deployment file
//       env: {HARC_LOG: info}
//       respawn: {policy: on_failure, max_restarts: 3, backoff_ms: 500, backoff_max_ms: 8000}
//       depends_on: [can]
//       stop_after_dependents: true        # on a stop, outlive the processes depending on it
//       enclave: /walker                   # DDS-Security enclave (default /<process name>)
//   security: {keystore: ../keystore}      # optional: every process runs secured
//
// parse_deployment() is pure (text in, model out); every error names file:line:col and what
// was expected there, so an operator fixes the file without reading code. The file is read
// with harc::yaml (bounded, strict: unknown keys, quoted numbers and yes/no are errors).
#include <harc/base/error.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace harc::launch {

/// A malformed or inconsistent deployment file. what() reads "FILE:LINE:COL: message" (as
/// every harc::yaml error), "FILE:LINE: message" without a column, "FILE: message" without a
/// line.
class DeploymentError : public ConfigError {
 public:
  DeploymentError(std::string file, int line, const std::string& message);
  DeploymentError(std::string file, int line, int column, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }      ///< 1-based; 0 when the error is not tied to a line
  int column() const { return column_; }  ///< 1-based; 0 when unknown
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string message_;
};

/// Processes one deployment file may list (a real deployment has tens; the limit keeps a
/// generated or hostile file from costing more than seconds to check).
inline constexpr std::size_t kMaxProcesses = 100000;

enum class DiscoveryMode { kMulticast, kUnicast, kServer };
const char* to_string(DiscoveryMode mode);

struct Discovery {
  DiscoveryMode mode = DiscoveryMode::kMulticast;
  // kServer only: the host that runs the discovery server, its UDP port and server id
  // (the id selects the server's GUID prefix, which 2.9 clients must know).
  std::string server_host;
  int server_port = 11811;
  int server_id = 0;
  // Lease and announcement period (s): short leases make a killed peer disappear quickly.
  double lease_duration_s = 10.0;
  double announcement_period_s = 2.0;
  /// Shared-memory transport between processes of one machine (off: UDP only, e.g. to
  /// test a network path between namespaces of one machine).
  bool shared_memory = true;
};

struct Host {
  std::string name;
  std::string address;  ///< IPv4 dotted quad, used for unicast peers and server locators
  std::string role;     ///< free text (compute, bridge, ...); shown by --dry-run
  int line = 0;
};

enum class RespawnPolicy { kNever, kOnFailure, kAlways };
const char* to_string(RespawnPolicy policy);

struct Respawn {
  RespawnPolicy policy = RespawnPolicy::kNever;
  int max_restarts = 5;        ///< restarts after which the supervisor gives up (>= 0)
  int backoff_ms = 500;        ///< delay before the first restart
  int backoff_max_ms = 10000;  ///< the delay doubles per restart up to this
};

struct Process {
  std::string name;
  std::string host;
  std::vector<std::string> components;  ///< registered component names, for `harc run`
  std::vector<std::string> command;     ///< raw argv instead of components (any program)
  std::vector<std::string> parameters;  ///< parameter files, resolved against the file's dir
  std::vector<std::string> args;        ///< extra arguments appended to `harc run`
  std::map<std::string, std::string> env;
  Respawn respawn;
  std::vector<std::string> depends_on;
  double stop_timeout_s = 5.0;  ///< SIGKILL after this long without exiting
  /// On a stop, signalled only after the processes of its host that depend on it have
  /// exited (default: every process is signalled at once).
  bool stop_after_dependents = false;
  /// DDS-Security enclave when the deployment names a keystore; empty: "/<name>".
  std::string enclave;
  int line = 0;
};

struct Deployment {
  std::string file;  ///< where it was read from ("<string>" for parsed text)
  std::string name;
  int domain_id = 0;
  Discovery discovery;
  /// DDS-Security keystore (resolved against the file's directory); empty: unsecured.
  std::string keystore;
  std::vector<Host> hosts;         ///< in file order
  std::vector<Process> processes;  ///< in file order
  /// Process name -> index into processes (filled by the parser; find_process() searches
  /// linearly when it does not match the list, e.g. for a hand-built Deployment).
  std::unordered_map<std::string, std::size_t> process_index;

  const Host* find_host(const std::string& name) const;
  const Process* find_process(const std::string& name) const;
};

/// The enclave `process` runs in: its `enclave`, else "/<process name>".
std::string enclave_of(const Process& process);

/// Parses and validates deployment text.
/// @param text YAML text; @param file name used in error messages and to resolve relative
/// parameter paths (its directory).
/// @throws DeploymentError with file:line:col for YAML syntax errors, wrong shapes, unknown
/// keys, unknown hosts/dependencies, duplicate names, dependency cycles, bad values.
Deployment parse_deployment(const std::string& text, const std::string& file = "<string>");

/// Reads (harc::yaml::load_file: a regular file of bounded size, so a FIFO or /dev/zero is
/// an error, not a hang) and parses a file. @throws DeploymentError (also when the file
/// cannot be read).
Deployment load_deployment(const std::string& path);

/// The processes of `host` (all hosts when empty) in start order: dependencies first,
/// otherwise file order. A dependency on a process of another host orders nothing here
/// (the other host starts it). @throws DeploymentError for an unknown host.
std::vector<const Process*> start_order(const Deployment& deployment, const std::string& host);

}  // namespace harc::launch
