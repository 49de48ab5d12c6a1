// Pub/sub latency and throughput: harc against raw Fast DDS (DataWriter/DataReader with the
// same QoS) and against ZeroMQ PUB/SUB (the old walker's transport), side by side in one run,
// same process and two processes, for 64 B, 4 KiB and 256 KiB samples; harc both with the
// default executor hand-over and with inline_when_idle delivery.
//
//   pubsub_bench [--quick] [--rounds N] [--json FILE]
// Each case runs N rounds (default 3), the implementations interleaved within a round so that
// machine noise hits all of them alike; the table reports the median round.
// Latency is one-way, from the publisher's steady clock to the subscriber's (one host, so the
// clocks are the same). The publisher sends at a fixed rate; lost samples are counted.
#include <harc/runtime/qos_fastdds.hpp>

#include <harc/msg/system.hpp>
#include <harc/runtime/testing.hpp>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <zmq.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

namespace {

namespace fdds = eprosima::fastdds::dds;
using Payload = harc_msgs::msg::BenchPayload;
using PayloadType = harc::MessageTraits<Payload>::PubSubType;

int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Same QoS for harc and raw DDS: reliable, keep last 64 (no loss at these rates).
const harc::Qos kQos = harc::qos::reliable(64);

/// Collects one-way latencies of received samples, thread-safe.
struct Recorder {
  std::mutex mutex;
  std::vector<double> latency_us;
  uint64_t received = 0;
  int64_t first_ns = 0, last_ns = 0;
  void on_sample(uint64_t seq, int64_t sent_ns, uint64_t warmup) {
    const int64_t now = steady_ns();
    std::lock_guard<std::mutex> lock(mutex);
    if (seq < warmup) return;
    if (received == 0) first_ns = now;
    last_ns = now;
    ++received;
    latency_us.push_back(static_cast<double>(now - sent_ns) / 1e3);
  }
};

struct Result {
  uint64_t sent = 0, received = 0;
  double p50 = 0, p99 = 0, rate_hz = 0;
};

Result summarise(Recorder& r, uint64_t sent) {
  std::lock_guard<std::mutex> lock(r.mutex);
  Result out;
  out.sent = sent;
  out.received = r.received;
  auto& v = r.latency_us;
  if (!v.empty()) {
    std::sort(v.begin(), v.end());
    out.p50 = v[v.size() / 2];
    out.p99 = v[std::min(v.size() - 1, static_cast<size_t>(static_cast<double>(v.size()) * 0.99))];
  }
  if (r.received > 1)
    out.rate_hz =
        static_cast<double>(r.received - 1) * 1e9 / static_cast<double>(r.last_ns - r.first_ns);
  return out;
}

struct Spec {
  std::string impl;  // harc | dds | zmq
  size_t size = 64;
  uint64_t count = 0;  // measured samples (after warm-up)
  double rate = 0;     // Hz; 0 = as fast as possible
  int domain = 0;
  int port = 0;
};
constexpr uint64_t kWarmup = 50;
// `harc`: the subscription callback runs on the component's executor (the default);
// `harc-inline`: SubscriptionOptions::inline_when_idle, on the DDS thread when idle.
const std::string kHarcInline = "harc-inline";
bool is_harc(const std::string& impl) { return impl == "harc" || impl == kHarcInline; }

// ---- subscribers -------------------------------------------------------------------------

class Subscriber {
 public:
  virtual ~Subscriber() = default;
  virtual bool ready() = 0;
  Recorder recorder;
};

class HarcSubscriber final : public Subscriber {
 public:
  HarcSubscriber(harc::Context& ctx, bool inline_when_idle) : container_(ctx) {
    auto& probe = container_.add_as<harc::testing::Probe>("bench_sub");
    harc::SubscriptionOptions options;
    options.inline_when_idle = inline_when_idle;
    sub_ = probe.create_subscription<Payload>(
        "/bench", kQos,
        [this](const Payload& p) { recorder.on_sample(p.seq(), p.sent_ns(), kWarmup); }, options);
    container_.start();
  }
  bool ready() override { return sub_.matched_count() > 0; }

