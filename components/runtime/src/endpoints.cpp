// DDS endpoints behind the typed handles. Listener threads run no component code: they post
// a drain of the reader to the component's executor (at most one pending at a time), unless
// the subscription opted into inline_when_idle and the executor is idle.

#include <harc/runtime/context.hpp>
#include <harc/runtime/detail/dds_node.hpp>
#include <harc/runtime/detail/endpoints.hpp>
#include <harc/runtime/error.hpp>
#include <harc/runtime/executor.hpp>
#include <harc/runtime/logger.hpp>
#include <harc/runtime/names.hpp>
#include <harc/runtime/qos_fastdds.hpp>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/rtps/common/WriteParams.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

namespace harc::detail {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SampleIdentity;
using eprosima::fastrtps::rtps::WriteParams;

namespace {

Time to_time(const eprosima::fastrtps::rtps::Time_t& t) {
  return Time(static_cast<int64_t>(t.seconds()) * 1000000000 + t.nanosec());
}

/// Owns a TopicDataType-allocated sample.
class Sample {
 public:
  explicit Sample(fdds::TopicDataType* type) : type_(type), data_(type->createData()) {}
  ~Sample() { type_->deleteData(data_); }
  Sample(const Sample&) = delete;
  Sample& operator=(const Sample&) = delete;
  void* get() { return data_; }

 private:
  fdds::TopicDataType* type_;
  void* data_;
};

class WriterEvents final : public fdds::DataWriterListener {
 public:
  WriterEvents(EndpointEnv env, std::string topic) : env_(std::move(env)), topic_(std::move(topic)) {}
  void on_offered_incompatible_qos(fdds::DataWriter*, const fdds::OfferedIncompatibleQosStatus& s) override {
    const auto guard = env_.guard();
    if (!guard.owns_lock()) return;
    env_.logger.warn("publisher on ", topic_, ": a subscriber requests incompatible QoS (policy ",
                     policy_name(s.last_policy_id), "); it will not receive data");
    env_.count("dds.incompatible_qos", 1);
  }
  void on_offered_deadline_missed(fdds::DataWriter*, const fdds::OfferedDeadlineMissedStatus&) override {
    const auto guard = env_.guard();
    if (!guard.owns_lock()) return;
    env_.count("dds.deadline_missed_offered", 1);
  }

 private:
  EndpointEnv env_;
  std::string topic_;
};

class WriterImpl final : public Writer {
 public:
  WriterImpl(EndpointEnv env, const std::string& dds_topic, const std::string& topic,
             std::unique_ptr<fdds::TopicDataType> type, const Qos& qos)
      : env_(env), topic_name_(topic), events_(env, topic) {
    topic_ = env_.context.dds().acquire_topic(dds_topic, std::move(type));
    writer_ = env_.context.dds().publisher()->create_datawriter(topic_, to_writer_qos(qos), &events_,
                                                               fdds::StatusMask::all());
    if (writer_ == nullptr) {
      env_.context.dds().release_topic(topic_);
      throw DdsError("cannot create a writer on " + topic + " (" + qos.describe() + ")");
    }
  }
  ~WriterImpl() override {
    writer_->set_listener(nullptr);
    env_.context.dds().publisher()->delete_datawriter(writer_);
    env_.context.dds().release_topic(topic_);
  }
  bool write(const void* sample) override {
    if (writer_->write(const_cast<void*>(sample))) return true;
    if (const auto guard = env_.guard(); guard.owns_lock()) env_.count("dds.write_failed", 1);
    return false;
  }
  int matched_count() const override {
    fdds::PublicationMatchedStatus s;
    writer_->get_publication_matched_status(s);
    return s.current_count;
  }
  const std::string& topic() const override { return topic_name_; }
  fdds::DataWriter* raw() { return writer_; }

