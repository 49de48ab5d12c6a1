#include "harc/introspection/service_call.hpp"

#include <harc/base/error.hpp>
#include <harc/msg/type_registry.hpp>
#include <harc/runtime/detail/endpoints.hpp>
#include <harc/runtime/names.hpp>

#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstring>
#include <functional>

namespace harc::introspection {
namespace {

const msg::TypeEntry& entry_of(const std::string& wire) {
  const auto* e = msg::TypeRegistry::instance().find(wire);
  if (!e) throw InvalidArgument("'" + wire + "' is not a harc type");
  return *e;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

ServiceWireTypes service_wire_types(const std::string& type) {
  std::string wire = type.find("::") == std::string::npos ? names::type_from_ros(type) : type;
  if (wire.find("::srv::") == std::string::npos || !ends_with(wire, "_")) return {};
  wire.pop_back();  // "pkg::srv::dds_::Name"
  return {wire + "_Request_", wire + "_Response_"};
}

std::string service_type_of_request(const std::string& request_wire) {
  if (!ends_with(request_wire, "_Request_") || request_wire.find("::srv::") == std::string::npos)
    return "";
  const std::string display = names::type_to_ros(request_wire);  // "pkg/srv/Name_Request"
  return display.substr(0, display.size() - std::string("_Request").size());
}

CdrServiceCall::CdrServiceCall(const std::string& request_wire, const std::string& response_wire)
    : request_wire_(request_wire),
      response_wire_(response_wire),
      request_codec_(entry_of(request_wire).make_type()),
      response_codec_(entry_of(response_wire).make_type()) {}

CdrServiceCall::~CdrServiceCall() = default;

std::unique_ptr<eprosima::fastdds::dds::TopicDataType> CdrServiceCall::make_request_type() const {
  return entry_of(request_wire_).make_type();
}
std::unique_ptr<eprosima::fastdds::dds::TopicDataType> CdrServiceCall::make_response_type() const {
  return entry_of(response_wire_).make_type();
}

std::optional<std::vector<uint8_t>> CdrServiceCall::call(detail::ServiceClient& client,
                                                         const std::vector<uint8_t>& request,
                                                         Duration timeout, std::string* why) const {
  auto& rq = *request_codec_;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(request.size()));
  if (!request.empty()) std::memcpy(payload.data, request.data(), request.size());
  payload.length = static_cast<uint32_t>(request.size());
  std::unique_ptr<void, std::function<void(void*)>> sample(rq.createData(),
                                                           [&rq](void* p) { rq.deleteData(p); });
  if (request.size() < 4 || !rq.deserialize(&payload, sample.get())) {
    *why = "the request does not decode as " + names::type_to_ros(request_wire_);
    return std::nullopt;
  }
  if (!client.wait_for_service(timeout)) {
    *why = "no server answers";
    return std::nullopt;
  }
  std::vector<uint8_t> reply;
  auto& rs = *response_codec_;
  bool serialized = false;
  const auto on_reply = [&](const void* r) {
    void* s = const_cast<void*>(r);
    eprosima::fastrtps::rtps::SerializedPayload_t out(rs.getSerializedSizeProvider(s)());
    serialized = rs.serialize(s, &out);
    if (serialized) reply.assign(out.data, out.data + out.length);
  };
  // As `harc param`: the server's reply writer may match a moment after the request writer,
  // so a first request can go unanswered.
  bool answered = false;
  for (int attempt = 0; attempt < 3 && !answered; ++attempt)
    answered = client.call(sample.get(), timeout / 3, on_reply);
  if (!answered) {
    *why = "no reply within " + std::to_string(to_seconds(timeout)) + " s";
    return std::nullopt;
  }
  if (!serialized) {
    *why = "the reply does not serialize as " + names::type_to_ros(response_wire_);
    return std::nullopt;
  }
  return reply;
}

}  // namespace harc::introspection
