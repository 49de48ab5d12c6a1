// DDS torque command -> CAN frame on the bus: one-way latency through can_bridge, p50/p99,
// at 100 Hz and 1 kHz command rates, with the bridge in the benchmark's process and in a
// process of its own, `harc run can_bridge` (whose resident memory is reported too).
//
//   can_bridge_bench [--quick] [--json FILE] [--only two|same|zmq|hop] [--secure]
//                    [--realtime N]
// --secure: the two-process path runs twice in the same invocation, unsecured and then with
// DDS-Security (PKI-DH, access control, AES-GCM encryption of data and discovery; a fresh
// keystore in a temporary directory), so that their ratio is measured under one load.
// --realtime N: the two-process path runs once more with both processes SCHED_FIFO at
// priority N (the bridge through `harc run`'s $HARC_REALTIME_PRIORITY, the benchmark's own
// threads, publisher and simulator, through the same call), side by side with the default.
// The walker simulator (walker_can_sim) keeps the drives enabled; a sniffer node on the same
// user-space CAN bus timestamps each RPDO1 of the right drive (steady clock, same host as the
// publisher). Each command carries a new torque (1 per mille steps, inside the slew limit) so
// that every frame names the command that caused it. With HARC_ZMQ the same path through the
// ZeroMQ facade (REQ "torque r l" -> can_zmq_facade -> DDS -> bridge -> bus) runs side by side.
#include <harc/msg/common.hpp>
#include <harc/msg/walker.hpp>
#include <harc/runtime/testing.hpp>
#ifdef HARC_BENCH_ZMQ
#include <zmq.hpp>
#endif

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "../../bridges/can/test/test_ports.hpp"
#include "harc/base/realtime.hpp"
#include "harc/can/transport_pump.hpp"
#include "harc/can/udp_transport.hpp"
#include "harc/security/keystore.hpp"

namespace {

using namespace std::chrono_literals;
using harc::can::CanFrame;

int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct Result {
  std::string name;
  double rate_hz = 0;
  std::size_t sent = 0, matched = 0;
  double p50_us = 0, p99_us = 0, max_us = 0;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

long rss_kib(pid_t pid, const char* field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(field, 0) == 0) return std::atol(line.c_str() + std::strlen(field));
  }
  return -1;
}

class Bench {
 public:
  Bench(const std::string& bus, bool bridge_here, int domain, const std::string& zmq_rep = "",
        const harc::SecurityOptions& security = {})
      : bus_(bus) {
    harc::ContextOptions o = harc::testing::test_context_options();
    o.domain_id = domain;
    o.security = security;
    o.process_name = "can_bridge_bench";
    ctx_ = std::make_unique<harc::Context>(o);
    harc::ParameterOverrides p;
    harc::add_parameter_override("walker_can_sim.transport:=" + bus, p);
    harc::add_parameter_override("can_bridge.transport:=" + bus, p);
    if (!zmq_rep.empty()) {
      harc::add_parameter_override("can_zmq_facade.rep_endpoint:=" + zmq_rep, p);
      const auto colon = zmq_rep.rfind(':');
      harc::add_parameter_override("can_zmq_facade.pub_endpoint:=" + zmq_rep.substr(0, colon + 1) +
                                       std::to_string(std::stoi(zmq_rep.substr(colon + 1)) + 1),
                                   p);
    }
    container_ = std::make_unique<harc::Container>(*ctx_, p);
    container_->add("walker_can_sim");
    if (bridge_here) container_->add("can_bridge");
    if (!zmq_rep.empty()) {
      container_->add("can_zmq_facade");
    }
    probe_ = &container_->add_as<harc::testing::Probe>("bench_probe");
    cmd_ = probe_->create_publisher<harc_msgs::msg::SteeringTorque>("/walker/wheels/torque_cmd",
                                                                    harc::qos::control(50ms));
    probe_->create_subscription<harc_msgs::msg::WheelState>(
        "/walker/wheels/state", harc::qos::sensor(),
        [this](const harc_msgs::msg::WheelState& w) { enabled_ = w.enabled(); });
    // A second reader of the command topic in this process: the DDS hop alone, same traffic.
    probe_->create_subscription<harc_msgs::msg::SteeringTorque>(
        "/walker/wheels/torque_cmd", harc::qos::control(50ms),
        [this](const harc_msgs::msg::SteeringTorque& m) {
          const int64_t now = steady_ns();
          const uint32_t seq = m.seq();
          if (seq == 0 || seq >= kMaxSeq) return;
          const int64_t sent = seq_sent_[seq].load();
          if (sent != 0) {
            std::lock_guard<std::mutex> lock(mutex_);
            dds_lat_.push_back(static_cast<double>(now - sent) / 1e3);
          }
        });
    enable_ = probe_->create_client<std_srvs::srv::Trigger>("/can_bridge/enable");
    container_->start();
  }
  ~Bench() {
    pump_.stop();
    // Handles first: a writer kept alive past its component would report QoS events to a
    // destroyed component.
    cmd_ = {};
    enable_ = {};
    container_->stop();
  }

