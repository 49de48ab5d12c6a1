// /semantic/priors across two processes (issue 14 target: within 100 ms of the map). This
// process publishes a semantic map on /semantic/map and receives /semantic/priors; a child
// process (this executable again, --role server) runs the semantic_prior component with the
// shipped model. Per map side (256, 512: the shipped campus map, tiled 2 x 2 for 512) and round:
//   uncached: a map the server has not seen (the campus moved to a new origin: a new cache
//             key, the same cells, so the same inference work): inference + transport;
//   cached:   the same map published again (a new stamp): cache hit + transport.
// Latency: from publish() to the priors whose header stamp is that map's, on the steady clock.
// A sample that never arrives within --timeout-s is counted lost (the large-map behaviour).
//
//   semantic_priors_bench [--sides 256,512] [--rounds 10] [--transport shm|udp]
//                         [--shm-kib N] [--timeout-s 10] [--json FILE]
// --transport udp: both processes use a Fast DDS profile with UDPv4 only (two hosts' case);
// --shm-kib: both processes' shared-memory segment (harc's default 8192).
#include <harc/base/error.hpp>
#include <harc/base/tool_main.hpp>
#include <harc/msg/semantic.hpp>
#include <harc/runtime/testing.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "harc/semantic_prior/semantic_map.hpp"
#include "harc/semantic_prior/semantic_msg.hpp"

namespace {

namespace sp = harc::semantic_prior;
using namespace std::chrono_literals;

struct Options {
  std::vector<int> sides{256, 512};
  int rounds = 10;
  std::string transport = "shm";
  int shm_kib = 8192;
  double timeout_s = 10.0;
  std::string json;
  // server role
  bool server = false;
  int domain = 0;
  std::string profile;
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "semantic_priors_bench: %s\nusage: semantic_priors_bench [--sides 256,512] "
               "[--rounds N] [--transport shm|udp] [--shm-kib N] [--timeout-s S] [--json FILE]\n",
               why.c_str());
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    if (a == "--sides") {
      o.sides.clear();
      std::stringstream ss(next());
      for (std::string s; std::getline(ss, s, ',');) o.sides.push_back(std::stoi(s));
    } else if (a == "--rounds") {
      o.rounds = std::stoi(next());
    } else if (a == "--transport") {
      o.transport = next();
      if (o.transport != "shm" && o.transport != "udp") usage("--transport shm|udp");
    } else if (a == "--shm-kib") {
      o.shm_kib = std::stoi(next());
    } else if (a == "--timeout-s") {
      o.timeout_s = std::stod(next());
    } else if (a == "--json") {
      o.json = next();
    } else if (a == "--role") {
      o.server = next() == "server";
    } else if (a == "--domain") {
      o.domain = std::stoi(next());
    } else if (a == "--profile") {
      o.profile = next();
    } else {
      usage("unknown argument " + a);
    }
  }
  for (int s : o.sides)
    if (s < 64 || s > 4096) usage("sides must be 64..4096");
  if (o.rounds < 1 || o.rounds > 1000) usage("--rounds 1..1000");
  return o;
}

harc::ContextOptions context_options(const Options& o, const std::string& name) {
  harc::ContextOptions c;
  c.domain_id = o.domain;
  c.process_name = name;
  c.profile_file = o.profile;
  c.shm_segment_bytes = static_cast<std::size_t>(o.shm_kib) * 1024;
  return c;
}

/// The server process: semantic_prior until stdin closes (the parent exits or is done).
int run_server(const Options& o) {
  harc::Context ctx(context_options(o, "bench_semantic_prior"));
  harc::Container c(ctx);
  c.add("semantic_prior");
  c.start();
  char byte = 0;
  while (read(0, &byte, 1) > 0) {
  }
  c.stop();
  return 0;
}

std::string write_udp_profile() {
  const std::string path = "/tmp/semantic_priors_bench_udp_" + std::to_string(getpid()) + ".xml";
  std::ofstream f(path);
  f << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><profiles>\n"
       "<transport_descriptors><transport_descriptor><transport_id>udp</transport_id>"
       "<type>UDPv4</type></transport_descriptor></transport_descriptors>\n"
       "<participant profile_name=\"udp_only\" is_default_profile=\"true\"><rtps>"
       "<userTransports><transport_id>udp</transport_id></userTransports>"
       "<useBuiltinTransports>false</useBuiltinTransports></rtps></participant>\n"
       "</profiles></dds>\n";
  return path;
}

sp::SemanticMap campus_of_side(int side) {
  const sp::SemanticMap campus =
      sp::read_semantic_map(std::string(HARC_SEMANTIC_MAP_DIR) + "/campus_demo.yaml");
  sp::SemanticMap m;
  m.width = m.height = side;
  m.resolution = campus.resolution;
  for (int r = 0; r < side; ++r)
    for (int c = 0; c < side; ++c)
      m.cells.push_back(campus.at(r % campus.height, c % campus.width));
  return m;
}

struct Stats {
  std::vector<double> ms;
  int lost = 0;
  double quantile(double q) const {
    if (ms.empty()) return -1.0;
    std::vector<double> s = ms;
    std::sort(s.begin(), s.end());
    return s[std::min(s.size() - 1, static_cast<std::size_t>(q * static_cast<double>(s.size())))];
  }
  double max() const { return ms.empty() ? -1.0 : *std::max_element(ms.begin(), ms.end()); }
};

