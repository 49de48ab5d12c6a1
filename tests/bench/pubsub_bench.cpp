// Pub/sub latency and throughput: harc against raw Fast DDS (DataWriter/DataReader with the
// same QoS), Eclipse Cyclone DDS (libddsc, C API, the same QoS) and ZeroMQ PUB/SUB (the old
// walker's transport), side by side in one run; harc both with the default executor hand-over
// and with inline_when_idle delivery.
//
//   pubsub_bench [--quick] [--rounds N] [--json FILE]   one-way, same process and two processes,
//                                                       64 B, 4 KiB, 256 KiB
//   pubsub_bench --round-trip [--quick] ...              ping/pong across two processes at 1 kHz,
//                                                       64 B and 4 KiB, with the one-way rows
//   pubsub_bench --throughput [--quick] ...              64 B across two processes, paced and
//                                                       as fast as the writer goes
//   --spin-compare  adds `harc-spin`: the default hand-over with the executor's
//               spin-then-block wait on (executor_spin = Executor::kSpinBudget), interleaved.
//   --variants  adds the fastest raw Fast DDS 2.9 configurations and Cyclone best effort,
//               interleaved with the rest (DdsSetup below; the bounded type carries <= 4 KiB,
//               so these skip 256 KiB): dds-rel, dds-rel-ds, dds-be, dds-be-ds, dds-udp,
//               cyclone-be. A `ds` column says whether data-sharing carried the samples.
//   --impl A,B,... only these implementations (any of the above), in this order;
//   --mode NAME (same | 2-proc | round-trip), --count N   only this mode and N measured
//               samples per load (for profiling one case; missing ratios read 0).
//   --threads   per-thread context switches per sample over the measured window of each
//               two-process case, both processes, with each thread's name and where it waits
//               (thread_wakeups.hpp), e.g. --impl dds,cyclone --mode round-trip --threads.
// The run ends with a Markdown table of every row's p50/p99 and its ratios to `cyclone` and
// `dds`, to paste into docs/benchmarks.md.
// Each case runs N rounds (default 3), the implementations interleaved within a round so that
// machine noise hits all of them alike; the table reports the median round (by p50).
// One-way latency runs from the publisher's steady clock to the subscriber's (one host, so the
// clocks are the same); a round trip is the pinger's send to its receipt of the echo. The
// publisher sends at a fixed rate (0: back to back); lost samples are counted, and harc's
// hand-over backlog episodes (dds.handover_backlog: the queue was full and samples waited in the
// DDS history; the hand-over drops none) are reported apart from DDS's losses.
// Cyclone DDS runs with its default configuration (UDP; Debian's build has no shared memory).
#include "thread_wakeups.hpp"

#include <harc/base/file.hpp>
#include <harc/runtime/qos_fastdds.hpp>

#include <harc/msg/system.hpp>
#include <harc/runtime/testing.hpp>

#include <dds/dds.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <zmq.hpp>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "system.h"  // Cyclone's idlc output for harc's idl/system.idl (BenchPayload_)

namespace {

namespace fdds = eprosima::fastdds::dds;
using Payload = harc_msgs::msg::BenchPayload;
using BoundedPayload = harc_msgs::msg::BoundedBenchPayload;
using CyclonePayload = harc_msgs_msg_dds__BenchPayload_;
constexpr size_t kHeaderBytes = 16;       // seq + sent_ns
constexpr size_t kBoundedDataMax = 4096;  // BoundedBenchPayload_'s sequence<uint8, 4096>

int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double cpu_ms() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return (static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3) +
         (static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e3);
}

// Same QoS everywhere: reliable, keep last 64, volatile (no loss at these rates).
const harc::Qos kQos = harc::qos::reliable(64);
constexpr int kDepth = 64;
constexpr uint64_t kWarmup = 50;
const std::string kPing = "/bench";
const std::string kPong = "/bench_pong";
// `harc`: the subscription callback runs on the component's executor (the default);
// `harc-inline`: SubscriptionOptions::inline_when_idle, on the DDS thread when idle.
// `harc-spin` (--spin-compare): `harc` with ContextOptions::executor_spin = kSpinBudget.
const std::string kHarcInline = "harc-inline";
const std::string kHarcSpin = "harc-spin";

/// How a raw Fast DDS link is set up. `dds` is harc's own set-up: the unbounded BenchPayload,
/// harc's QoS (DYNAMIC_REUSABLE history memory), SHM + UDPv4, and data-sharing AUTOMATIC,
/// which Fast DDS 2.9 grants only to bounded types in PREALLOCATED memory, so never here.
/// The variants use BoundedBenchPayload (the same CDR) in PREALLOCATED memory and change one
/// thing at a time: reliability, data-sharing, the transports.
struct DdsSetup {
  bool bounded = false;
  bool reliable = true;
  bool data_sharing = false;  ///< ON: creating the endpoint fails where it cannot apply
  bool shm = true;            ///< false: UDPv4 only (Debian's Cyclone has no shared memory)
};
const std::map<std::string, DdsSetup> kDdsSetups = {
    {"dds", {}},
    {"dds-rel", {true, true, false, true}},    // bounded, reliable, SHM, no data-sharing
    {"dds-rel-ds", {true, true, true, true}},  // bounded, reliable, data-sharing
    {"dds-be", {true, false, false, true}},    // bounded, best effort, SHM
    {"dds-be-ds", {true, false, true, true}},  // bounded, best effort, data-sharing
    {"dds-udp", {true, true, false, false}},   // bounded, reliable, UDPv4 only
};
const std::vector<std::string> kVariants = {"dds-rel",   "dds-rel-ds", "dds-be",
                                            "dds-be-ds", "dds-udp",    "cyclone-be"};