  bool enable() {
    if (!enable_.wait_for_service(20s)) return false;
    for (int attempt = 0; attempt < 50; ++attempt) {
      const auto r = enable_.call(std_srvs::srv::Trigger::Request{}, 2s);
      if (r && r->success()) break;
      std::this_thread::sleep_for(100ms);  // nodes still being configured
    }
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (std::chrono::steady_clock::now() < deadline) {
      publish(0.0);  // keep the watchdog fed while the drives walk to operation enabled
      std::this_thread::sleep_for(5ms);
      if (enabled_) return true;
    }
    return false;
  }

  void publish(double tau, uint32_t seq = 0) {
    harc_msgs::msg::SteeringTorque m;
    m.seq(seq);
    if (seq != 0 && seq < kMaxSeq) seq_sent_[seq] = steady_ns();
    m.tau_right(tau);
    m.tau_left(0.0);
    cmd_.publish(m);
  }

  /// `send(tau, seq)` replaces the DDS publish (the ZeroMQ path).
  Result run(const std::string& name, double rate_hz, std::size_t n,
             const std::function<void(double, uint32_t)>& send = {}) {
    Result r;
    r.name = name;
    r.rate_hz = rate_hz;
    const auto base = static_cast<uint16_t>(std::stoi(bus_.substr(bus_.rfind(':') + 1)));
    if (!sniffer_) {
      sniffer_ = harc::can::UdpTransport::open_bus("127.0.0.1", base, 8);
      pump_.start(*sniffer_, [this] {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const auto& f : pump_.take()) {
          if (f.id == 0x201 && f.len == 4)
            frames_.emplace_back(f.timestamp_ns,
                                 static_cast<int16_t>(f.data[2] | (f.data[3] << 8)));
        }
      });
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      frames_.clear();
      dds_lat_.clear();
    }
    for (uint32_t i = 0; i < kMaxSeq; ++i) seq_sent_[i] = 0;
    std::vector<int64_t> sent_at(700, 0);
    const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz));
    auto next = std::chrono::steady_clock::now();
    std::vector<double> lat;
    std::vector<std::pair<int64_t, int16_t>> frames;
    for (std::size_t k = 0; k < n; ++k) {
      // Triangle 1..600..1 per mille, one step per command: inside the slew limit, so the
      // drive gets exactly each commanded value and a frame names its command.
      const int phase = static_cast<int>(k % 1198);
      const int pm = phase < 599 ? phase + 1 : 1198 - phase + 1;
      sent_at[pm] = steady_ns();
      if (send) send(pm / 1000.0, static_cast<uint32_t>(k + 1));
      else publish(pm / 1000.0, static_cast<uint32_t>(k + 1));
      next += period;
      std::this_thread::sleep_until(next);
      // Match frames so far (each new per-mille value to the command that carried it).
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& [t, v] : frames_) {
        if (v != last_value_ && v >= 1 && v <= 600 && sent_at[v] != 0 && t >= sent_at[v]) {
          lat.push_back(static_cast<double>(t - sent_at[v]) / 1e3);
        }
        last_value_ = v;
      }
      frames_.clear();
    }
    r.sent = n;
    r.matched = lat.size();
    r.p50_us = percentile(lat, 0.50);
    r.p99_us = percentile(lat, 0.99);
    r.max_us = lat.empty() ? 0 : *std::max_element(lat.begin(), lat.end());
    std::this_thread::sleep_for(20ms);
    std::lock_guard<std::mutex> lock(mutex_);
    dds_.name = "  DDS hop alone, same run";
    dds_.rate_hz = rate_hz;
    dds_.sent = n;
    dds_.matched = dds_lat_.size();
    dds_.p50_us = percentile(dds_lat_, 0.5);
    dds_.p99_us = percentile(dds_lat_, 0.99);
    dds_.max_us = dds_lat_.empty() ? 0 : *std::max_element(dds_lat_.begin(), dds_lat_.end());
    return r;
  }
  /// The DDS-hop figures of the last run().
  Result dds_hop() const { return dds_; }

 private:
  static constexpr uint32_t kMaxSeq = 20001;
  std::unique_ptr<std::atomic<int64_t>[]> seq_sent_ { new std::atomic<int64_t>[ kMaxSeq ] };
  std::vector<double> dds_lat_;
  Result dds_;
  std::string bus_;
  std::unique_ptr<harc::Context> ctx_;
  std::unique_ptr<harc::Container> container_;
  harc::testing::Probe* probe_ = nullptr;
  harc::Publisher<harc_msgs::msg::SteeringTorque> cmd_;
  harc::Client<std_srvs::srv::Trigger> enable_;
  std::atomic<bool> enabled_{false};
  std::unique_ptr<harc::can::UdpTransport> sniffer_;
  harc::can::TransportPump pump_;
  std::mutex mutex_;
  std::vector<std::pair<int64_t, int16_t>> frames_;
  int16_t last_value_ = 0;
};

