#pragma once
// The runtime's DDS writer and reader (internal to the runtime), shared by the topic
// endpoints (endpoints.cpp) and the service endpoints built from them
// (service_endpoints.cpp). Listener threads run no component code: they post a drain of the
// reader to the component's executor (at most one pending at a time), unless the
// subscription opted into inline_when_idle and the executor is idle.

#include <harc/base/check.hpp>
#include <harc/runtime/context.hpp>
#include <harc/runtime/detail/dds_node.hpp>
#include <harc/runtime/detail/endpoints.hpp>
#include <harc/runtime/executor.hpp>
#include <harc/runtime/logger.hpp>
#include <harc/runtime/qos_fastdds.hpp>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace harc::detail {

namespace fdds = eprosima::fastdds::dds;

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
  WriterEvents(EndpointEnv env, std::string topic)
      : env_(std::move(env)), topic_(std::move(topic)) {}
  void on_offered_incompatible_qos(fdds::DataWriter*,
                                   const fdds::OfferedIncompatibleQosStatus& s) override {
    const auto guard = env_.guard();
    if (!guard.owns_lock()) return;
    env_.logger.warn("publisher on ", topic_, ": a subscriber requests incompatible QoS (policy ",
                     policy_name(s.last_policy_id), "); it will not receive data");
    env_.count("dds.incompatible_qos", 1);
  }
  void on_offered_deadline_missed(fdds::DataWriter*,
                                  const fdds::OfferedDeadlineMissedStatus&) override {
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
    writer_ = env_.context.dds().publisher()->create_datawriter(topic_, to_writer_qos(qos),
                                                                &events_, fdds::StatusMask::all());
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

  ReaderImpl(EndpointEnv env, std::string dds_topic, std::string topic,
             std::unique_ptr<fdds::TopicDataType> type, const Qos& qos, RawCallback callback,
             SubscriptionOptions options)
      : env_(env),
        topic_name_(std::move(topic)),
        qos_(qos),
        callback_(std::move(callback)),
        options_(std::move(options)) {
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
  // still runs only on the executor. The hand-over queue holds the reader's history depth;
  // when it is full the rest stays in the DDS reader's history (keep-last N there, exactly as
  // for a raw reader whose listener is slow) and drain() takes it once it has made room: the
  // hand-over itself never drops a sample that DDS delivered.
  void on_data_available(fdds::DataReader* reader) override {
    const auto guard = env_.guard();
    if (!guard.owns_lock()) return;
    data_since_deadline_ = true;
    const bool post = take_available(reader);
    if (!post) return;
    if (options_.inline_when_idle && env_.executor.run_if_idle([this] { drain(); })) return;
    env_.executor.post([weak = weak_from_this()] {
      if (auto self = weak.lock()) self->drain();
    });
  }
  void on_requested_incompatible_qos(fdds::DataReader*,
                                     const fdds::RequestedIncompatibleQosStatus& s) override {
    const auto guard = env_.guard();
    if (!guard.owns_lock()) return;
    env_.logger.warn("subscription on ", topic_name_,
                     ": a publisher offers incompatible QoS (policy ",
                     policy_name(s.last_policy_id), "); no data will arrive from it");
    env_.count("dds.incompatible_qos", 1);
  }
  void on_requested_deadline_missed(fdds::DataReader*,
                                    const fdds::RequestedDeadlineMissedStatus& s) override {
    const auto guard = env_.guard();
    if (!guard.owns_lock()) return;
    env_.count("dds.deadline_missed", 1);
    // Once per silence: the first miss after data flowed again.
    if (s.total_count == 1 || data_since_deadline_.exchange(false)) {
      env_.logger.warn("subscription on ", topic_name_,
                       ": publisher missed its deadline (policy DEADLINE, ",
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

  /// Moves samples from the reader's history into the hand-over queue until the history is
  /// empty or the queue holds `depth`; returns whether the executor must be told (the queue
  /// had no drain pending). Called by the DDS thread and, for a backlog, by drain(). One
  /// taker at a time keeps the order; the other never waits for it (the DDS thread holds the
  /// reader's lock while it runs the listener, and a take in drain() waits for that lock):
  /// it leaves `retake_`, and the holder takes again after letting go.
  bool take_available(fdds::DataReader* reader) {
    bool post = false;
    for (;;) {
      std::unique_lock<std::mutex> take_lock(take_mutex_, std::try_to_lock);
      if (!take_lock.owns_lock()) {
        retake_ = true;
        return post;
      }
      post = take_while_room(reader) || post;
      take_lock.unlock();
      if (!retake_.exchange(false)) return post;
    }
  }
  bool take_while_room(fdds::DataReader* reader) {
    bool post = false;
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(pending_mutex_);
        if (qos_.depth > 0 && pending_.size() >= static_cast<size_t>(qos_.depth)) {
          if (!backlog_) env_.count("dds.handover_backlog", 1);
          backlog_ = true;
          return post;
        }
      }
      std::unique_ptr<Sample> sample = reuse_sample();
      fdds::SampleInfo info;
      if (reader->take_next_sample(sample->get(), &info) != ReturnCode_t::RETCODE_OK) {
        recycle(std::move(sample));
        return post;
      }
      if (!info.valid_data) {
        recycle(std::move(sample));
        continue;
      }
      std::lock_guard<std::mutex> lock(pending_mutex_);
      pending_.push_back(Pending{std::move(sample), info});
      post = post || !drain_pending_;
      drain_pending_ = true;
    }
  }

  void drain() {
    for (;;) {
      std::deque<Pending> batch;
      bool backlog = false;
      {
        std::lock_guard<std::mutex> lock(pending_mutex_);
        batch.swap(pending_);
        drain_pending_ = false;
        backlog = std::exchange(backlog_, false);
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
      // Samples left in the DDS history while the queue was full raise no new
      // on_data_available: take them here, then run them.
      if (!backlog || !take_available(reader_)) return;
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
  std::mutex take_mutex_;
  std::atomic<bool> retake_{false};
  std::mutex pending_mutex_;
  std::deque<Pending> pending_;
  std::mutex pool_mutex_;
  std::vector<std::unique_ptr<Sample>> pool_;
  bool drain_pending_ = false;  // guarded by pending_mutex_
  bool backlog_ = false;        // guarded by pending_mutex_: samples left in the DDS history
  std::atomic<bool> data_since_deadline_{false};
};

}  // namespace harc::detail