// Report order (also every name --impl accepts).
const std::vector<std::string> kReported = {"harc",    "harc-spin",  "harc-inline", "dds",
                                            "dds-rel", "dds-rel-ds", "dds-be",      "dds-be-ds",
                                            "dds-udp", "cyclone",    "cyclone-be",  "zmq"};
bool is_harc(const std::string& impl) {
  return impl == "harc" || impl == kHarcInline || impl == kHarcSpin;
}
/// Whether `impl` can carry a sample of `size` bytes (the bounded type holds 4 KiB of data).
bool fits(const std::string& impl, size_t size) {
  const auto it = kDdsSetups.find(impl);
  return it == kDdsSetups.end() || !it->second.bounded || size <= kHeaderBytes + kBoundedDataMax;
}

enum class Mode { kSame, kTwoProcess, kRoundTrip };
const char* mode_name(Mode m) {
  return m == Mode::kSame ? "same" : m == Mode::kTwoProcess ? "2-proc" : "round-trip";
}

/// Collects latencies (now - sent_ns) of received samples, thread-safe.
struct Recorder {
  std::mutex mutex;
  std::vector<double> latency_us;
  uint64_t received = 0;  // after warm-up
  uint64_t last_seq = 0;
  int64_t first_ns = 0, last_ns = 0;
  void on_sample(uint64_t seq, int64_t sent_ns) {
    const int64_t now = steady_ns();
    std::lock_guard<std::mutex> lock(mutex);
    last_seq = std::max(last_seq, seq);
    if (seq < kWarmup) return;
    if (received == 0) first_ns = now;
    last_ns = now;
    ++received;
    latency_us.push_back(static_cast<double>(now - sent_ns) / 1e3);
  }
};

struct Result {
  uint64_t sent = 0, received = 0, handover_backlog = 0;
  double p50 = 0, p99 = 0, rate_hz = 0, cpu_ms = 0;
  int data_sharing = -1;  // the child's foreign data-sharing segments; -1: not a Fast DDS link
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
  std::string impl;
  Mode mode = Mode::kSame;
  size_t size = 64;
  uint64_t count = 0;  // measured samples (after warm-up)
  double rate = 0;     // Hz; 0 = as fast as possible
  int domain = 0;
  int port = 0;          // zmq: ping on port, pong on port + 1
  bool threads = false;  // --threads: per-thread switches over the measured window
  int linger_ms = 0;     // how long the child stays after its result (for the last snapshot)
};

// ---- one implementation's endpoints in one process ----------------------------------------
// A Link writes to `out` (when not empty) and reads `in` (when not empty), calling on_sample
// on the delivering thread; matched() is true once both ends it has see a peer.

using SampleFn = std::function<void(uint64_t seq, int64_t sent_ns)>;

class Link {
 public:
  virtual ~Link() = default;
  virtual void send(uint64_t seq, int64_t sent_ns) = 0;
  virtual bool matched() = 0;
  /// Samples the transport delivered that the hand-over dropped (harc only).
  virtual uint64_t handover_backlog() { return 0; }
  /// Fast DDS: how many data-sharing segments of other participants this process maps (> 0:
  /// data-sharing carries this link's samples); -1 for the other implementations.
  virtual int data_sharing_segments() { return -1; }
};

class HarcLink final : public Link {
 public:
  HarcLink(harc::Context& ctx, bool inline_when_idle, const std::string& out, const std::string& in,
           size_t size, SampleFn on_sample)
      : pub_container_(ctx), sub_container_(ctx) {
    payload_.data().resize(size > kHeaderBytes ? size - kHeaderBytes : 0);
    if (!out.empty()) {
      auto& probe = pub_container_.add_as<harc::testing::Probe>("bench_pub");
      pub_ = probe.create_publisher<Payload>(out, kQos);
    }
    if (!in.empty()) {
      sub_probe_ = &sub_container_.add_as<harc::testing::Probe>("bench_sub");
      harc::SubscriptionOptions options;
      options.inline_when_idle = inline_when_idle;
      sub_ = sub_probe_->create_subscription<Payload>(
          in, kQos, [on_sample](const Payload& p) { on_sample(p.seq(), p.sent_ns()); }, options);
      sub_container_.start();
    }
    has_out_ = !out.empty();
  }
  ~HarcLink() override {
    sub_container_.stop();
    pub_container_.stop();
  }
  void send(uint64_t seq, int64_t sent_ns) override {
    payload_.seq(seq);
    payload_.sent_ns(sent_ns);
    pub_.publish(payload_);
  }
  bool matched() override {
    return (!has_out_ || pub_.matched_count() > 0) && (!sub_probe_ || sub_.matched_count() > 0);
  }
  uint64_t handover_backlog() override {
    if (!sub_probe_) return 0;
    const auto c = sub_probe_->counters();
    const auto it = c.find("dds.handover_backlog");
    return it == c.end() ? 0 : static_cast<uint64_t>(it->second);
  }