 private:
  harc::Container container_;
  harc::Subscription sub_;
};

class RawDds {
 public:
  explicit RawDds(int domain) {
    auto* f = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos pq;
    f->get_default_participant_qos(pq);
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(8u << 20);  // as harc's default
    pq.transport().user_transports = {
        shm, std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>()};
    pq.transport().use_builtin_transports = false;
    participant = f->create_participant(domain, pq);
    fdds::TypeSupport t(new PayloadType());
    t.register_type(participant);
    topic = participant->create_topic("rt/bench", t.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  }
  ~RawDds() {
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
  fdds::DomainParticipant* participant;
  fdds::Topic* topic;
};

class DdsSubscriber final : public Subscriber, public fdds::DataReaderListener {
 public:
  DdsSubscriber(RawDds& dds) {
    auto* s = dds.participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    reader_ = s->create_datareader(dds.topic, harc::to_reader_qos(kQos), this);
  }
  ~DdsSubscriber() override { reader_->set_listener(nullptr); }
  bool ready() override {
    fdds::SubscriptionMatchedStatus st;
    reader_->get_subscription_matched_status(st);
    return st.current_count > 0;
  }
  void on_data_available(fdds::DataReader* r) override {
    fdds::SampleInfo info;
    while (r->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) recorder.on_sample(sample_.seq(), sample_.sent_ns(), kWarmup);
    }
  }

 private:
  fdds::DataReader* reader_;
  Payload sample_;
};

std::string zmq_endpoint(const Spec& s, bool same_process) {
  return same_process ? "inproc://bench" + std::to_string(s.port)
                      : "tcp://127.0.0.1:" + std::to_string(s.port);
}

struct ZmqHeader {
  uint64_t seq;
  int64_t sent_ns;
};

class ZmqSubscriber final : public Subscriber {
 public:
  ZmqSubscriber(zmq::context_t& ctx, const std::string& endpoint)
      : socket_(ctx, zmq::socket_type::sub) {
    socket_.set(zmq::sockopt::rcvhwm, 0);
    socket_.set(zmq::sockopt::subscribe, "");
    socket_.connect(endpoint);
    thread_ = std::thread([this] { loop(); });
  }
  ~ZmqSubscriber() override {
    stop_ = true;
    thread_.join();
  }
  // PUB/SUB has no matching: the publisher probes with warm-up messages until one arrives.
  bool ready() override { return got_any_.load(); }

