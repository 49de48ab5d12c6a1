#pragma once
// The Foxglove WebSocket protocol, foxglove.websocket.v1 (the protocol of ROS 2's
// foxglove_bridge; message shapes as @foxglove/ws-protocol 0.8 defines them): JSON text
// messages and little-endian binary frames, encoded and decoded as plain values. No sockets,
// no DDS.
//
// Server → client, text: serverInfo, status, advertise, unadvertise, advertiseServices,
// unadvertiseServices, parameterValues, serviceCallFailure. Binary (first byte the opcode):
//   1 messageData         u32 subscription id, u64 receive time (ns), payload
//   2 time                u64 time (ns)
//   3 serviceCallResponse u32 service id, u32 call id, u32 encoding length, encoding, payload
// Client → server, text: subscribe, unsubscribe, advertise (client channels), unadvertise,
// getParameters, setParameters (anything else is Unsupported). Binary:
//   1 client message data u32 client channel id, payload
//   2 service call request u32 service id, u32 call id, u32 encoding length, encoding, payload
//
// Every decoder is bounded: a frame is at most what the WebSocket layer accepted, lists hold
// at most kMaxListEntries entries, and anything malformed throws FormatError naming the field.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace harc::foxglove {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";
/// Most entries one client message may list (subscriptions, channels, parameter names).
inline constexpr std::size_t kMaxListEntries = 4096;

enum class StatusLevel : int { kInfo = 0, kWarning = 1, kError = 2 };

/// A server channel: one topic with one type.
struct Channel {
  uint32_t id = 0;
  std::string topic;            ///< ROS name, "/chatter"
  std::string encoding;         ///< message encoding, "cdr"
  std::string schema_name;      ///< "std_msgs/msg/String"
  std::string schema;           ///< schema text
  std::string schema_encoding;  ///< e.g. "ros2idl"
};

/// A request or response definition of a service.
struct ServiceMessageDefinition {
  std::string encoding;  ///< "cdr"
  std::string schema_name;
  std::string schema_encoding;
  std::string schema;
};

struct ServiceDescription {
  uint32_t id = 0;
  std::string name;  ///< "/can_bridge/enable"
  std::string type;  ///< "std_srvs/srv/Trigger"
  ServiceMessageDefinition request;
  ServiceMessageDefinition response;
};

/// A parameter as the protocol carries it: a name and a JSON value (number, bool, string,
/// array of them).
struct Parameter {
  std::string name;
  nlohmann::json value;
};

// ---- server → client ----------------------------------------------------------------------

std::string server_info(const std::string& name, const std::vector<std::string>& capabilities,
                        const std::vector<std::string>& supported_encodings,
                        const std::string& session_id);
std::string status(StatusLevel level, const std::string& message);
std::string advertise(const std::vector<Channel>& channels);
std::string unadvertise(const std::vector<uint32_t>& channel_ids);
std::string advertise_services(const std::vector<ServiceDescription>& services);
std::string unadvertise_services(const std::vector<uint32_t>& service_ids);
/// `id` echoes the request's id when it had one.
std::string parameter_values(const std::vector<Parameter>& parameters,
                             const std::optional<std::string>& id);
std::string service_call_failure(uint32_t service_id, uint32_t call_id, const std::string& message);

enum class BinaryOpcode : uint8_t { kMessageData = 1, kTime = 2, kServiceCallResponse = 3 };

/// messageData: `payload` is the serialized message (for CDR with its encapsulation header).
std::string message_data(uint32_t subscription_id, uint64_t receive_time_ns,
                         std::string_view payload);
std::string time_frame(uint64_t time_ns);
std::string service_call_response(uint32_t service_id, uint32_t call_id,
                                  const std::string& encoding, std::string_view payload);

// ---- client → server ----------------------------------------------------------------------

struct Subscribe {
  struct Entry {
    uint32_t subscription_id;
    uint32_t channel_id;
  };
  std::vector<Entry> subscriptions;
};
struct Unsubscribe {
  std::vector<uint32_t> subscription_ids;
};
struct ClientChannel {
  uint32_t id = 0;
  std::string topic;
  std::string encoding;
  std::string schema_name;
};
struct ClientAdvertise {
  std::vector<ClientChannel> channels;
};
struct ClientUnadvertise {
  std::vector<uint32_t> channel_ids;
};
struct GetParameters {
  std::vector<std::string> names;  ///< empty: every parameter
  std::optional<std::string> id;
};
struct SetParameters {
  std::vector<Parameter> parameters;
  std::optional<std::string> id;
};
/// A well-formed text message this server does not implement (e.g. fetchAsset).
struct Unsupported {
  std::string op;
};
struct ClientMessageData {
  uint32_t channel_id = 0;
  std::string payload;
};
struct ServiceCallRequest {
  uint32_t service_id = 0;
  uint32_t call_id = 0;
  std::string encoding;
  std::string payload;
};

using ClientMessage =
    std::variant<Subscribe, Unsubscribe, ClientAdvertise, ClientUnadvertise, GetParameters,
                 SetParameters, Unsupported, ClientMessageData, ServiceCallRequest>;

/// Decodes a client text message. @throws FormatError (not JSON, no "op", a missing or
/// ill-typed field, a list longer than kMaxListEntries).
ClientMessage parse_text(std::string_view text);
/// Decodes a client binary frame. @throws FormatError (unknown opcode, short frame, an
/// encoding length past the end).
ClientMessage parse_binary(std::string_view frame);

}  // namespace harc::foxglove