 private:
  harc::Container pub_container_, sub_container_;
  harc::testing::Probe* sub_probe_ = nullptr;
  harc::Publisher<Payload> pub_;
  harc::Subscription sub_;
  Payload payload_;
  bool has_out_ = false;
};

/// Distinct /dev/shm/fast_datasharing_<GUID> segments mapped in this process whose GUID is
/// not `own_prefix`'s: a peer's data-sharing writer pool or reader notification, which Fast
/// DDS maps only for a match that data-sharing serves.
int foreign_data_sharing_segments(const std::string& own_prefix) {
  std::set<std::string> names;
  std::istringstream maps(harc::read_file("/proc/self/maps", 16u << 20));
  for (std::string line; std::getline(maps, line);) {
    const auto at = line.find("/dev/shm/fast_datasharing_");
    if (at != std::string::npos && line.find(own_prefix, at) == std::string::npos)
      names.insert(line.substr(at));
  }
  return static_cast<int>(names.size());
}

/// Raw Fast DDS, set up as `setup` says, with the same QoS otherwise (keep last 64, volatile,
/// synchronous publishing, the same SHM segment size as harc's); P is the payload type.
template <class P>
class DdsLink final : public Link, public fdds::DataReaderListener {
 public:
  DdsLink(int domain, const DdsSetup& setup, const std::string& out, const std::string& in,
          size_t size, SampleFn on_sample)
      : on_sample_(std::move(on_sample)) {
    payload_.data().resize(size > kHeaderBytes ? size - kHeaderBytes : 0);
    auto* f = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos pq;
    f->get_default_participant_qos(pq);
    pq.transport().user_transports = {
        std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>()};
    if (setup.shm) {
      auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
      shm->segment_size(8u << 20);  // as harc's default
      pq.transport().user_transports.insert(pq.transport().user_transports.begin(), shm);
    }
    pq.transport().use_builtin_transports = false;
    participant_ = f->create_participant(domain, pq);
    if (participant_ == nullptr) throw std::runtime_error("dds: cannot create the participant");
    fdds::TypeSupport t(new typename harc::MessageTraits<P>::PubSubType());
    t.register_type(participant_);
    const harc::Qos q = setup.reliable ? kQos : harc::qos::sensor(kDepth);
    fdds::DataWriterQos wq = harc::to_writer_qos(q);
    fdds::DataReaderQos rq = harc::to_reader_qos(q);
    if (setup.bounded) {
      // Data-sharing needs a bounded type in preallocated memory; without it, say so (OFF),
      // or AUTOMATIC would turn it on.
      wq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_MEMORY_MODE;
      rq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_MEMORY_MODE;
      if (setup.data_sharing) {
        wq.data_sharing().on("/dev/shm");
        rq.data_sharing().on("/dev/shm");
      } else {
        wq.data_sharing().off();
        rq.data_sharing().off();
      }
    }
    auto topic = [&](const std::string& name) {
      if (topics_.count(name) == 0)
        topics_[name] =
            participant_->create_topic("rt" + name, t.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
      return topics_[name];
    };
    if (!out.empty()) {
      auto* p = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
      writer_ = p->create_datawriter(topic(out), wq);
      if (writer_ == nullptr) throw std::runtime_error("dds: cannot create the writer");
    }
    if (!in.empty()) {
      auto* s = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
      reader_ = s->create_datareader(topic(in), rq, this);
      if (reader_ == nullptr) throw std::runtime_error("dds: cannot create the reader");
    }
  }
  ~DdsLink() override {
    if (reader_) reader_->set_listener(nullptr);
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  void send(uint64_t seq, int64_t sent_ns) override {
    payload_.seq(seq);
    payload_.sent_ns(sent_ns);
    writer_->write(&payload_);
  }
  bool matched() override {
    fdds::PublicationMatchedStatus ps;
    if (writer_) writer_->get_publication_matched_status(ps);
    fdds::SubscriptionMatchedStatus ss;
    if (reader_) reader_->get_subscription_matched_status(ss);
    return (!writer_ || ps.current_count > 0) && (!reader_ || ss.current_count > 0);
  }
  void on_data_available(fdds::DataReader* r) override {
    fdds::SampleInfo info;
    while (r->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) on_sample_(sample_.seq(), sample_.sent_ns());
    }
  }
  int data_sharing_segments() override {
    std::ostringstream own;
    own << participant_->guid().guidPrefix;
    return foreign_data_sharing_segments(own.str());
  }

 private:
  SampleFn on_sample_;
  fdds::DomainParticipant* participant_ = nullptr;
  std::map<std::string, fdds::Topic*> topics_;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  P payload_, sample_;
};

/// Cyclone DDS through its C API; the type is idlc's from harc's system.idl, the sample is
/// delivered by a data-available listener on Cyclone's receive thread (as Fast DDS's).
/// Reliable (`cyclone`) or best effort (`cyclone-be`).
class CycloneLink final : public Link {
 public:
  CycloneLink(int domain, bool reliable, const std::string& out, const std::string& in, size_t size,
              SampleFn on_sample)
      : on_sample_(std::move(on_sample)), data_(size > kHeaderBytes ? size - kHeaderBytes : 0) {
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
    if (participant_ < 0) throw std::runtime_error("cyclone: cannot create participant");
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                         DDS_MSECS(100));
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, kDepth);
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    auto topic = [&](const std::string& name) {
      return dds_create_topic(participant_, &harc_msgs_msg_dds__BenchPayload__desc,
                              ("rt" + name).c_str(), nullptr, nullptr);
    };
    if (!out.empty()) writer_ = dds_create_writer(participant_, topic(out), q, nullptr);
    if (!in.empty()) {
      dds_listener_t* l = dds_create_listener(this);
      dds_lset_data_available(l, &CycloneLink::on_data);
      reader_ = dds_create_reader(participant_, topic(in), q, l);
      dds_delete_listener(l);
    }
    dds_delete_qos(q);
    if (writer_ < 0 || reader_ < 0) throw std::runtime_error("cyclone: cannot create endpoints");
  }
  ~CycloneLink() override { dds_delete(participant_); }
  void send(uint64_t seq, int64_t sent_ns) override {
    CyclonePayload p{};
    p.seq = seq;
    p.sent_ns = sent_ns;
    p.data._buffer = data_.data();
    p.data._length = p.data._maximum = static_cast<uint32_t>(data_.size());
    p.data._release = false;
    dds_write(writer_, &p);
  }
  bool matched() override {
    dds_publication_matched_status_t ps{};
    if (writer_) dds_get_publication_matched_status(writer_, &ps);
    dds_subscription_matched_status_t ss{};
    if (reader_) dds_get_subscription_matched_status(reader_, &ss);
    return (!writer_ || ps.current_count > 0) && (!reader_ || ss.current_count > 0);
  }

 private:
  static void on_data(dds_entity_t reader, void* arg) {
    auto* self = static_cast<CycloneLink*>(arg);
    constexpr int kBatch = 16;
    for (;;) {
      void* samples[kBatch] = {nullptr};
      dds_sample_info_t infos[kBatch];
      const int n = dds_take(reader, samples, infos, kBatch, kBatch);  // loaned samples
      if (n <= 0) return;
      for (int k = 0; k < n; ++k) {
        if (!infos[k].valid_data) continue;
        const auto* p = static_cast<const CyclonePayload*>(samples[k]);
        self->on_sample_(p->seq, p->sent_ns);
      }
      dds_return_loan(reader, samples, n);
    }
  }
  SampleFn on_sample_;
  std::vector<uint8_t> data_;
  dds_entity_t participant_ = 0, writer_ = 0, reader_ = 0;
};