 private:
  EndpointEnv env_;
  std::string topic_name_;
  WriterEvents events_;
  fdds::Topic* topic_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
};

/// A reader whose samples are drained on the component's executor.
class ReaderImpl final : public Reader,
                         public fdds::DataReaderListener,
                         public std::enable_shared_from_this<ReaderImpl> {
 public:
  using RawCallback = std::function<void(void* sample, const fdds::SampleInfo& info)>;

  ReaderImpl(EndpointEnv env, std::string dds_topic, std::string topic, std::unique_ptr<fdds::TopicDataType> type,
             const Qos& qos, RawCallback callback, SubscriptionOptions options)
      : env_(env), topic_name_(std::move(topic)), qos_(qos), callback_(std::move(callback)), options_(std::move(options)) {
    topic_ = env_.context.dds().acquire_topic(dds_topic, std::move(type));
    dds_type_ = env_.context.participant()->find_type(topic_->get_type_name()).get();
  }
  /// Second phase: the listener may fire at once, and needs shared_from_this.
  void enable() {
    reader_ = env_.context.dds().subscriber()->create_datareader(topic_, to_reader_qos(qos_), this,
                                                                fdds::StatusMask::all());
    if (reader_ == nullptr) {
      env_.context.dds().release_topic(topic_);
      topic_ = nullptr;
      throw DdsError("cannot create a reader on " + topic_name_ + " (" + qos_.describe() + ")");
    }
  }
  ~ReaderImpl() override {
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      env_.context.dds().subscriber()->delete_datareader(reader_);
    }
    if (topic_ != nullptr) env_.context.dds().release_topic(topic_);
  }
  int matched_count() const override {
    fdds::SubscriptionMatchedStatus s;
    reader_->get_subscription_matched_status(s);
    return s.current_count;
  }
  fdds::DataReader* raw() { return reader_; }

  // -- listener thread -----------------------------------------------------------------------
  // Samples are taken here, on the DDS thread that delivered them (taking later from the
  // executor thread contends with the delivery path for the reader's lock: measured +70 us
  // per sample), and handed to the executor with the sample already decoded. Component code
  // still runs only on the executor. The hand-over queue keeps the reader's history depth:
  // with keep-last N, a component that falls behind loses the oldest samples, as DDS would.
  void on_data_available(fdds::DataReader* reader) override {
    const auto guard = env_.guard();
    if (!guard.owns_lock()) return;
    data_since_deadline_ = true;
    bool post = false;
    for (;;) {
      std::unique_ptr<Sample> sample = reuse_sample();
      fdds::SampleInfo info;
      if (reader->take_next_sample(sample->get(), &info) != ReturnCode_t::RETCODE_OK) {
        recycle(std::move(sample));
        break;
      }
      if (!info.valid_data) {
        recycle(std::move(sample));
        continue;
      }
      std::lock_guard<std::mutex> lock(pending_mutex_);
      if (qos_.depth > 0 && pending_.size() >= static_cast<size_t>(qos_.depth)) {
        pending_.pop_front();
        env_.count("dds.samples_dropped_slow_callback", 1);
      }
      pending_.push_back(Pending{std::move(sample), info});
      post = post || !drain_pending_;
      drain_pending_ = true;
    }
    if (!post) return;
    if (options_.inline_when_idle && env_.executor.run_if_idle([this] { drain(); })) return;
    env_.executor.post([weak = weak_from_this()] {
      if (auto self = weak.lock()) self->drain();
    });
  }
  void on_requested_incompatible_qos(fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& s) override {
    const auto guard = env_.guard();
    if (!guard.owns_lock()) return;
    env_.logger.warn("subscription on ", topic_name_, ": a publisher offers incompatible QoS (policy ",
                     policy_name(s.last_policy_id), "); no data will arrive from it");
    env_.count("dds.incompatible_qos", 1);
  }
  void on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& s) override {
    const auto guard = env_.guard();
    if (!guard.owns_lock()) return;
    env_.count("dds.deadline_missed", 1);
    // Once per silence: the first miss after data flowed again.
    if (s.total_count == 1 || data_since_deadline_.exchange(false)) {
      env_.logger.warn("subscription on ", topic_name_, ": publisher missed its deadline (policy DEADLINE, ",
                       qos_.deadline ? to_seconds(*qos_.deadline) * 1e3 : 0.0, " ms)");
    }
    if (!options_.on_deadline_missed) return;
    env_.executor.post([weak = weak_from_this()] {
      if (auto self = weak.lock()) self->options_.on_deadline_missed();
    });
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    const auto guard = env_.guard();
    if (!guard.owns_lock()) return;
    if (s.not_alive_count_change > 0) env_.count("dds.liveliness_lost", 1);
    if (!options_.on_liveliness_changed) return;
    const bool alive = s.alive_count > 0;
    env_.executor.post([weak = weak_from_this(), alive] {
      if (auto self = weak.lock()) self->options_.on_liveliness_changed(alive);
    });
  }
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) override {
    const auto guard = env_.guard();
    if (!guard.owns_lock()) return;
    env_.count("dds.samples_lost", s.total_count_change);
  }

 private:
  struct Pending {
    std::unique_ptr<Sample> sample;
    fdds::SampleInfo info;
  };

  void drain() {
    std::deque<Pending> batch;
    {
      std::lock_guard<std::mutex> lock(pending_mutex_);
      batch.swap(pending_);
      drain_pending_ = false;
    }
    for (auto& p : batch) {
      try {
        callback_(p.sample->get(), p.info);
      } catch (const std::exception& e) {
        // A throwing callback must not kill the executor or lose the following samples.
        env_.logger.error("callback on ", topic_name_, " threw: ", e.what());
        env_.count("callback_exceptions", 1);
      }
      recycle(std::move(p.sample));
    }
  }

  // Decoded samples are reused (as a raw DDS reader reuses its sample object): no allocation
  // per message once the pool is warm, and sequences keep their capacity.
  std::unique_ptr<Sample> reuse_sample() {
    {
      std::lock_guard<std::mutex> lock(pool_mutex_);
      if (!pool_.empty()) {
        auto s = std::move(pool_.back());
        pool_.pop_back();
        return s;
      }
    }
    return std::make_unique<Sample>(dds_type_);
  }
  void recycle(std::unique_ptr<Sample> sample) {
    std::lock_guard<std::mutex> lock(pool_mutex_);
    if (pool_.size() < kPoolLimit) pool_.push_back(std::move(sample));
  }
  static constexpr size_t kPoolLimit = 16;

  EndpointEnv env_;
  std::string topic_name_;
  Qos qos_;
  RawCallback callback_;
  SubscriptionOptions options_;
  fdds::Topic* topic_ = nullptr;
  fdds::TopicDataType* dds_type_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  std::mutex pending_mutex_;
  std::deque<Pending> pending_;
  std::mutex pool_mutex_;
  std::vector<std::unique_ptr<Sample>> pool_;
  bool drain_pending_ = false;   // guarded by pending_mutex_
  std::atomic<bool> data_since_deadline_{false};
};