// Baseline: one user-space bus hop alone (sender node -> sniffer node), no DDS, no bridge.
Result bus_hop(uint16_t base, double rate_hz, std::size_t n) {
  auto tx = harc::can::UdpTransport::open_bus("127.0.0.1", base, 8);
  auto rx = harc::can::UdpTransport::open_bus("127.0.0.1", base, 8);
  std::mutex m;
  std::vector<double> lat;
  harc::can::TransportPump pump;
  pump.start(*rx, [&] {
    std::lock_guard<std::mutex> lock(m);
    for (const auto& f : pump.take()) {
      int64_t sent = 0;
      std::memcpy(&sent, f.data.data(), 8);
      lat.push_back(static_cast<double>(f.timestamp_ns - sent) / 1e3);
    }
  });
  const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz));
  auto next = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < n; ++k) {
    CanFrame f = CanFrame::make(0x201, {0, 0, 0, 0, 0, 0, 0, 0});
    const int64_t now = steady_ns();
    std::memcpy(f.data.data(), &now, 8);
    tx->send(f);
    next += period;
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(50ms);
  pump.stop();
  Result r;
  r.name = "bus hop only (no DDS)";
  r.rate_hz = rate_hz;
  r.sent = n;
  std::lock_guard<std::mutex> lock(m);
  r.matched = lat.size();
  r.p50_us = percentile(lat, 0.5);
  r.p99_us = percentile(lat, 0.99);
  r.max_us = lat.empty() ? 0 : *std::max_element(lat.begin(), lat.end());
  return r;
}

