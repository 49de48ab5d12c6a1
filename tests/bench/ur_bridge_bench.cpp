// ur_bridge streaming benchmark: the controller simulator in a child process streams RTDE at
// 500 Hz; ur_bridge and a subscriber run in this process over DDS. Reports
//   missed packets  sent by the controller vs received by the bridge vs delivered over DDS,
//                   plus packages the controller itself skipped (timestamp gaps)
//   latency         RTDE package read by the bridge → JointState delivered to a subscriber
//                   callback (header.stamp is the bridge's reception time, system clock)
//   CPU             this process (bridge + DDS + subscriber) as % of one core
// Usage: ur_bridge_bench [--seconds 60] [--json out.json]
#include <harc/msg/common.hpp>
#include <harc/msg/manipulator.hpp>
#include <harc/runtime/testing.hpp>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <thread>
#include <vector>

#include "harc/ur/tcp.hpp"
#include "harc/ur_sim/ur_controller_sim.hpp"

using namespace std::chrono;
using namespace std::chrono_literals;

namespace {

uint16_t free_port() { return harc::ur::net::Listener::bind("127.0.0.1", 0).port(); }

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

[[noreturn]] void run_simulator(const harc::ur_sim::SimConfig& cfg, int out_fd) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigprocmask(SIG_BLOCK, &set, nullptr);
  harc::ur_sim::UrControllerSim sim(cfg);
  sim.start();
  int sig = 0;
  sigwait(&set, &sig);
  sim.stop();
  const auto s = sim.snapshot();
  const int64_t out[3] = {s.rtde.packages_sent, s.overruns, s.cycles};
  if (write(out_fd, out, sizeof out) != static_cast<ssize_t>(sizeof out)) _exit(2);
  _exit(0);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i =
      std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 60;
  std::string json;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc) seconds = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--json") && i + 1 < argc) json = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--seconds S] [--json FILE]\n", argv[0]);
      return 2;
    }
  }
  const uint16_t rtde = free_port(), primary = free_port(), secondary = free_port(),
                 sender = free_port(), reverse = free_port(), trajectory = free_port(),
                 command = free_port();
  harc::ur_sim::SimConfig sc;
  sc.rtde_port = rtde;
  sc.primary_port = primary;
  sc.secondary_port = secondary;
  sc.script_sender_port = sender;
  int fds[2];
  if (pipe(fds) != 0) return 1;
  const pid_t child = fork();
  if (child == 0) {
    close(fds[0]);
    run_simulator(sc, fds[1]);
  }
  close(fds[1]);

  harc::ParameterOverrides o;
  auto set = [&o](const char* n, uint16_t v) {
    o["ur_bridge"][n] = {std::to_string(v), "ur_bridge_bench"};
  };
  set("rtde_port", rtde);
  set("primary_port", primary);
  set("secondary_port", secondary);
  set("script_sender_port", sender);
  set("reverse_port", reverse);
  set("trajectory_port", trajectory);
  set("script_command_port", command);
  int rc = 0;
  {
    // Declared before the container: its threads run the callback that writes them.
    std::mutex m;
    std::vector<double> latency_us;
    latency_us.reserve(static_cast<size_t>(seconds * 600) + 1000);
    std::atomic<int64_t> delivered{0};
    std::atomic<bool> measuring{false};
    harc::Context context(harc::testing::test_context_options());
    harc::Container container(context, o);
    container.add("ur_bridge");
    auto& probe = container.add_as<harc::testing::Probe>("bench_probe");
    probe.create_subscription<sensor_msgs::msg::JointState>(
        // Depth 100: a subscriber starved by a loaded machine should not count as bridge loss.
        "/ur/joint_states", harc::qos::sensor(100), [&](const sensor_msgs::msg::JointState& js) {
          const auto now =
              duration_cast<nanoseconds>(system_clock::now().time_since_epoch()).count();
          const int64_t stamp =
              int64_t{js.header().stamp().sec()} * 1000000000 + js.header().stamp().nanosec();
          ++delivered;
          if (measuring) {
            std::lock_guard<std::mutex> l(m);
            latency_us.push_back(static_cast<double>(now - stamp) * 1e-3);
          }
        });
    container.start();
    const auto t_wait = steady_clock::now();
    while (delivered < 500 && steady_clock::now() - t_wait < 10s) std::this_thread::sleep_for(10ms);
    if (delivered < 500) {
      std::fprintf(stderr, "ur_bridge_bench: no stream from the simulator\n");
      kill(child, SIGKILL);
      waitpid(child, nullptr, 0);
      return 1;
    }
    const double cpu0 = cpu_seconds();
    const auto t0 = steady_clock::now();
    measuring = true;
    std::this_thread::sleep_until(t0 +
                                  duration_cast<steady_clock::duration>(duration<double>(seconds)));
    measuring = false;
    const double wall = duration<double>(steady_clock::now() - t0).count();
    const double cpu = cpu_seconds() - cpu0;

    kill(child, SIGTERM);
    int64_t sim_out[3] = {0, 0, 0};
    if (read(fds[0], sim_out, sizeof sim_out) != static_cast<ssize_t>(sizeof sim_out)) rc = 1;
    waitpid(child, nullptr, 0);
    std::this_thread::sleep_for(600ms);  // drain, and let the bridge sync its counters (200 ms)
    auto counters = container.find("ur_bridge")->counters();
    const int64_t sent = sim_out[0], received = counters["rtde_packets"],
                  gaps = counters["rtde_gaps"];
    const int64_t rejected = counters["rtde_rejected"];
    container.stop();

    std::lock_guard<std::mutex> l(m);
    const double p50 = percentile(latency_us, 0.50), p99 = percentile(latency_us, 0.99),
                 p999 = percentile(latency_us, 0.999), mx = percentile(latency_us, 1.0);
    const double rate = static_cast<double>(latency_us.size()) / wall;
    std::printf("ur_bridge_bench: %.1f s at %.1f Hz\n", wall, rate);
    std::printf(
        "  packages: sent %lld, received by bridge %lld, delivered over DDS %lld, rejected %lld,\n"
        "            skipped by the controller (timestamp gaps) %lld, controller overruns %lld\n",
        static_cast<long long>(sent), static_cast<long long>(received),
        static_cast<long long>(delivered.load()), static_cast<long long>(rejected),
        static_cast<long long>(gaps), static_cast<long long>(sim_out[1]));
    std::printf(
        "  latency RTDE read -> DDS callback [us]: p50 %.1f  p99 %.1f  p99.9 %.1f  max %.1f  "
        "(n=%zu)\n",
        p50, p99, p999, mx, latency_us.size());
    std::printf("  CPU (bridge + DDS + subscriber process): %.1f %% of one core\n",
                100.0 * cpu / wall);
    if (!json.empty()) {
      std::ofstream f(json);
      f << "{\"benchmark\":\"ur_bridge_stream\",\"seconds\":" << wall << ",\"rate_hz\":" << rate
        << ",\"sent\":" << sent << ",\"received\":" << received
        << ",\"delivered\":" << delivered.load() << ",\"rejected\":" << rejected
        << ",\"controller_gaps\":" << gaps << ",\"controller_overruns\":" << sim_out[1]
        << ",\"latency_us\":{\"p50\":" << p50 << ",\"p99\":" << p99 << ",\"p999\":" << p999
        << ",\"max\":" << mx << ",\"n\":" << latency_us.size()
        << "},\"cpu_percent_one_core\":" << 100.0 * cpu / wall << "}\n";
    }
    if (sent != received || received != delivered.load()) {
      std::printf("  MISSED: %lld not received, %lld not delivered\n",
                  static_cast<long long>(sent - received),
                  static_cast<long long>(received - delivered.load()));
      rc = rc == 0 ? 3 : rc;
    }
  }
  return rc;
}