// Services use ROS 2's pattern: request and reply topics, the reply carrying the request's
// sample identity as its related sample identity.
Qos service_qos() { return qos::reliable(100); }

class ServerImpl final : public ServiceServer {
 public:
  ServerImpl(EndpointEnv env, const std::string& service, std::unique_ptr<fdds::TopicDataType> request_type,
             std::unique_ptr<fdds::TopicDataType> response_type, Handler handler)
      : env_(env), handler_(std::move(handler)) {
    reply_ = std::make_unique<WriterImpl>(env, names::service_reply_topic(service), service, std::move(response_type),
                                          service_qos());
    reply_type_ = env_.context.participant()->find_type(reply_->raw()->get_topic()->get_type_name()).get();
    request_ = std::make_shared<ReaderImpl>(
        env, names::service_request_topic(service), service, std::move(request_type), service_qos(),
        [this](void* request, const fdds::SampleInfo& info) { serve(request, info); }, SubscriptionOptions{});
    request_->enable();
  }

 private:
  void serve(void* request, const fdds::SampleInfo& info) {
    Sample response(reply_type_);
    try {
      handler_(request, response.get());
    } catch (const std::exception& e) {
      env_.logger.error("service handler threw: ", e.what());
      env_.count("callback_exceptions", 1);
      return;
    }
    WriteParams params;
    params.related_sample_identity(info.sample_identity);
    if (!reply_->raw()->write(response.get(), params)) env_.count("dds.write_failed", 1);
  }

  EndpointEnv env_;
  Handler handler_;
  std::unique_ptr<WriterImpl> reply_;
  fdds::TopicDataType* reply_type_ = nullptr;
  std::shared_ptr<ReaderImpl> request_;
};

/// Client side: replies are matched on the listener thread so that call() can block from
/// any thread, a component callback included.
class ClientImpl final : public ServiceClient, public fdds::DataReaderListener {
 public:
  ClientImpl(EndpointEnv env, const std::string& service, std::unique_ptr<fdds::TopicDataType> request_type,
             std::unique_ptr<fdds::TopicDataType> response_type)
      : env_(env), service_(service) {
    request_ = std::make_unique<WriterImpl>(env, names::service_request_topic(service), service,
                                            std::move(request_type), service_qos());
    topic_ = env_.context.dds().acquire_topic(names::service_reply_topic(service), std::move(response_type));
    reply_type_ = env_.context.participant()->find_type(topic_->get_type_name()).get();
    reader_ = env_.context.dds().subscriber()->create_datareader(topic_, to_reader_qos(service_qos()), this,
                                                                fdds::StatusMask::all());
    if (reader_ == nullptr) {
      env_.context.dds().release_topic(topic_);
      throw DdsError("cannot create the reply reader of service " + service);
    }
  }
  ~ClientImpl() override {
    reader_->set_listener(nullptr);
    env_.context.dds().subscriber()->delete_datareader(reader_);
    env_.context.dds().release_topic(topic_);
  }

