#pragma once
// Calls a harc service whose types are known only at run time, with the request and the reply
// as CDR (encapsulation included): what `harc service call` and foxglove_bridge's callService
// share. The request is decoded with the type's generated TopicDataType (msg::TypeRegistry), so
// only a well-formed request of the service's own type is ever sent; the client comes from
// Component::create_generic_client with the same types.
#include <harc/base/time.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace eprosima::fastdds::dds {
class TopicDataType;
}
namespace harc::detail {
class ServiceClient;
}

namespace harc::introspection {

/// "pkg::srv::dds_::Name_Request_" and "..._Response_" of a service type "pkg/srv/Name" or
/// its wire form "pkg::srv::dds_::Name_"; empty strings when `type` is not a service type.
struct ServiceWireTypes {
  std::string request;
  std::string response;
};
ServiceWireTypes service_wire_types(const std::string& type);
/// "pkg::srv::dds_::Name_Request_" → "pkg/srv/Name" ("" when not a service request type).
std::string service_type_of_request(const std::string& request_wire);

class CdrServiceCall {
 public:
  /// @throws InvalidArgument when either wire type is not one of harc's (TypeRegistry).
  CdrServiceCall(const std::string& request_wire, const std::string& response_wire);
  ~CdrServiceCall();
  CdrServiceCall(const CdrServiceCall&) = delete;
  CdrServiceCall& operator=(const CdrServiceCall&) = delete;

  /// The TopicDataTypes for Component::create_generic_client (fresh instances each call).
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> make_request_type() const;
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> make_response_type() const;

  /// Sends `request` (CDR) through `client` and waits up to `timeout` for the reply (CDR).
  /// As `harc param` does, a request unanswered after timeout / 3 is sent again (at most three
  /// times: a server's reply writer can match a moment after its request reader), so a server
  /// that answers later than that may run one request more than once.
  /// @return nullopt with `why` set when the request does not decode as the request type, no
  /// server is matched, or no reply came in time.
  std::optional<std::vector<uint8_t>> call(detail::ServiceClient& client,
                                           const std::vector<uint8_t>& request, Duration timeout,
                                           std::string* why) const;

 private:
  std::string request_wire_, response_wire_;
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> request_codec_, response_codec_;
};

}  // namespace harc::introspection