// The bridge alone in a process of its own, started as deploy/sim.yaml starts it: `harc run
// can_bridge` (which loads only the can_bridge plugin), with the deployment's 1 MiB
// shared-memory segment (HARC_SHM_SEGMENT_KIB, see deploy/sim.yaml).
pid_t start_bridge_process(const std::string& bus, int domain,
                           const harc::SecurityOptions& security = {}, int realtime = 0) {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string harc = (exe.parent_path().parent_path() / "bin" / "harc").string();
  const pid_t pid = fork();
  if (pid != 0) return pid;
  setenv("HARC_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  setenv("HARC_SHM_SEGMENT_KIB", "1024", 0);
  setenv("HARC_REALTIME_PRIORITY", std::to_string(realtime).c_str(), 1);
  if (security.enabled()) {
    setenv("HARC_SECURITY_KEYSTORE", security.keystore.c_str(), 1);
    setenv("HARC_SECURITY_ENCLAVE", security.enclave.c_str(), 1);
  }
  const std::string transport = "can_bridge.transport:=" + bus;
  execl(harc.c_str(), harc.c_str(), "run", "can_bridge", "-p", transport.c_str(),
        static_cast<char*>(nullptr));
  std::fprintf(stderr, "can_bridge_bench: cannot run %s: %s\n", harc.c_str(), std::strerror(errno));
  std::_Exit(127);
}

void print(const Result& r) {
  std::printf("%-28s %7.0f Hz  sent %6zu  matched %6zu  p50 %8.1f us  p99 %8.1f us  max %8.1f us\n",
              r.name.c_str(), r.rate_hz, r.sent, r.matched, r.p50_us, r.p99_us, r.max_us);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, secure = false;
  int realtime = 0;
  std::string json, only;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    else if (std::strcmp(argv[i], "--secure") == 0) secure = true;
    else if (std::strcmp(argv[i], "--only") == 0 && i + 1 < argc)
      only = argv[++i];  // two|same|zmq|hop
    else if (std::strcmp(argv[i], "--json") == 0 && i + 1 < argc) json = argv[++i];
    else if (std::strcmp(argv[i], "--realtime") == 0 && i + 1 < argc)
      realtime = harc::parse_realtime_priority(argv[++i], "--realtime");
    else {
      std::fprintf(stderr,
                   "usage: can_bridge_bench [--quick] [--json FILE] [--only two|same|zmq|hop] "
                   "[--secure] [--realtime N]\n");
      return 2;
    }
  }
  const std::size_t n100 = quick ? 300 : 1000, n1k = quick ? 2000 : 10000;
  const int domain = harc::testing::unique_domain_id();
  const uint16_t base1 = harc::can::testing::free_port_range(8);
  std::vector<Result> results;
  long rss = -1, hwm = -1;

  // The bridge in a process of its own, as deployed; `label` names the figures.
  auto run_two = [&](const std::string& label, int dom, const harc::SecurityOptions& bench_sec,
                     const harc::SecurityOptions& bridge_sec, int priority = 0) {
    const uint16_t base2 = harc::can::testing::free_port_range(8);
    const std::string bus2 = "udp-bus:127.0.0.1:" + std::to_string(base2) + "/8";
    const pid_t child = start_bridge_process(bus2, dom, bridge_sec, priority);
    if (child <= 0) return;
    // The benchmark's threads (participant, simulator, sniffer) are created below, by this
    // thread: they inherit its policy.
    harc::set_process_realtime_priority(priority);
    {
      Bench b(bus2, false, dom, "", bench_sec);
      if (!b.enable()) {
        std::fprintf(stderr,
                     "can_bridge_bench: the bridge in the child process never enabled (%s)\n",
                     label.c_str());
      } else {
        b.run("warm-up", 100, 100);
        results.push_back(b.run(label, 100, n100));
        results.push_back(b.dds_hop());
        results.push_back(b.run(label, 1000, n1k));
        results.push_back(b.dds_hop());
        rss = rss_kib(child, "VmRSS:");
        hwm = rss_kib(child, "VmHWM:");
      }
    }
    harc::set_process_realtime_priority(0);
    kill(child, SIGTERM);
    waitpid(child, nullptr, 0);
  };
  if (only.empty() || only == "two") {
    run_two("bridge in its own process", (domain + 1) % 233, {}, {});
  }
  if (realtime > 0 && (only.empty() || only == "two")) {
    run_two("SCHED_FIFO " + std::to_string(realtime) + ", own process", (domain + 4) % 233, {}, {},
            realtime);
  }
  std::string keystore;
  if (secure) {
    keystore = (std::filesystem::temp_directory_path() /
                ("can_bridge_bench_ks_" + std::to_string(getpid())))
                   .string();
    std::filesystem::remove_all(keystore);
    harc::security::create_keystore(keystore);
    harc::security::create_enclave(keystore, "/bench");
    harc::security::create_enclave(keystore, "/bridge");
    run_two("secured, own process", (domain + 3) % 233, {keystore, "/bench"},
            {keystore, "/bridge"});
    if (realtime > 0) {
      run_two("secured, SCHED_FIFO " + std::to_string(realtime) + ", own process",
              (domain + 5) % 233, {keystore, "/bench"}, {keystore, "/bridge"}, realtime);
    }
    std::filesystem::remove_all(keystore);
  }

  if (only.empty() || only == "same") {
    const std::string bus1 = "udp-bus:127.0.0.1:" + std::to_string(base1) + "/8";
    Bench b(bus1, true, domain);
    if (!b.enable()) {
      std::fprintf(stderr, "can_bridge_bench: the bridge never enabled\n");
      return 1;
    }
    b.run("warm-up", 100, 100);
    results.push_back(b.run("bridge in the same process", 100, n100));
    results.push_back(b.dds_hop());
    results.push_back(b.run("bridge in the same process", 1000, n1k));
    results.push_back(b.dds_hop());
  }
#ifdef HARC_BENCH_ZMQ
  if (only.empty() || only == "zmq") {
    const uint16_t base4 = harc::can::testing::free_port_range(8);
    const uint16_t zport = harc::can::testing::free_port_range(2);
    const std::string rep = "tcp://127.0.0.1:" + std::to_string(zport);
    const std::string bus4 = "udp-bus:127.0.0.1:" + std::to_string(base4) + "/8";
    Bench b(bus4, true, (domain + 2) % 233, rep);
    if (b.enable()) {
      zmq::context_t zctx;
      zmq::socket_t req(zctx, zmq::socket_type::req);
      req.set(zmq::sockopt::rcvtimeo, 2000);
      req.connect(rep);
      auto send = [&req](double tau, uint32_t) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "torque %.3f 0", tau);
        req.send(zmq::buffer(std::string(buf)), zmq::send_flags::none);
        zmq::message_t reply;
        (void)req.recv(reply, zmq::recv_flags::none);
      };
      b.run("warm-up", 100, 100, send);
      results.push_back(b.run("ZeroMQ facade, same process", 100, n100, send));
      results.push_back(b.run("ZeroMQ facade, same process", 1000, n1k, send));
    } else {
      std::fprintf(stderr, "can_bridge_bench: the bridge behind the facade never enabled\n");
    }
  }