struct ZmqHeader {
  uint64_t seq;
  int64_t sent_ns;
};

/// ZeroMQ PUB (bound) and SUB (connected). PUB/SUB has no matching: the pinger probes with
/// warm-up sequence numbers until one arrives (or the child reports it got one).
class ZmqLink final : public Link {
 public:
  ZmqLink(const std::string& out, const std::string& in, size_t size, SampleFn on_sample)
      : ctx_(1), buf_(std::max(size, sizeof(ZmqHeader))), on_sample_(std::move(on_sample)) {
    if (!out.empty()) {
      pub_ = std::make_unique<zmq::socket_t>(ctx_, zmq::socket_type::pub);
      pub_->set(zmq::sockopt::sndhwm, 0);
      pub_->bind(out);
    }
    if (!in.empty()) {
      sub_ = std::make_unique<zmq::socket_t>(ctx_, zmq::socket_type::sub);
      sub_->set(zmq::sockopt::rcvhwm, 0);
      sub_->set(zmq::sockopt::subscribe, "");
      sub_->set(zmq::sockopt::rcvtimeo, 50);
      sub_->connect(in);
      thread_ = std::thread([this] { loop(); });
    }
  }
  ~ZmqLink() override {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  void send(uint64_t seq, int64_t sent_ns) override {
    const ZmqHeader h{seq, sent_ns};
    std::memcpy(buf_.data(), &h, sizeof(h));
    pub_->send(zmq::buffer(buf_), zmq::send_flags::none);
  }
  bool matched() override { return !sub_ || got_any_.load(); }

 private:
  void loop() {
    while (!stop_) {
      zmq::message_t m;
      if (!sub_->recv(m) || m.size() < sizeof(ZmqHeader)) continue;
      ZmqHeader h;
      std::memcpy(&h, m.data(), sizeof(h));
      got_any_ = true;
      on_sample_(h.seq, h.sent_ns);
    }
  }
  zmq::context_t ctx_;
  std::vector<uint8_t> buf_;
  SampleFn on_sample_;
  std::unique_ptr<zmq::socket_t> pub_, sub_;
  std::atomic<bool> stop_{false}, got_any_{false};
  std::thread thread_;
};

/// Builds `impl`'s link; harc's Context is created here and kept in `ctx`.
std::unique_ptr<Link> make_link(const Spec& s, const std::string& out, const std::string& in,
                                const std::string& zmq_out, const std::string& zmq_in,
                                SampleFn on_sample, std::unique_ptr<harc::Context>& ctx) {
  if (is_harc(s.impl)) {
    harc::ContextOptions o;
    o.domain_id = s.domain;
    o.process_name = "bench";
    if (s.impl == kHarcSpin) o.executor_spin = harc::Executor::kSpinBudget;
    ctx = std::make_unique<harc::Context>(o);
    return std::make_unique<HarcLink>(*ctx, s.impl == kHarcInline, out, in, s.size,
                                      std::move(on_sample));
  }
  if (const auto dds = kDdsSetups.find(s.impl); dds != kDdsSetups.end()) {
    if (dds->second.bounded)
      return std::make_unique<DdsLink<BoundedPayload>>(s.domain, dds->second, out, in, s.size,
                                                       on_sample);
    return std::make_unique<DdsLink<Payload>>(s.domain, dds->second, out, in, s.size, on_sample);
  }
  if (s.impl == "cyclone" || s.impl == "cyclone-be")
    return std::make_unique<CycloneLink>(s.domain, s.impl == "cyclone", out, in, s.size, on_sample);
  return std::make_unique<ZmqLink>(zmq_out, zmq_in, s.size, std::move(on_sample));
}

std::string zmq_tcp(int port) { return "tcp://127.0.0.1:" + std::to_string(port); }

// ---- the measuring process ------------------------------------------------------------------

/// Sends kWarmup + s.count samples at s.rate once `ready`; `measuring` runs just before the
/// first measured one.
void pace(const Spec& s, Link& link, const std::function<bool()>& ready,
          const std::function<void()>& measuring) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  uint64_t probe = 0;
  while (!ready() && std::chrono::steady_clock::now() < deadline) {
    if (s.impl == "zmq") link.send(probe++ % kWarmup, steady_ns());  // warm-up: not recorded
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
    if (seq == kWarmup) measuring();
    link.send(seq, steady_ns());
  }
}

