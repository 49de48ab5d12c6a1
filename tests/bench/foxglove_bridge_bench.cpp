// foxglove_bridge benchmark: DDS publish → WebSocket client receive, one client.
//   1. sensor_msgs/JointState (6 joints) at 1 kHz on /bench/joint_states
//   2. harc_msgs/BenchPayload with 256 KiB of data at 10 Hz on /bench/blob
// The bridge runs in a child process (its own participant and CPU figure, getrusage at exit);
// this process publishes with a harc component and reads with a Boost.Beast WebSocket client
// speaking foxglove.websocket.v1. Latency is one-way on one host: header.stamp (system clock)
// or sent_ns (steady clock) written just before publishing, against the client's clock when the
// messageData frame is read. Loss: published vs received, per case.
//   foxglove_bridge_bench [--seconds S] [--json FILE]
#include <harc/foxglove_bridge/protocol.hpp>
#include <harc/msg/common.hpp>
#include <harc/msg/system.hpp>
#include <harc/runtime/msg_time.hpp>
#include <harc/runtime/testing.hpp>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include <netinet/in.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;
using nlohmann::json;
using namespace std::chrono_literals;

int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
int64_t system_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

uint16_t free_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t n = sizeof a;
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  close(fd);
  return ntohs(a.sin_port);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1,
                    static_cast<size_t>(p * static_cast<double>(v.size() - 1) + 0.5))];
}

/// The bridge alone in a child process until SIGTERM; writes its CPU seconds and wall seconds.
[[noreturn]] void run_bridge(int domain, uint16_t port, int out_fd) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigprocmask(SIG_BLOCK, &set, nullptr);
  harc::ContextOptions co;
  co.domain_id = domain;
  co.process_name = "foxglove_bench_bridge";
  harc::Context context(co);
  harc::ParameterOverrides o;
  o["foxglove_bridge"]["port"] = {std::to_string(port), "bench"};
  o["foxglove_bridge"]["discovery_period_s"] = {"0.1", "bench"};
  harc::Container container(context, o);
  container.add("foxglove_bridge");
  container.start();
  rusage u0{};
  getrusage(RUSAGE_SELF, &u0);
  const auto t0 = std::chrono::steady_clock::now();
  int sig = 0;
  sigwait(&set, &sig);
  rusage u1{};
  getrusage(RUSAGE_SELF, &u1);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto secs = [](const rusage& u) {
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
  };
  const double out[2] = {secs(u1) - secs(u0), wall};
  if (write(out_fd, out, sizeof out) != static_cast<ssize_t>(sizeof out)) _exit(2);
  container.stop();
  _exit(0);
}

struct Case {
  std::string topic;
  uint64_t published = 0;
  uint64_t received = 0;
  std::vector<double> latency_us;
};

}  // namespace