  bool call(const void* request, Duration timeout, const std::function<void(const void*)>& on_reply) override {
    WriteParams params;
    std::unique_lock<std::mutex> lock(mutex_);
    if (!request_->raw()->write(const_cast<void*>(request), params)) {
      if (const auto guard = env_.guard(); guard.owns_lock()) env_.count("dds.write_failed", 1);
      return false;
    }
    const uint64_t id = params.sample_identity().sequence_number().to64long();
    pending_[id] = nullptr;
    const bool got = cv_.wait_for(lock, timeout, [&] { return pending_[id] != nullptr; });
    std::shared_ptr<Sample> reply = pending_[id];
    pending_.erase(id);
    lock.unlock();
    if (!got) {
      if (const auto guard = env_.guard(); guard.owns_lock()) env_.count("service_timeouts", 1);
      return false;
    }
    on_reply(reply->get());
    return true;
  }

  bool wait_for_service(Duration timeout) override {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!service_ready()) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(5ms);
    }
    return true;
  }

  bool service_ready() const override {
    fdds::SubscriptionMatchedStatus s;
    reader_->get_subscription_matched_status(s);
    return request_->matched_count() > 0 && s.current_count > 0;
  }

  void on_data_available(fdds::DataReader* reader) override {
    for (;;) {
      auto sample = std::make_shared<Sample>(reply_type_);
      fdds::SampleInfo info;
      if (reader->take_next_sample(sample->get(), &info) != ReturnCode_t::RETCODE_OK) break;
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      // Another client's reply, or one whose call timed out, is dropped.
      if (info.related_sample_identity.writer_guid() != request_->raw()->guid()) continue;
      auto it = pending_.find(info.related_sample_identity.sequence_number().to64long());
      if (it == pending_.end()) continue;
      it->second = sample;
      cv_.notify_all();
    }
  }

 private:
  EndpointEnv env_;
  std::string service_;
  std::unique_ptr<WriterImpl> request_;
  fdds::Topic* topic_ = nullptr;
  fdds::TopicDataType* reply_type_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<uint64_t, std::shared_ptr<Sample>> pending_;   // by request sequence number
};

}  // namespace

std::shared_ptr<Writer> Writer::create(EndpointEnv env, const std::string& topic,
                                       std::unique_ptr<fdds::TopicDataType> type, const Qos& qos) {
  return std::make_shared<WriterImpl>(env, names::topic_to_dds(topic), topic, std::move(type), qos);
}

std::shared_ptr<Reader> Reader::create(EndpointEnv env, const std::string& topic,
                                       std::unique_ptr<fdds::TopicDataType> type, const Qos& qos, Callback callback,
                                       SubscriptionOptions options) {
  auto reader = std::make_shared<ReaderImpl>(
      env, names::topic_to_dds(topic), topic, std::move(type), qos,
      [cb = std::move(callback)](void* sample, const fdds::SampleInfo& info) {
        cb(sample, MessageInfo{to_time(info.source_timestamp), to_time(info.reception_timestamp)});
      },
      std::move(options));
  reader->enable();
  return reader;
}

std::shared_ptr<ServiceServer> ServiceServer::create(EndpointEnv env, const std::string& service,
                                                     std::unique_ptr<fdds::TopicDataType> request_type,
                                                     std::unique_ptr<fdds::TopicDataType> response_type,
                                                     Handler handler) {
  return std::make_shared<ServerImpl>(env, service, std::move(request_type), std::move(response_type),
                                      std::move(handler));
}

std::shared_ptr<ServiceClient> ServiceClient::create(EndpointEnv env, const std::string& service,
                                                     std::unique_ptr<fdds::TopicDataType> request_type,
                                                     std::unique_ptr<fdds::TopicDataType> response_type) {
  return std::make_shared<ClientImpl>(env, service, std::move(request_type), std::move(response_type));
}

}  // namespace harc::detail