/// The child process and what it writes to its stdout ("ready", then "result ...").
struct Child {
  pid_t pid = -1;
  int out_fd = -1;
  std::string out;
  std::mutex mutex;
  std::atomic<bool> ready{false}, done{false};
  std::thread reader;

  /// Waits for it to end and reads its result line (all zero when there is none).
  Result finish() {
    int status = 0;
    waitpid(pid, &status, 0);
    reader.join();
    close(out_fd);
    Result c;
    const auto at = out.rfind("result");
    if (at != std::string::npos) {
      std::istringstream in(out.substr(at));
      std::string word;
      in >> word >> c.received >> c.p50 >> c.p99 >> c.rate_hz >> c.handover_backlog >> c.cpu_ms >>
          c.data_sharing;
    }
    return c;
  }
};

/// Per-thread switches of one process per measured sample, as a few printed lines.
void print_threads(const char* who, const std::vector<harc::bench::ThreadSample>& before,
                   const std::vector<harc::bench::ThreadSample>& after, uint64_t samples) {
  if (after.empty()) {
    std::printf("  %-4s (gone before the last snapshot: no counts)\n", who);
    return;
  }
  double vol = 0, invol = 0;
  int quiet = 0;
  for (const auto& t : harc::bench::wakeups_between(
           before, after, static_cast<double>(std::max<uint64_t>(samples, 1)))) {
    vol += t.voluntary;
    invol += t.involuntary;
    if (t.voluntary + t.involuntary < 0.01) {
      ++quiet;
      continue;
    }
    std::printf("  %-4s %7d %-15s %6.2f %6.2f  %s\n", who, t.tid, t.comm.c_str(), t.voluntary,
                t.involuntary, t.waits_in.c_str());
  }
  std::printf("  %-4s %-23s %6.2f %6.2f  (total; %d threads under 0.01 left out)\n", who, "total",
              vol, invol, quiet);
}