int64_t stamp_ns(const builtin_interfaces::msg::Time& t) {
  return int64_t{t.sec()} * 1'000'000'000 + t.nanosec();
}

int run(int argc, char** argv) {
  Options o = parse(argc, argv);
  if (o.server) return run_server(o);
  o.domain = harc::testing::unique_domain_id();
  if (o.transport == "udp") o.profile = write_udp_profile();

  int to_child[2];
  if (pipe(to_child) != 0) throw harc::IoError("pipe failed");
  const pid_t child = fork();
  if (child == 0) {
    dup2(to_child[0], 0);
    close(to_child[1]);
    std::vector<std::string> args{argv[0],
                                  "--role",
                                  "server",
                                  "--domain",
                                  std::to_string(o.domain),
                                  "--shm-kib",
                                  std::to_string(o.shm_kib)};
    if (!o.profile.empty()) {
      args.push_back("--profile");
      args.push_back(o.profile);
    }
    std::vector<char*> cargs;
    for (auto& a : args) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    execv(argv[0], cargs.data());
    _exit(127);
  }
  close(to_child[0]);

  harc::Context ctx(context_options(o, "bench_map_client"));
  harc::Container c(ctx);
  auto& probe = c.add_as<harc::testing::Probe>("bench_map_client");
  std::mutex m;
  std::map<int64_t, std::chrono::steady_clock::time_point> arrived;  // map stamp -> arrival
  std::size_t priors_bytes = 0;
  probe.create_subscription<harc_msgs::msg::PriorLayers>(
      "/semantic/priors", harc::qos::latched(), [&](const harc_msgs::msg::PriorLayers& p) {
        const auto now = std::chrono::steady_clock::now();
        std::lock_guard<std::mutex> l(m);
        arrived[stamp_ns(p.header().stamp())] = now;
        priors_bytes = 12 * p.occupancy().size();
      });
  auto pub =
      probe.create_publisher<harc_msgs::msg::SemanticMap>("/semantic/map", harc::qos::latched());
  c.start();
  auto wait_until = [](const std::function<bool()>& done, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      if (done()) return true;
      std::this_thread::sleep_for(1ms);
    }
    return done();
  };
  if (!wait_until([&] { return pub.matched_count() >= 1; }, 30.0))
    throw harc::DdsError("the server process never matched /semantic/map");

  // One map through: the server's first inference also warms libtorch up.
  auto send = [&](const sp::SemanticMap& map) -> std::optional<double> {
    const harc::Time stamp = probe.now();
    const int64_t key = stamp.nanoseconds();
    const auto t0 = std::chrono::steady_clock::now();
    pub.publish(sp::map_to_msg(map, stamp, "map"));
    const bool got = wait_until(
        [&] {
          std::lock_guard<std::mutex> l(m);
          return arrived.count(key) > 0;
        },
        o.timeout_s);
    if (!got) return std::nullopt;
    std::lock_guard<std::mutex> l(m);
    return std::chrono::duration<double, std::milli>(arrived[key] - t0).count();
  };
  std::printf("semantic_priors_bench: transport %s, SHM segment %d KiB, %d rounds\n",
              o.transport.c_str(), o.shm_kib, o.rounds);
  std::printf(
      "| map | map bytes | priors bytes | uncached p50 ms | uncached max ms | lost | "
      "cached p50 ms | cached p90 ms | cached max ms | lost |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  std::ostringstream json;
  json << "{\"transport\": \"" << o.transport << "\", \"shm_kib\": " << o.shm_kib
       << ", \"rounds\": " << o.rounds << ", \"maps\": [";
  bool first = true;
  for (int side : o.sides) {
    sp::SemanticMap map = campus_of_side(side);
    map.origin.x = -1.0;
    send(map);  // warm-up, not counted
    Stats uncached, cached;
    for (int r = 0; r < o.rounds; ++r) {
      map.origin.x = 1000.0 + r;  // a new cache key, the same inference work
      if (auto ms = send(map)) uncached.ms.push_back(*ms);
      else ++uncached.lost;
      if (auto ms = send(map)) cached.ms.push_back(*ms);
      else ++cached.lost;
    }
    const std::size_t map_bytes = static_cast<std::size_t>(side) * side;
    std::printf("| %d x %d | %zu | %zu | %.1f | %.1f | %d | %.2f | %.2f | %.2f | %d |\n", side,
                side, map_bytes, priors_bytes, uncached.quantile(0.5), uncached.max(),
                uncached.lost, cached.quantile(0.5), cached.quantile(0.9), cached.max(),
                cached.lost);
    std::fflush(stdout);
    json << (first ? "" : ", ") << "{\"side\": " << side
         << ", \"uncached_p50_ms\": " << uncached.quantile(0.5)
         << ", \"uncached_max_ms\": " << uncached.max() << ", \"uncached_lost\": " << uncached.lost
         << ", \"cached_p50_ms\": " << cached.quantile(0.5)
         << ", \"cached_p90_ms\": " << cached.quantile(0.9)
         << ", \"cached_max_ms\": " << cached.max() << ", \"cached_lost\": " << cached.lost << "}";
    first = false;
  }
  json << "]}\n";
  c.stop();
  close(to_child[1]);
  int status = 0;
  waitpid(child, &status, 0);
  if (!o.profile.empty()) std::remove(o.profile.c_str());
  if (!o.json.empty()) std::ofstream(o.json) << json.str();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return harc::run_tool("semantic_priors_bench", "", [&] { return run(argc, argv); });
}
