// Service servers and clients on ROS 2's request/reply topics, built from the runtime's
// writer and reader (endpoints_internal.hpp).

#include "endpoints_internal.hpp"

#include <harc/runtime/names.hpp>

#include <fastdds/rtps/common/WriteParams.h>

#include <condition_variable>
#include <map>
#include <thread>

namespace harc::detail {

using eprosima::fastrtps::rtps::SampleIdentity;
using eprosima::fastrtps::rtps::WriteParams;

namespace {

// Services use ROS 2's pattern: request and reply topics, the reply carrying the request's
// sample identity as its related sample identity.
Qos service_qos() { return qos::reliable(100); }

class ServerImpl final : public ServiceServer {
 public:
  ServerImpl(EndpointEnv env, const std::string& service,
             std::unique_ptr<fdds::TopicDataType> request_type,
             std::unique_ptr<fdds::TopicDataType> response_type, Handler handler)
      : env_(env), handler_(std::move(handler)) {
    reply_ = std::make_unique<WriterImpl>(env, names::service_reply_topic(service), service,
                                          std::move(response_type), service_qos());
    reply_type_ =
        env_.context.participant()->find_type(reply_->raw()->get_topic()->get_type_name()).get();
    request_ = std::make_shared<ReaderImpl>(
        env, names::service_request_topic(service), service, std::move(request_type), service_qos(),
        [this](void* request, const fdds::SampleInfo& info) { serve(request, info); },
        SubscriptionOptions{});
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
  ClientImpl(EndpointEnv env, const std::string& service,
             std::unique_ptr<fdds::TopicDataType> request_type,
             std::unique_ptr<fdds::TopicDataType> response_type)
      : env_(env), service_(service) {
    request_ = std::make_unique<WriterImpl>(env, names::service_request_topic(service), service,
                                            std::move(request_type), service_qos());
    topic_ = env_.context.dds().acquire_topic(names::service_reply_topic(service),
                                              std::move(response_type));
    reply_type_ = env_.context.participant()->find_type(topic_->get_type_name()).get();
    reader_ = env_.context.dds().subscriber()->create_datareader(
        topic_, to_reader_qos(service_qos()), this, fdds::StatusMask::all());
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

  bool call(const void* request, Duration timeout,
            const std::function<void(const void*)>& on_reply) override {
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
  std::map<uint64_t, std::shared_ptr<Sample>> pending_;  // by request sequence number
};

}  // namespace

std::shared_ptr<ServiceServer> ServiceServer::create(
    EndpointEnv env, const std::string& service, std::unique_ptr<fdds::TopicDataType> request_type,
    std::unique_ptr<fdds::TopicDataType> response_type, Handler handler) {
  return std::make_shared<ServerImpl>(env, service, std::move(request_type),
                                      std::move(response_type), std::move(handler));
}

std::shared_ptr<ServiceClient> ServiceClient::create(
    EndpointEnv env, const std::string& service, std::unique_ptr<fdds::TopicDataType> request_type,
    std::unique_ptr<fdds::TopicDataType> response_type) {
  return std::make_shared<ClientImpl>(env, service, std::move(request_type),
                                      std::move(response_type));
}

}  // namespace harc::detail
