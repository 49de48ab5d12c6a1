#include "harc/foxglove_bridge/protocol.hpp"

#include <harc/base/error.hpp>

#include <cstring>

namespace harc::foxglove {
namespace {

using nlohmann::json;

// ---- little-endian framing ----------------------------------------------------------------

void put_u32(std::string& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_u64(std::string& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  uint32_t u32(const char* field) {
    need(4, field);
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i)
      v |= static_cast<uint32_t>(static_cast<uint8_t>(bytes_[pos_ + i])) << (8 * i);
    pos_ += 4;
    return v;
  }
  std::string take(std::size_t n, const char* field) {
    need(n, field);
    std::string s(bytes_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  std::string rest() {
    std::string s(bytes_.substr(pos_));
    pos_ = bytes_.size();
    return s;
  }

 private:
  void need(std::size_t n, const char* field) const {
    if (bytes_.size() - pos_ < n) {
      throw FormatError(std::string("foxglove binary frame too short for ") + field + " (" +
                        std::to_string(bytes_.size()) + " bytes)");
    }
  }
  std::string_view bytes_;
  std::size_t pos_ = 1;  // after the opcode
};

// ---- JSON field access with errors that name the field -----------------------------------

const json& field(const json& j, const char* name, const char* op) {
  const auto it = j.find(name);
  if (it == j.end())
    throw FormatError(std::string("foxglove '") + op + "': missing field '" + name + "'");
  return *it;
}

uint32_t as_u32(const json& j, const char* name, const char* op) {
  if (!j.is_number_unsigned() && !(j.is_number_integer() && j.get<int64_t>() >= 0)) {
    throw FormatError(std::string("foxglove '") + op + "': '" + name +
                      "' must be an unsigned integer, got " + j.dump());
  }
  const uint64_t v = j.get<uint64_t>();
  if (v > UINT32_MAX)
    throw FormatError(std::string("foxglove '") + op + "': '" + name + "' out of range");
  return static_cast<uint32_t>(v);
}

std::string as_string(const json& j, const char* name, const char* op) {
  if (!j.is_string())
    throw FormatError(std::string("foxglove '") + op + "': '" + name + "' must be a string");
  return j.get<std::string>();
}

const json& as_list(const json& j, const char* name, const char* op) {
  const json& list = field(j, name, op);
  if (!list.is_array())
    throw FormatError(std::string("foxglove '") + op + "': '" + name + "' must be an array");
  if (list.size() > kMaxListEntries) {
    throw FormatError(std::string("foxglove '") + op + "': '" + name + "' lists " +
                      std::to_string(list.size()) + " entries (at most " +
                      std::to_string(kMaxListEntries) + ")");
  }
  return list;
}

std::vector<uint32_t> u32_list(const json& j, const char* name, const char* op) {
  std::vector<uint32_t> out;
  for (const auto& v : as_list(j, name, op)) out.push_back(as_u32(v, name, op));
  return out;
}

std::optional<std::string> optional_id(const json& j, const char* op) {
  const auto it = j.find("id");
  if (it == j.end() || it->is_null()) return std::nullopt;
  return as_string(*it, "id", op);
}

json definition(const ServiceMessageDefinition& d) {
  return {{"encoding", d.encoding},
          {"schemaName", d.schema_name},
          {"schemaEncoding", d.schema_encoding},
          {"schema", d.schema}};
}

}  // namespace

// ---- server → client ----------------------------------------------------------------------

std::string server_info(const std::string& name, const std::vector<std::string>& capabilities,
                        const std::vector<std::string>& supported_encodings,
                        const std::string& session_id) {
  return json{{"op", "serverInfo"},           {"name", name},
              {"capabilities", capabilities}, {"supportedEncodings", supported_encodings},
              {"metadata", json::object()},   {"sessionId", session_id}}
      .dump();
}

std::string status(StatusLevel level, const std::string& message) {
  // Replace, not throw, on invalid UTF-8: a message may quote what a peer sent.
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

std::string advertise(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const auto& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump(-1, ' ', false,
                                                            json::error_handler_t::replace);
}

std::string unadvertise(const std::vector<uint32_t>& channel_ids) {
  return json{{"op", "unadvertise"}, {"channelIds", channel_ids}}.dump();
}

std::string advertise_services(const std::vector<ServiceDescription>& services) {
  json list = json::array();
  for (const auto& s : services) {
    // request/response as ws-protocol 0.8 defines them, and the older requestSchema /
    // responseSchema that earlier Foxglove releases read.
    list.push_back({{"id", s.id},
                    {"name", s.name},
                    {"type", s.type},
                    {"request", definition(s.request)},
                    {"response", definition(s.response)},
                    {"requestSchema", s.request.schema},
                    {"responseSchema", s.response.schema}});
  }
  return json{{"op", "advertiseServices"}, {"services", list}}.dump(-1, ' ', false,
                                                                    json::error_handler_t::replace);
}

std::string unadvertise_services(const std::vector<uint32_t>& service_ids) {
  return json{{"op", "unadvertiseServices"}, {"serviceIds", service_ids}}.dump();
}

std::string parameter_values(const std::vector<Parameter>& parameters,
                             const std::optional<std::string>& id) {
  json list = json::array();
  for (const auto& p : parameters) {
    json entry{{"name", p.name}, {"value", p.value}};
    // A whole-number double would read back as an integer: say what it is.
    if (p.value.is_number_float()) entry["type"] = "float64";
    if (p.value.is_array() && !p.value.empty() && p.value.front().is_number_float())
      entry["type"] = "float64_array";
    list.push_back(std::move(entry));
  }
  json out{{"op", "parameterValues"}, {"parameters", list}};
  if (id) out["id"] = *id;
  return out.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string service_call_failure(uint32_t service_id, uint32_t call_id,
                                 const std::string& message) {
  return json{{"op", "serviceCallFailure"},
              {"serviceId", service_id},
              {"callId", call_id},
              {"message", message}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string message_data(uint32_t subscription_id, uint64_t receive_time_ns,
                         std::string_view payload) {
  std::string out;
  out.reserve(13 + payload.size());
  out.push_back(static_cast<char>(BinaryOpcode::kMessageData));
  put_u32(out, subscription_id);
  put_u64(out, receive_time_ns);
  out.append(payload);
  return out;
}

std::string time_frame(uint64_t time_ns) {
  std::string out;
  out.push_back(static_cast<char>(BinaryOpcode::kTime));
  put_u64(out, time_ns);
  return out;
}

std::string service_call_response(uint32_t service_id, uint32_t call_id,
                                  const std::string& encoding, std::string_view payload) {
  std::string out;
  out.reserve(13 + encoding.size() + payload.size());
  out.push_back(static_cast<char>(BinaryOpcode::kServiceCallResponse));
  put_u32(out, service_id);
  put_u32(out, call_id);
  put_u32(out, static_cast<uint32_t>(encoding.size()));
  out.append(encoding);
  out.append(payload);
  return out;
}

// ---- client → server ----------------------------------------------------------------------

ClientMessage parse_text(std::string_view text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw FormatError(std::string("foxglove: client message is not JSON: ") + e.what());
  }
  if (!j.is_object()) throw FormatError("foxglove: client message is not a JSON object");
  const std::string op = as_string(field(j, "op", "?"), "op", "?");
  try {
    if (op == "subscribe") {
      Subscribe s;
      for (const auto& e : as_list(j, "subscriptions", "subscribe")) {
        if (!e.is_object()) throw FormatError("foxglove 'subscribe': entries must be objects");
        s.subscriptions.push_back(
            {as_u32(field(e, "id", "subscribe"), "id", "subscribe"),
             as_u32(field(e, "channelId", "subscribe"), "channelId", "subscribe")});
      }
      return s;
    }
    if (op == "unsubscribe") return Unsubscribe{u32_list(j, "subscriptionIds", "unsubscribe")};
    if (op == "advertise") {
      ClientAdvertise a;
      for (const auto& e : as_list(j, "channels", "advertise")) {
        if (!e.is_object()) throw FormatError("foxglove 'advertise': channels must be objects");
        ClientChannel c;
        c.id = as_u32(field(e, "id", "advertise"), "id", "advertise");
        c.topic = as_string(field(e, "topic", "advertise"), "topic", "advertise");
        c.encoding = as_string(field(e, "encoding", "advertise"), "encoding", "advertise");
        c.schema_name = as_string(field(e, "schemaName", "advertise"), "schemaName", "advertise");
        a.channels.push_back(std::move(c));
      }
      return a;
    }
    if (op == "unadvertise") return ClientUnadvertise{u32_list(j, "channelIds", "unadvertise")};
    if (op == "getParameters") {
      GetParameters g;
      for (const auto& n : as_list(j, "parameterNames", "getParameters"))
        g.names.push_back(as_string(n, "parameterNames", "getParameters"));
      g.id = optional_id(j, "getParameters");
      return g;
    }
    if (op == "setParameters") {
      SetParameters s;
      for (const auto& e : as_list(j, "parameters", "setParameters")) {
        if (!e.is_object())
          throw FormatError("foxglove 'setParameters': parameters must be objects");
        Parameter p;
        p.name = as_string(field(e, "name", "setParameters"), "name", "setParameters");
        const auto v = e.find("value");
        p.value = v == e.end() ? json() : *v;  // absent: "unset", which harc refuses
        s.parameters.push_back(std::move(p));
      }
      s.id = optional_id(j, "setParameters");
      return s;
    }
  } catch (const json::exception& e) {
    throw FormatError("foxglove '" + op + "': " + e.what());
  }
  return Unsupported{op};
}

ClientMessage parse_binary(std::string_view frame) {
  if (frame.empty()) throw FormatError("foxglove: empty binary frame");
  Reader r(frame);
  switch (static_cast<uint8_t>(frame[0])) {
    case 1: {
      ClientMessageData m;
      m.channel_id = r.u32("channel id");
      m.payload = r.rest();
      return m;
    }
    case 2: {
      ServiceCallRequest s;
      s.service_id = r.u32("service id");
      s.call_id = r.u32("call id");
      const uint32_t n = r.u32("encoding length");
      s.encoding = r.take(n, "encoding");
      s.payload = r.rest();
      return s;
    }
    default:
      throw FormatError("foxglove: unknown client binary opcode " +
                        std::to_string(static_cast<unsigned>(static_cast<uint8_t>(frame[0]))));
  }
}

}  // namespace harc::foxglove