int main(int argc, char** argv) {
  double seconds = 10;
  std::string json_file;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--json") && i + 1 < argc) {
      json_file = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--seconds S] [--json FILE]\n", argv[0]);
      return 2;
    }
  }
  const int domain = harc::testing::unique_domain_id();
  const uint16_t port = free_port();
  int pipe_fd[2];
  if (pipe(pipe_fd) != 0) return 1;
  const pid_t child = fork();  // before any DDS thread exists here
  if (child == 0) {
    close(pipe_fd[0]);
    run_bridge(domain, port, pipe_fd[1]);
  }
  close(pipe_fd[1]);

  harc::ContextOptions co;
  co.domain_id = domain;
  co.process_name = "foxglove_bench";
  harc::Context context(co);
  harc::Container container(context);
  auto& probe = container.add_as<harc::testing::Probe>("bench_publisher");
  auto joints = probe.create_publisher<sensor_msgs::msg::JointState>("/bench/joint_states",
                                                                     harc::qos::sensor(10));
  auto blobs =
      probe.create_publisher<harc_msgs::msg::BenchPayload>("/bench/blob", harc::qos::reliable(4));
  container.start();

  // The client: connect (the bridge may still be starting), then advertise → subscribe.
  net::io_context ioc;
  websocket::stream<tcp::socket> ws(ioc);
  for (int attempt = 0;; ++attempt) {
    try {
      ws.next_layer().connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
      break;
    } catch (const std::exception&) {
      if (attempt > 100) {
        std::fprintf(stderr, "cannot connect to the bridge on port %u\n", port);
        kill(child, SIGKILL);
        return 1;
      }
      std::this_thread::sleep_for(100ms);
    }
  }
  ws.set_option(websocket::stream_base::decorator([](websocket::request_type& r) {
    r.set(beast::http::field::sec_websocket_protocol, harc::foxglove::kSubprotocol);
  }));
  ws.handshake("127.0.0.1", "/");

  std::map<uint32_t, Case> cases;  // by subscription id
  cases[1].topic = "/bench/joint_states";
  cases[2].topic = "/bench/blob";
  std::mutex mutex;
  std::atomic<bool> subscribed{false}, done{false};
  std::thread reader([&] {
    std::set<std::string> pending = {"/bench/joint_states", "/bench/blob"};
    beast::flat_buffer buffer;
    try {
      while (!done) {
        buffer.clear();
        ws.read(buffer);
        const std::string frame = beast::buffers_to_string(buffer.data());
        if (!ws.got_binary()) {
          const auto j = json::parse(frame);
          if (j["op"] != "advertise") continue;
          for (const auto& c : j["channels"]) {
            const std::string topic = c["topic"];
            if (!pending.count(topic)) continue;
            pending.erase(topic);
            const uint32_t sub = topic == "/bench/joint_states" ? 1 : 2;
            json s = {{"op", "subscribe"},
                      {"subscriptions", {{{"id", sub}, {"channelId", c["id"]}}}}};
            ws.text(true);
            ws.write(net::buffer(s.dump()));
          }
          if (pending.empty()) subscribed = true;
          continue;
        }
        if (frame.size() < 13 || frame[0] != 1) continue;
        const int64_t now_sys = system_ns(), now_steady = steady_ns();
        uint32_t sub = 0;
        std::memcpy(&sub, frame.data() + 1, 4);
        const char* cdr = frame.data() + 13;
        double latency_us = 0;
        if (sub == 1) {  // JointState: header.stamp {int32 sec, uint32 nanosec} first
          int32_t sec = 0;
          uint32_t nsec = 0;
          std::memcpy(&sec, cdr + 4, 4);
          std::memcpy(&nsec, cdr + 8, 4);
          latency_us = static_cast<double>(now_sys - (int64_t{sec} * 1000000000 + nsec)) * 1e-3;
        } else {  // BenchPayload: uint64 seq, int64 sent_ns (steady)
          int64_t sent = 0;
          std::memcpy(&sent, cdr + 12, 8);
          latency_us = static_cast<double>(now_steady - sent) * 1e-3;
        }
        std::lock_guard<std::mutex> g(mutex);
        auto it = cases.find(sub);
        if (it == cases.end()) continue;
        ++it->second.received;
        it->second.latency_us.push_back(latency_us);
      }
    } catch (const std::exception&) {
      // closed at the end
    }
  });
  const auto deadline = std::chrono::steady_clock::now() + 15s;
  while (!subscribed && std::chrono::steady_clock::now() < deadline) {
    // Publish a little so the bridge discovers the writers.
    sensor_msgs::msg::JointState j;
    joints.publish(j);
    std::this_thread::sleep_for(50ms);
  }
  if (!subscribed) {
    std::fprintf(stderr, "the bridge never advertised the bench topics\n");
    kill(child, SIGKILL);
    return 1;
  }
  std::this_thread::sleep_for(500ms);  // the bridge's readers match the writers
  {
    std::lock_guard<std::mutex> g(mutex);
    for (auto& [id, c] : cases) {
      c.published = c.received = 0;
      c.latency_us.clear();
    }
  }

  sensor_msgs::msg::JointState js;
  js.name({"shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"});
  js.position(std::vector<double>(6, 0.1));
  js.velocity(std::vector<double>(6, 0.0));
  js.effort(std::vector<double>(6, 0.0));
  harc_msgs::msg::BenchPayload blob;
  blob.data(std::vector<uint8_t>(256 * 1024, 7));
  const auto start = std::chrono::steady_clock::now();
  auto due = start;
  uint64_t tick = 0;
  while (std::chrono::steady_clock::now() - start < std::chrono::duration<double>(seconds)) {
    due += 1ms;
    std::this_thread::sleep_until(due);
    js.header().stamp(harc::to_msg(harc::Time(system_ns())));
    if (joints.publish(js)) {
      std::lock_guard<std::mutex> g(mutex);
      ++cases[1].published;
    }
    if (tick++ % 100 == 0) {
      blob.seq(tick);
      blob.sent_ns(steady_ns());
      if (blobs.publish(blob)) {
        std::lock_guard<std::mutex> g(mutex);
        ++cases[2].published;
      }
    }
  }
  std::this_thread::sleep_for(500ms);  // the last messages in flight
  kill(child, SIGTERM);
  double child_out[2] = {0, 0};
  const bool got = read(pipe_fd[0], child_out, sizeof child_out) == sizeof child_out;
  int status = 0;
  waitpid(child, &status, 0);
  done = true;
  beast::error_code ec;
  ws.next_layer().shutdown(tcp::socket::shutdown_both, ec);
  ws.next_layer().close(ec);
  reader.join();
  container.stop();

  const double cpu_percent = got && child_out[1] > 0 ? 100.0 * child_out[0] / child_out[1] : -1;
  json out = {{"seconds", seconds}, {"bridge_cpu_percent_of_one_core", cpu_percent}};
  std::printf("foxglove_bridge_bench: %.0f s, bridge CPU %.1f %% of one core (whole run)\n",
              seconds, cpu_percent);
  std::lock_guard<std::mutex> g(mutex);
  for (const auto& [id, c] : cases) {
    const double p50 = percentile(c.latency_us, 0.5), p99 = percentile(c.latency_us, 0.99),
                 max = c.latency_us.empty()
                           ? 0
                           : *std::max_element(c.latency_us.begin(), c.latency_us.end());
    std::printf(
        "  %-22s published %6llu received %6llu lost %5lld  latency p50 %8.1f us  p99 "
        "%8.1f us  max %8.1f us\n",
        c.topic.c_str(), static_cast<unsigned long long>(c.published),
        static_cast<unsigned long long>(c.received),
        static_cast<long long>(c.published) - static_cast<long long>(c.received), p50, p99, max);
    out["cases"][c.topic] = {{"published", c.published},
                             {"received", c.received},
                             {"p50_us", p50},
                             {"p99_us", p99},
                             {"max_us", max}};
  }
  if (!json_file.empty()) std::ofstream(json_file) << out.dump(2) << "\n";
  return 0;
}