#endif

  if (only.empty() || only == "hop") {
    const uint16_t base3 = harc::can::testing::free_port_range(8);
    results.push_back(bus_hop(base3, 100, n100));
    results.push_back(bus_hop(base3, 1000, n1k));
  }

  for (const auto& r : results) print(r);
  // The cost of security and of default scheduling, from the same run, per rate.
  const std::string fifo = "SCHED_FIFO " + std::to_string(realtime) + ", own process";
  const std::vector<std::pair<std::string, std::string>> ratios = {
      {"secured, own process", "bridge in its own process"},
      {"secured, " + fifo, fifo},
      {fifo, "bridge in its own process"}};
  for (const auto& [over, under] : ratios) {
    for (const auto& a : results) {
      if (a.name != over || a.matched == 0) continue;
      for (const auto& b : results) {
        if (b.name == under && b.rate_hz == a.rate_hz && b.matched > 0 && b.p50_us > 0 &&
            b.p99_us > 0) {
          std::printf("%s / %s at %.0f Hz: p50 x%.2f (%+.1f us), p99 x%.2f (%+.1f us)\n",
                      over.c_str(), under.c_str(), a.rate_hz, a.p50_us / b.p50_us,
                      a.p50_us - b.p50_us, a.p99_us / b.p99_us, a.p99_us - b.p99_us);
        }
      }
    }
  }
  std::printf("can_bridge process: VmRSS %ld KiB, VmHWM %ld KiB\n", rss, hwm);
  if (!json.empty()) {
    std::ofstream out(json);
    out << "{\n  \"results\": [\n";
    for (std::size_t i = 0; i < results.size(); ++i) {
      const auto& r = results[i];
      out << "    {\"name\": \"" << r.name << "\", \"rate_hz\": " << r.rate_hz
          << ", \"sent\": " << r.sent << ", \"matched\": " << r.matched
          << ", \"p50_us\": " << r.p50_us << ", \"p99_us\": " << r.p99_us
          << ", \"max_us\": " << r.max_us << "}" << (i + 1 < results.size() ? "," : "") << "\n";
    }
    out << "  ],\n  \"bridge_vmrss_kib\": " << rss << ",\n  \"bridge_vmhwm_kib\": " << hwm
        << "\n}\n";
  }
  return 0;
}