 private:
  void loop() {
    socket_.set(zmq::sockopt::rcvtimeo, 50);
    while (!stop_) {
      zmq::message_t m;
      if (!socket_.recv(m)) continue;
      if (m.size() < sizeof(ZmqHeader)) continue;
      ZmqHeader h;
      std::memcpy(&h, m.data(), sizeof(h));
      got_any_ = true;
      recorder.on_sample(h.seq, h.sent_ns, kWarmup);
    }
  }
  zmq::socket_t socket_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> got_any_{false};
  std::thread thread_;
};

// ---- publishers --------------------------------------------------------------------------

using SendFn = std::function<void(uint64_t seq)>;

void pace(const Spec& s, const SendFn& send, const std::function<bool()>& ready) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  uint64_t probe = 0;
  while (!ready() && std::chrono::steady_clock::now() < deadline) {
    if (s.impl == "zmq") send(probe++ % kWarmup);  // warm-up seq numbers are not recorded
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let discovery settle both ways
  const auto period = s.rate > 0 ? std::chrono::nanoseconds(static_cast<int64_t>(1e9 / s.rate))
                                 : std::chrono::nanoseconds(0);
  auto next = std::chrono::steady_clock::now();
  for (uint64_t seq = 0; seq < kWarmup + s.count; ++seq) {
    if (s.rate > 0) {
      next += period;
      std::this_thread::sleep_until(next);
    }
    send(seq);
  }
}

Payload make_payload(size_t size) {
  Payload p;
  p.data().resize(size > 16 ? size - 16 : 0);
  return p;
}

/// Runs the publisher here and the subscriber in-process or as `sub_argv` child.
Result run_case(const Spec& s, bool same_process, const std::string& self) {
  std::unique_ptr<harc::Context> ctx;
  std::unique_ptr<RawDds> dds;
  zmq::context_t zctx(1);
  std::unique_ptr<Subscriber> local;
  pid_t child = -1;
  int pipe_fd[2] = {-1, -1};
  std::atomic<bool> child_ready{false};
  if (!same_process) {
    if (pipe(pipe_fd) != 0) std::abort();
    child = fork();
    if (child == 0) {
      dup2(pipe_fd[1], 1);
      close(pipe_fd[0]);
      execl(self.c_str(), self.c_str(), "--role", "sub", s.impl.c_str(),
            std::to_string(s.size).c_str(), std::to_string(s.count).c_str(),
            std::to_string(s.domain).c_str(), std::to_string(s.port).c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    close(pipe_fd[1]);
  }
  std::function<bool()> ready;
  SendFn send;
  Payload payload = make_payload(s.size);
  std::vector<uint8_t> zbuf(std::max<size_t>(s.size, sizeof(ZmqHeader)));
  harc::Publisher<Payload> harc_pub;
  std::unique_ptr<harc::Container> pub_container;
  fdds::DataWriter* writer = nullptr;
  std::unique_ptr<zmq::socket_t> zpub;

  if (is_harc(s.impl)) {
    harc::ContextOptions o;
    o.domain_id = s.domain;
    o.process_name = "bench_pub";
    ctx = std::make_unique<harc::Context>(o);
    pub_container = std::make_unique<harc::Container>(*ctx);
    auto& probe = pub_container->add_as<harc::testing::Probe>("bench_pub");
    harc_pub = probe.create_publisher<Payload>("/bench", kQos);
    if (same_process) local = std::make_unique<HarcSubscriber>(*ctx, s.impl == kHarcInline);
    send = [&](uint64_t seq) {
      payload.seq(seq);
      payload.sent_ns(steady_ns());
      harc_pub.publish(payload);
    };
    ready = [&] { return harc_pub.matched_count() > 0 && (!local || local->ready()); };
  } else if (s.impl == "dds") {
    dds = std::make_unique<RawDds>(s.domain);
    auto* p = dds->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    writer = p->create_datawriter(dds->topic, harc::to_writer_qos(kQos));
    if (same_process) local = std::make_unique<DdsSubscriber>(*dds);
    send = [&](uint64_t seq) {
      payload.seq(seq);
      payload.sent_ns(steady_ns());
      writer->write(&payload);
    };
    ready = [&] {
      fdds::PublicationMatchedStatus st;
      writer->get_publication_matched_status(st);
      return st.current_count > 0 && (!local || local->ready());
    };
  } else {
    zpub = std::make_unique<zmq::socket_t>(zctx, zmq::socket_type::pub);
    zpub->set(zmq::sockopt::sndhwm, 0);
    zpub->bind(zmq_endpoint(s, same_process));
    if (same_process) local = std::make_unique<ZmqSubscriber>(zctx, zmq_endpoint(s, true));
    send = [&](uint64_t seq) {
      ZmqHeader h{seq, steady_ns()};
      std::memcpy(zbuf.data(), &h, sizeof(h));
      zpub->send(zmq::buffer(zbuf), zmq::send_flags::none);
    };
    ready = [&] { return same_process ? local->ready() : child_ready.load(); };
  }

  std::string child_out;
  std::thread child_reader;
  if (!same_process) {
    child_reader = std::thread([&] {
      char buf[512];
      ssize_t n;
      while ((n = read(pipe_fd[0], buf, sizeof(buf))) > 0) {
        child_out.append(buf, static_cast<size_t>(n));
        if (child_out.find("ready") != std::string::npos) child_ready = true;
      }
    });
    // The zmq child says "ready" once it has received a probe; DDS children once matched.
    const auto t0 = std::chrono::steady_clock::now();
    while (s.impl != "zmq" && !child_ready &&
           std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  pace(s, send, ready);
  Result r;
  if (same_process) {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // drain
    r = summarise(local->recorder, s.count);
    local.reset();
  } else {
    int status = 0;
    waitpid(child, &status, 0);
    child_reader.join();
    close(pipe_fd[0]);
    std::istringstream in(child_out.substr(child_out.rfind("result")));
    std::string word;
    in >> word >> r.received >> r.p50 >> r.p99 >> r.rate_hz;
    r.sent = s.count;
  }
  if (pub_container) pub_container->stop();
  return r;
}

int run_subscriber(const Spec& s) {
  std::unique_ptr<harc::Context> ctx;
  std::unique_ptr<RawDds> dds;
  zmq::context_t zctx(1);
  std::unique_ptr<Subscriber> sub;
  if (is_harc(s.impl)) {
    harc::ContextOptions o;
    o.domain_id = s.domain;
    o.process_name = "bench_sub";
    ctx = std::make_unique<harc::Context>(o);
    sub = std::make_unique<HarcSubscriber>(*ctx, s.impl == kHarcInline);
  } else if (s.impl == "dds") {
    dds = std::make_unique<RawDds>(s.domain);
    sub = std::make_unique<DdsSubscriber>(*dds);
  } else {
    sub = std::make_unique<ZmqSubscriber>(zctx, zmq_endpoint(s, false));
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (!sub->ready() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::printf("ready\n");
  std::fflush(stdout);
  // Wait for the last sample, or for the stream to stop.
  uint64_t last_seen = 0;
  auto last_change = std::chrono::steady_clock::now();
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    uint64_t n;
    {
      std::lock_guard<std::mutex> lock(sub->recorder.mutex);
      n = sub->recorder.received;
    }
    if (n >= s.count) break;
    if (n != last_seen) {
      last_seen = n;
      last_change = std::chrono::steady_clock::now();
    } else if (std::chrono::steady_clock::now() - last_change > std::chrono::seconds(5)) {
      break;
    }
  }
  const Result r = summarise(sub->recorder, s.count);
  std::printf("result %llu %.3f %.3f %.1f\n", static_cast<unsigned long long>(r.received), r.p50,
              r.p99, r.rate_hz);
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() == 7 && args[0] == "--role") {
    Spec s{args[2], std::stoul(args[3]), std::stoull(args[4]),
           0,       std::stoi(args[5]),  std::stoi(args[6])};
    return run_subscriber(s);
  }
  bool quick = false;
  int rounds = 3;
  std::string json_path;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--quick") quick = true;
    else if (args[i] == "--rounds" && i + 1 < args.size())
      rounds = std::max(1, std::stoi(args[++i]));
    else if (args[i] == "--json" && i + 1 < args.size()) json_path = args[++i];
  }
  const std::string self = "/proc/self/exe";
  char exe[4096] = {0};
  if (readlink(self.c_str(), exe, sizeof(exe) - 1) <= 0) return 1;
  struct Load {
    size_t size;
    double rate;
    uint64_t count;
  };
  const std::vector<Load> loads =
      quick ? std::vector<Load>{{64, 500, 300}, {4096, 500, 300}, {262144, 100, 100}}
            : std::vector<Load>{{64, 1000, 3000},
                                {4096, 1000, 3000},
                                {262144, 100, 500},
                                {64, 0, 20000},
                                {4096, 0, 20000}};
  std::ostringstream json;
  json << "[\n";
  std::printf("%-11s %-8s %7s %-7s %9s %9s %9s %12s %9s %9s\n", "impl", "size", "rate", "mode",
              "p50_us", "p99_us", "lost", "recv_rate_hz", "p50/dds", "p99/dds");
  int base_domain = 60 + getpid() % 40;
  int port = 42000 + getpid() % 1000;
  bool first = true;
  for (const auto& load : loads) {
    for (bool same : {true, false}) {
      std::map<std::string, std::vector<Result>> runs;
      for (int round = 0; round < rounds; ++round) {
        for (const std::string impl : {"dds", "harc", "harc-inline", "zmq"}) {
          Spec s{impl, load.size, load.count, load.rate, base_domain++ % 200, port++};
          runs[impl].push_back(run_case(s, same, exe));
        }
      }
      std::map<std::string, Result> results;
      for (auto& [impl, v] : runs) {
        // The median round by p50; losses summed over all rounds.
        std::sort(v.begin(), v.end(),
                  [](const Result& a, const Result& b) { return a.p50 < b.p50; });
        Result median = v[v.size() / 2];
        median.sent = median.received = 0;
        for (const auto& r : v) {
          median.sent += r.sent;
          median.received += r.received;
        }
        results[impl] = median;
      }
      for (const std::string impl : {"harc", "harc-inline", "dds", "zmq"}) {
        const Result& r = results[impl];
        const Result& d = results["dds"];
        const double q50 = d.p50 > 0 ? r.p50 / d.p50 : 0, q99 = d.p99 > 0 ? r.p99 / d.p99 : 0;
        std::printf("%-11s %-8zu %7.0f %-7s %9.1f %9.1f %9llu %12.0f %9.2f %9.2f\n", impl.c_str(),
                    load.size, load.rate, same ? "same" : "2-proc", r.p50, r.p99,
                    static_cast<unsigned long long>(r.sent - std::min(r.sent, r.received)),
                    r.rate_hz, q50, q99);
        std::fflush(stdout);
        json << (first ? "" : ",\n") << "  {\"impl\": \"" << impl << "\", \"size\": " << load.size
             << ", \"rate_hz\": " << load.rate << ", \"mode\": \"" << (same ? "same" : "2-proc")
             << "\", \"p50_us\": " << r.p50 << ", \"p99_us\": " << r.p99 << ", \"sent\": " << r.sent
             << ", \"received\": " << r.received << ", \"recv_rate_hz\": " << r.rate_hz
             << ", \"p50_ratio_to_dds\": " << q50 << ", \"p99_ratio_to_dds\": " << q99 << "}";
        first = false;
      }
    }
  }
  json << "\n]\n";
  if (!json_path.empty()) std::ofstream(json_path) << json.str();
  return 0;
}