/// Runs the publisher (one-way) or pinger (round trip) here; the subscriber in this process
/// (kSame) or in a child process running `self --role ...`.
Result run_case(const Spec& s, const std::string& self) {
  Child child;
  if (s.mode != Mode::kSame) {
    int pipe_fd[2] = {-1, -1};
    if (pipe(pipe_fd) != 0) std::abort();
    child.pid = fork();
    if (child.pid < 0) std::abort();
    if (child.pid == 0) {
      dup2(pipe_fd[1], 1);
      close(pipe_fd[0]);
      execl(self.c_str(), self.c_str(), "--role", s.mode == Mode::kRoundTrip ? "pong" : "sub",
            s.impl.c_str(), std::to_string(s.size).c_str(), std::to_string(s.count).c_str(),
            std::to_string(s.domain).c_str(), std::to_string(s.port).c_str(),
            std::to_string(s.linger_ms).c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    close(pipe_fd[1]);
    child.out_fd = pipe_fd[0];
  }
  Recorder recorder;
  std::unique_ptr<harc::Context> ctx;
  std::unique_ptr<Link> link;
  const SampleFn record = [&recorder](uint64_t seq, int64_t sent) {
    recorder.on_sample(seq, sent);
  };
  switch (s.mode) {
    case Mode::kSame:
      link = make_link(s, kPing, kPing, "inproc://bench" + std::to_string(s.port),
                       "inproc://bench" + std::to_string(s.port), record, ctx);
      break;
    case Mode::kTwoProcess: link = make_link(s, kPing, "", zmq_tcp(s.port), "", record, ctx); break;
    case Mode::kRoundTrip:
      link = make_link(s, kPing, kPong, zmq_tcp(s.port), zmq_tcp(s.port + 1), record, ctx);
      break;
  }

  if (child.pid > 0) {
    child.reader = std::thread([&child] {
      char buf[512];
      ssize_t n;
      while ((n = read(child.out_fd, buf, sizeof(buf))) > 0) {
        std::lock_guard<std::mutex> lock(child.mutex);
        child.out.append(buf, static_cast<size_t>(n));
        if (child.out.find("ready") != std::string::npos) child.ready = true;
        if (child.out.find("result") != std::string::npos) child.done = true;
      }
    });
    // DDS children say "ready" once matched; the zmq child once a probe arrived.
    const auto t0 = std::chrono::steady_clock::now();
    while (s.impl != "zmq" && !child.ready &&
           std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  std::vector<harc::bench::ThreadSample> here_before, child_before;
  const auto snapshot_both = [&](std::vector<harc::bench::ThreadSample>& here,
                                 std::vector<harc::bench::ThreadSample>& there) {
    if (!s.threads || child.pid <= 0) return;
    here = harc::bench::snapshot_threads(getpid());
    there = harc::bench::snapshot_threads(child.pid);
  };
  pace(
      s, *link,
      [&] {
        // A zmq ponger cannot say when it matched; an echo coming back (matched()) shows it.
        const bool zmq_round_trip = s.impl == "zmq" && s.mode == Mode::kRoundTrip;
        return link->matched() && (s.mode == Mode::kSame || zmq_round_trip || child.ready);
      },
      [&] { snapshot_both(here_before, child_before); });
  Result r;
  if (s.mode == Mode::kTwoProcess) {
    // The subscriber's last snapshot once it has its result (it lingers for it).
    const auto t0 = std::chrono::steady_clock::now();
    while (s.threads && !child.done &&
           std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  } else {
    // Drain: the echoes (or local deliveries) of the last samples, up to 2 s.
    const auto t0 = std::chrono::steady_clock::now();
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(recorder.mutex);
        if (recorder.received >= s.count) break;
      }
      if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(2)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  std::vector<harc::bench::ThreadSample> here_after, child_after;
  snapshot_both(here_after, child_after);
  if (s.mode == Mode::kTwoProcess) {
    r = child.finish();
    r.sent = s.count;
  } else {
    r = summarise(recorder, s.count);
    r.handover_backlog = link->handover_backlog();
    if (child.pid > 0) {
      const Result c = child.finish();
      r.handover_backlog += c.handover_backlog;
      r.cpu_ms = c.cpu_ms;  // the ponger's CPU
      r.data_sharing = c.data_sharing;
    }
  }
  if (s.threads && child.pid > 0) {
    std::printf("threads %s %s %zu B: context switches per %s (voluntary, involuntary)\n",
                s.impl.c_str(), mode_name(s.mode), s.size,
                s.mode == Mode::kRoundTrip ? "round trip" : "sample");
    std::printf("  %-4s %7s %-15s %6s %6s  %s\n", "proc", "tid", "comm", "vol", "invol",
                "waits in (at the last snapshot)");
    print_threads(s.mode == Mode::kRoundTrip ? "ping" : "pub", here_before, here_after, s.count);
    print_threads(s.mode == Mode::kRoundTrip ? "pong" : "sub", child_before, child_after, s.count);
    std::fflush(stdout);
  }
  link.reset();
  return r;
}

/// The child: a one-way subscriber ("sub") or an echoing ponger ("pong").
int run_child(const Spec& s, bool pong) {
  std::unique_ptr<harc::Context> ctx;
  Recorder recorder;
  std::atomic<uint64_t> last_seq{0};
  std::atomic<Link*> self{nullptr};  // a zmq probe may arrive before make_link returns
  const SampleFn handle = [&](uint64_t seq, int64_t sent) {
    Link* echo = self.load();
    if (pong && echo != nullptr) {
      echo->send(seq, sent);
      uint64_t prev = last_seq.load();
      while (seq > prev && !last_seq.compare_exchange_weak(prev, seq)) {
      }
    }
    recorder.on_sample(seq, sent);
  };
  std::unique_ptr<Link> link =
      pong ? make_link(s, kPong, kPing, zmq_tcp(s.port + 1), zmq_tcp(s.port), handle, ctx)
           : make_link(s, "", kPing, "", zmq_tcp(s.port), handle, ctx);
  self.store(link.get());
  const auto t0 = std::chrono::steady_clock::now();
  while (!link->matched() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::printf("ready\n");
  std::fflush(stdout);
  const double cpu0 = cpu_ms();
  const auto wall0 = std::chrono::steady_clock::now();
  // Wait for the last sample, or for the stream to stop for 5 s.
  uint64_t last_seen = 0;
  auto last_change = std::chrono::steady_clock::now();
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    uint64_t n;
    {
      std::lock_guard<std::mutex> lock(recorder.mutex);
      n = recorder.received;
    }
    if (n >= s.count || last_seq.load() + 1 >= kWarmup + s.count) break;
    if (n != last_seen) {
      last_seen = n;
      last_change = std::chrono::steady_clock::now();
    } else if (std::chrono::steady_clock::now() - last_change > std::chrono::seconds(5)) {
      break;
    }
  }
  if (pong) std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the last echoes
  const double wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0).count();
  Result r = summarise(recorder, s.count);
  // CPU per second of the measured stream, in ms/s (1000 = one core busy).
  const double cpu_per_s = (cpu_ms() - cpu0) / std::max(wall_ms, 1.0) * 1e3;
  std::printf("result %llu %.3f %.3f %.1f %llu %.1f %d\n",
              static_cast<unsigned long long>(r.received), r.p50, r.p99, r.rate_hz,
              static_cast<unsigned long long>(link->handover_backlog()), cpu_per_s,
              link->data_sharing_segments());
  std::fflush(stdout);
  std::this_thread::sleep_for(std::chrono::milliseconds(s.linger_ms));
  link.reset();
  return 0;
}

struct Load {
  size_t size;
  double rate;
  uint64_t count;
  std::vector<Mode> modes;
};

std::vector<Load> loads_for(const std::string& what, bool quick) {
  const std::vector<Mode> one_way = {Mode::kSame, Mode::kTwoProcess};
  const std::vector<Mode> rt = {Mode::kTwoProcess, Mode::kRoundTrip};
  const std::vector<Mode> two = {Mode::kTwoProcess};
  if (what == "round-trip")
    return quick ? std::vector<Load>{{64, 1000, 300, rt}, {4096, 1000, 300, rt}}
                 : std::vector<Load>{{64, 1000, 3000, rt}, {4096, 1000, 3000, rt}};
  if (what == "throughput")
    return quick ? std::vector<Load>{{64, 10000, 5000, two}, {64, 0, 5000, two}}
                 : std::vector<Load>{
                       {64, 10000, 30000, two}, {64, 30000, 60000, two}, {64, 0, 60000, two}};
  return quick ? std::vector<Load>{{64, 500, 300, one_way},
                                   {4096, 500, 300, one_way},
                                   {262144, 100, 100, one_way}}
               : std::vector<Load>{{64, 1000, 3000, one_way},
                                   {4096, 1000, 3000, one_way},
                                   {262144, 100, 500, one_way},
                                   {64, 0, 20000, one_way},
                                   {4096, 0, 20000, one_way}};
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

/// One reported row, kept for the closing table.
struct Row {
  size_t size;
  double rate;
  Mode mode;
  std::string impl;
  Result r;
  double p50_dds, p99_dds, p50_cyc, p99_cyc;
};

std::string data_sharing_cell(const Row& row) {
  if (kDdsSetups.count(row.impl) == 0) return "—";
  if (row.mode == Mode::kSame) return "(same process)";
  return row.r.data_sharing > 0 ? "yes" : "no";
}

/// The closing Markdown table: every row, its p50/p99 and ratios (paste into the docs).
void print_markdown(const std::vector<Row>& rows) {
  std::printf(
      "\n| size | rate Hz | mode | impl | p50 µs | p99 µs | p50 / cyclone | p99 / cyclone | "
      "p50 / dds | p99 / dds | lost | data-sharing |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& row : rows) {
    const uint64_t lost = row.r.sent - std::min(row.r.sent, row.r.received);
    const std::string size = row.size >= 1024 ? std::to_string(row.size / 1024) + " KiB"
                                              : std::to_string(row.size) + " B";
    std::printf("| %s | %.0f | %s | %s | %.1f | %.1f | %.2f | %.2f | %.2f | %.2f | %llu | %s |\n",
                size.c_str(), row.rate, mode_name(row.mode), row.impl.c_str(), row.r.p50, row.r.p99,
                row.p50_cyc, row.p99_cyc, row.p50_dds, row.p99_dds,
                static_cast<unsigned long long>(lost), data_sharing_cell(row).c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() == 8 && args[0] == "--role") {
    Spec s;
    s.impl = args[2];
    s.size = std::stoul(args[3]);
    s.count = std::stoull(args[4]);
    s.domain = std::stoi(args[5]);
    s.port = std::stoi(args[6]);
    s.linger_ms = std::stoi(args[7]);
    return run_child(s, args[1] == "pong");
  }
  bool quick = false, spin_compare = false, variants = false, threads = false;
  std::string what = "one-way", only_mode;
  std::vector<std::string> only;
  uint64_t count_override = 0;
  int rounds = 3;
  std::string json_path;
  const auto usage = [] {
    std::fprintf(stderr,
                 "usage: pubsub_bench [--round-trip|--throughput] [--quick] [--rounds N] "
                 "[--spin-compare] [--variants] [--impl A,B,...] [--mode NAME] [--count N] "
                 "[--threads] [--json FILE]\n");
    return 2;
  };
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--quick") quick = true;
    else if (args[i] == "--round-trip") what = "round-trip";
    else if (args[i] == "--throughput") what = "throughput";
    else if (args[i] == "--spin-compare") spin_compare = true;
    else if (args[i] == "--variants") variants = true;
    else if (args[i] == "--threads") threads = true;
    else if (args[i] == "--impl" && i + 1 < args.size()) only = split_list(args[++i]);
    else if (args[i] == "--mode" && i + 1 < args.size()) only_mode = args[++i];
    else if (args[i] == "--count" && i + 1 < args.size())
      count_override = std::max<uint64_t>(1, std::stoull(args[++i]));
    else if (args[i] == "--rounds" && i + 1 < args.size())
      rounds = std::max(1, std::stoi(args[++i]));
    else if (args[i] == "--json" && i + 1 < args.size()) json_path = args[++i];
    else return usage();
  }
  for (const std::string& impl : only) {
    if (std::find(kReported.begin(), kReported.end(), impl) == kReported.end()) {
      std::fprintf(stderr, "pubsub_bench: unknown implementation '%s'\n", impl.c_str());
      return usage();
    }
  }
  char exe[4096] = {0};
  if (readlink("/proc/self/exe", exe, sizeof(exe) - 1) <= 0) return 1;
  std::ostringstream json;
  json << "[\n";
  std::printf("%-11s %-6s %6s %-10s %8s %8s %6s %7s %10s %6s %7s %7s %7s %7s %3s\n", "impl", "size",
              "rate", "mode", "p50_us", "p99_us", "lost", "backlog", "recv_hz", "cpu", "p50/dds",
              "p99/dds", "p50/cyc", "p99/cyc", "ds");
  std::vector<std::string> impls = {"dds", "cyclone", "harc", "harc-inline", "zmq"};
  if (spin_compare) impls.insert(impls.begin() + 3, kHarcSpin);
  if (variants) impls.insert(impls.end(), kVariants.begin(), kVariants.end());
  if (!only.empty()) impls = only;
  int base_domain = 60 + getpid() % 40;
  // ZeroMQ ports below Linux's ephemeral range (32768-60999): a port in it can be taken at
  // any moment as the local end of an outgoing connection (CI failed binding one).
  constexpr int kPortWindow = 2000;
  const int port_base = 22000 + (getpid() % 5) * kPortWindow;
  int port_index = 0;
  bool first = true;
  std::vector<Row> table;
  for (auto load : loads_for(what, quick)) {
    if (count_override > 0) load.count = count_override;
    if (!only_mode.empty()) {
      std::vector<Mode> kept;
      for (const Mode m : load.modes)
        if (mode_name(m) == only_mode) kept.push_back(m);
      load.modes = kept;
    }
    std::map<Mode, std::map<std::string, std::vector<Result>>> runs;
    for (int round = 0; round < rounds; ++round) {
      for (const Mode mode : load.modes) {
        for (const std::string& impl : impls) {
          if (!fits(impl, load.size)) continue;
          const int port = port_base + (2 * port_index++) % kPortWindow;  // ping, pong = +1
          Spec s{impl, mode, load.size, load.count, load.rate, base_domain++ % 200, port};
          s.threads = threads;
          s.linger_ms = threads ? 3000 : 0;
          runs[mode][impl].push_back(run_case(s, exe));
        }
      }
    }
    for (const Mode mode : load.modes) {
      std::map<std::string, Result> results;
      for (auto& [impl, v] : runs[mode]) {
        // The median round by p50; losses summed over all rounds.
        std::sort(v.begin(), v.end(),
                  [](const Result& a, const Result& b) { return a.p50 < b.p50; });
        Result median = v[v.size() / 2];
        median.sent = median.received = median.handover_backlog = 0;
        for (const auto& r : v) {
          median.sent += r.sent;
          median.received += r.received;
          median.handover_backlog += r.handover_backlog;
          median.data_sharing = std::min(median.data_sharing, r.data_sharing);  // all rounds
        }
        results[impl] = median;
      }
      const Result none{};
      const auto find = [&](const std::string& impl) -> const Result& {
        const auto it = results.find(impl);
        return it == results.end() ? none : it->second;
      };
      const Result& d = find("dds");
      const Result& c = find("cyclone");
      auto ratio = [](double a, double b) { return b > 0 ? a / b : 0.0; };
      for (const std::string& impl : kReported) {
        if (results.count(impl) == 0) continue;
        const Result& r = find(impl);
        const uint64_t lost = r.sent - std::min(r.sent, r.received);
        table.push_back({load.size, load.rate, mode, impl, r, ratio(r.p50, d.p50),
                         ratio(r.p99, d.p99), ratio(r.p50, c.p50), ratio(r.p99, c.p99)});
        const Row& row = table.back();
        std::printf(
            "%-11s %-6zu %6.0f %-10s %8.1f %8.1f %6llu %7llu %10.0f %6.0f %7.2f %7.2f "
            "%7.2f %7.2f %3d\n",
            impl.c_str(), load.size, load.rate, mode_name(mode), r.p50, r.p99,
            static_cast<unsigned long long>(lost),
            static_cast<unsigned long long>(r.handover_backlog), r.rate_hz, r.cpu_ms, row.p50_dds,
            row.p99_dds, row.p50_cyc, row.p99_cyc, r.data_sharing);
        std::fflush(stdout);
        json << (first ? "" : ",\n") << "  {\"impl\": \"" << impl << "\", \"size\": " << load.size
             << ", \"rate_hz\": " << load.rate << ", \"mode\": \"" << mode_name(mode)
             << "\", \"p50_us\": " << r.p50 << ", \"p99_us\": " << r.p99 << ", \"sent\": " << r.sent
             << ", \"received\": " << r.received << ", \"handover_backlog\": " << r.handover_backlog
             << ", \"recv_rate_hz\": " << r.rate_hz << ", \"child_cpu_ms_per_s\": " << r.cpu_ms
             << ", \"data_sharing_segments\": " << r.data_sharing
             << ", \"p50_ratio_to_dds\": " << row.p50_dds
             << ", \"p99_ratio_to_dds\": " << row.p99_dds
             << ", \"p50_ratio_to_cyclone\": " << row.p50_cyc
             << ", \"p99_ratio_to_cyclone\": " << row.p99_cyc << "}";
        first = false;
      }
    }
  }
  json << "\n]\n";
  print_markdown(table);
  if (!json_path.empty()) std::ofstream(json_path) << json.str();
  return 0;
}
