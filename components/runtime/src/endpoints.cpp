// DDS endpoints behind the typed handles: the factories of writers and readers (their
// classes are in endpoints_internal.hpp, shared with the services of service_endpoints.cpp).

#include "endpoints_internal.hpp"

#include <harc/runtime/dds_time.hpp>
#include <harc/runtime/names.hpp>

namespace harc::detail {

namespace fdds = eprosima::fastdds::dds;

namespace {}  // namespace

std::shared_ptr<Writer> Writer::create(EndpointEnv env, const std::string& topic,
                                       std::unique_ptr<fdds::TopicDataType> type, const Qos& qos) {
  return std::make_shared<WriterImpl>(env, names::topic_to_dds(topic), topic, std::move(type), qos);
}

std::shared_ptr<Reader> Reader::create(EndpointEnv env, const std::string& topic,
                                       std::unique_ptr<fdds::TopicDataType> type, const Qos& qos,
                                       Callback callback, SubscriptionOptions options) {
  auto reader = std::make_shared<ReaderImpl>(
      env, names::topic_to_dds(topic), topic, std::move(type), qos,
      [cb = std::move(callback)](void* sample, const fdds::SampleInfo& info) {
        cb(sample,
           MessageInfo{from_dds(info.source_timestamp), from_dds(info.reception_timestamp)});
      },
      std::move(options));
  reader->enable();
  return reader;
}

}  // namespace harc::detail
