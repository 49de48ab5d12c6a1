// Service servers and clients on ROS 2's request/reply topics, built from the runtime's
// writer and reader (endpoints_internal.hpp). Servers answer both ROS 2 forms of a request
// (service_message.hpp): rmw_fastrtps's, by related sample identity, and rmw_cyclonedds's,
// by the header in the payload. Clients send the Fast DDS form.

#include "endpoints_internal.hpp"
#include "service_message.hpp"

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

std::unique_ptr<fdds::TopicDataType> wire_form(std::unique_ptr<fdds::TopicDataType> type) {
  return std::make_unique<ServiceMessageType>(std::move(type));
}

// The ServiceMessageType registered under `type_name` (this process registers service
// types only through wire_form()).
ServiceMessageType& wire_type_of(EndpointEnv& env, const std::string& type_name) {
  auto* type =
      dynamic_cast<ServiceMessageType*>(env.context.participant()->find_type(type_name).get());
  if (type == nullptr)
    throw DdsError("type " + type_name +
                   " is used by a topic of this process, not only by services");
  return *type;
}

class ServerImpl final : public ServiceServer {
 public:
  ServerImpl(EndpointEnv env, const std::string& service,
             std::unique_ptr<fdds::TopicDataType> request_type,
             std::unique_ptr<fdds::TopicDataType> response_type, Handler handler)
      : env_(env), handler_(std::move(handler)) {
    const std::string request_type_name = request_type->getName();
    reply_ = std::make_unique<WriterImpl>(env, names::service_reply_topic(service), service,
                                          wire_form(std::move(response_type)), service_qos());
    reply_type_ = &wire_type_of(env_, reply_->raw()->get_topic()->get_type_name());
    request_ = std::make_shared<ReaderImpl>(
        env, names::service_request_topic(service), service, wire_form(std::move(request_type)),
        service_qos(),
        [this](void* request, const fdds::SampleInfo& info) {
          serve(*static_cast<ServiceMessage*>(request), info);
        },
        SubscriptionOptions{});
    request_type_ = &wire_type_of(env_, request_type_name);
    request_->enable();
  }

 private:
  void serve(const ServiceMessage& received, const fdds::SampleInfo& info) {
    const bool cyclone = uses_cyclone_header(info.sample_identity.writer_guid());
    CycloneRequestHeader header;
    Sample request(&request_type_->inner());
    if (!request_type_->decode(received, cyclone, request.get(), &header)) {
      env_.count("service_malformed_requests", 1);
      return;
    }
    Sample response(&reply_type_->inner());
    try {
      handler_(request.get(), response.get());
    } catch (const std::exception& e) {
      env_.logger.error("service handler threw: ", e.what());
      env_.count("callback_exceptions", 1);
      return;
    }
    ServiceMessage reply;
    reply.body = response.get();
    WriteParams params;
    if (cyclone) {
      reply.header = header;
    } else {
      params.related_sample_identity(info.sample_identity);
    }
    if (!reply_->raw()->write(&reply, params)) env_.count("dds.write_failed", 1);
  }

  EndpointEnv env_;
  Handler handler_;
  std::unique_ptr<WriterImpl> reply_;
  ServiceMessageType* reply_type_ = nullptr;
  ServiceMessageType* request_type_ = nullptr;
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
                                            wire_form(std::move(request_type)), service_qos());
    topic_ = env_.context.dds().acquire_topic(names::service_reply_topic(service),
                                              wire_form(std::move(response_type)));
    reply_type_ = &wire_type_of(env_, topic_->get_type_name());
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
    ServiceMessage message;
    message.body = const_cast<void*>(request);
    std::unique_lock<std::mutex> lock(mutex_);
    if (!request_->raw()->write(&message, params)) {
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
    ServiceMessage received;
    for (;;) {
      fdds::SampleInfo info;
      if (reader->take_next_sample(&received, &info) != ReturnCode_t::RETCODE_OK) break;
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      // Another client's reply, or one whose call timed out, is dropped.
      if (info.related_sample_identity.writer_guid() != request_->raw()->guid()) continue;
      auto it = pending_.find(info.related_sample_identity.sequence_number().to64long());
      if (it == pending_.end()) continue;
      auto sample = std::make_shared<Sample>(&reply_type_->inner());
      if (!reply_type_->decode(received, false, sample->get(), nullptr)) continue;
      it->second = sample;
      cv_.notify_all();
    }
  }

 private:
  EndpointEnv env_;
  std::string service_;
  std::unique_ptr<WriterImpl> request_;
  fdds::Topic* topic_ = nullptr;
  ServiceMessageType* reply_type_ = nullptr;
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
