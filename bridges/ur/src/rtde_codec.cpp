#include "harc/ur/rtde_codec.hpp"

#include <stdexcept>

#include "harc/ur/byte_io.hpp"

namespace harc::ur::rtde {
namespace {

constexpr size_t kHeader = 3;

ByteWriter start_package(PackageType type) {
  ByteWriter w;
  w.u16(0);  // size, patched in finish()
  w.u8(static_cast<uint8_t>(type));
  return w;
}

std::vector<uint8_t> finish(ByteWriter& w) {
  if (w.size() > 0xFFFF) throw harc::InvalidArgument("RTDE package exceeds 65535 bytes");
  w.patch_u16(0, static_cast<uint16_t>(w.size()));
  return w.take();
}

std::string join_names(const std::vector<std::string>& names) {
  if (names.empty()) throw harc::InvalidArgument("RTDE recipe needs at least one name");
  std::string out;
  for (const auto& n : names) {
    if (n.empty() || n.find(',') != std::string::npos)
      throw harc::InvalidArgument("RTDE recipe name '" + n + "' is empty or contains ','");
    if (!out.empty()) out += ',';
    out += n;
  }
  return out;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    size_t comma = s.find(',', start);
    out.push_back(s.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

bool names_ok(const std::vector<std::string>& names) {
  for (const auto& n : names)
    if (n.empty()) return false;
  return true;
}

/// Exact-length check for fixed layouts.
Status expect_size(const Frame& f, size_t n) {
  if (f.payload_size < n) return Status::kTruncated;
  if (f.payload_size > n) return Status::kOversize;
  return Status::kOk;
}

Status expect_type(const Frame& f, PackageType t) {
  return f.type == static_cast<uint8_t>(t) ? Status::kOk : Status::kUnknownType;
}

template <class T, size_t N, class Read>
std::array<T, N> read_array(Read read) {
  std::array<T, N> a{};
  for (auto& x : a) x = read();
  return a;
}

}  // namespace

bool is_known_type(uint8_t type) {
  switch (type) {
    case 'V':
    case 'v':
    case 'M':
    case 'O':
    case 'I':
    case 'S':
    case 'P':
    case 'U': return true;
    default: return false;
  }
}

const char* to_string(Status s) {
  // Every value named (no default), so a new Status without a text is a compiler warning.
  switch (s) {
    case Status::kOk:
    case Status::kIncomplete:
    case Status::kMalformed:
    case Status::kTruncated: return framing_status_text(s);
    case Status::kOversize: return "oversize";
    case Status::kUnknownType: return "unknown package type";
    case Status::kRecipeMismatch: return "recipe mismatch";
    case Status::kBadTypeString: return "bad type string";
  }
  return "?";
}

std::string_view to_string(DataType t) {
  switch (t) {
    case DataType::kBool: return "BOOL";
    case DataType::kUint8: return "UINT8";
    case DataType::kUint32: return "UINT32";
    case DataType::kUint64: return "UINT64";
    case DataType::kInt32: return "INT32";
    case DataType::kDouble: return "DOUBLE";
    case DataType::kVector3d: return "VECTOR3D";
    case DataType::kVector6d: return "VECTOR6D";
    case DataType::kVector6Int32: return "VECTOR6INT32";
    case DataType::kVector6Uint32: return "VECTOR6UINT32";
  }
  return "?";
}

std::optional<DataType> parse_data_type(std::string_view name) {
  static constexpr DataType kAll[] = {
      DataType::kBool,         DataType::kUint8,        DataType::kUint32,   DataType::kUint64,
      DataType::kInt32,        DataType::kDouble,       DataType::kVector3d, DataType::kVector6d,
      DataType::kVector6Int32, DataType::kVector6Uint32};
  for (DataType t : kAll)
    if (to_string(t) == name) return t;
  return std::nullopt;
}

size_t wire_size(DataType t) {
  switch (t) {
    case DataType::kBool:
    case DataType::kUint8: return 1;
    case DataType::kUint32:
    case DataType::kInt32: return 4;
    case DataType::kUint64:
    case DataType::kDouble: return 8;
    case DataType::kVector3d: return 24;
    case DataType::kVector6d: return 48;
    case DataType::kVector6Int32:
    case DataType::kVector6Uint32: return 24;
  }
  return 0;
}

DataType type_of(const Value& v) {
  static constexpr DataType kByIndex[] = {
      DataType::kBool,         DataType::kUint8,        DataType::kUint32,   DataType::kUint64,
      DataType::kInt32,        DataType::kDouble,       DataType::kVector3d, DataType::kVector6d,
      DataType::kVector6Int32, DataType::kVector6Uint32};
  return kByIndex[v.index()];
}

Status next_frame(const uint8_t* data, size_t size, Frame* frame, size_t* consumed) {
  if (size < kHeader) return Status::kIncomplete;
  const size_t n = (static_cast<size_t>(data[0]) << 8) | data[1];
  if (n < kHeader) return Status::kMalformed;
  if (size < n) return Status::kIncomplete;
  frame->type = data[2];
  frame->payload = data + kHeader;
  frame->payload_size = n - kHeader;
  *consumed = n;
  return Status::kOk;
}

// ---- V ----
std::vector<uint8_t> encode_request_protocol_version(uint16_t version) {
  auto w = start_package(PackageType::kRequestProtocolVersion);
  w.u16(version);
  return finish(w);
}

Status decode_request_protocol_version(const Frame& f, uint16_t* version) {
  if (auto s = expect_type(f, PackageType::kRequestProtocolVersion); s != Status::kOk) return s;
  if (auto s = expect_size(f, 2); s != Status::kOk) return s;
  ByteReader r(f.payload, f.payload_size);
  *version = r.u16();
  return Status::kOk;
}

std::vector<uint8_t> encode_accepted(PackageType type, bool accepted) {
  auto w = start_package(type);
  w.u8(accepted ? 1 : 0);
  return finish(w);
}

Status decode_accepted(const Frame& f, bool* accepted) {
  if (f.type != 'V' && f.type != 'S' && f.type != 'P') return Status::kUnknownType;
  if (auto s = expect_size(f, 1); s != Status::kOk) return s;
  *accepted = f.payload[0] != 0;
  return Status::kOk;
}

// ---- v ----
std::vector<uint8_t> encode_get_urcontrol_version() {
  auto w = start_package(PackageType::kGetUrcontrolVersion);
  return finish(w);
}

std::vector<uint8_t> encode_urcontrol_version(const ControllerVersion& v) {
  auto w = start_package(PackageType::kGetUrcontrolVersion);
  w.u32(v.major);
  w.u32(v.minor);
  w.u32(v.bugfix);
  w.u32(v.build);
  return finish(w);
}

Status decode_urcontrol_version(const Frame& f, ControllerVersion* v) {
  if (auto s = expect_type(f, PackageType::kGetUrcontrolVersion); s != Status::kOk) return s;
  if (auto s = expect_size(f, 16); s != Status::kOk) return s;
  ByteReader r(f.payload, f.payload_size);
  v->major = r.u32();
  v->minor = r.u32();
  v->bugfix = r.u32();
  v->build = r.u32();
  return Status::kOk;
}

// ---- M ----
std::vector<uint8_t> encode_text_message(const TextMessage& m, int protocol_version) {
  auto w = start_package(PackageType::kTextMessage);
  if (protocol_version >= 2) {
    if (m.message.size() > 255 || m.source.size() > 255)
      throw harc::InvalidArgument("RTDE text message or source longer than 255 bytes");
    w.u8(static_cast<uint8_t>(m.message.size()));
    w.bytes(m.message);
    w.u8(static_cast<uint8_t>(m.source.size()));
    w.bytes(m.source);
    w.u8(static_cast<uint8_t>(m.level));
  } else {
    w.u8(static_cast<uint8_t>(m.level));
    w.bytes(m.message);
  }
  return finish(w);
}

Status decode_text_message(const Frame& f, int protocol_version, TextMessage* m) {
  if (auto s = expect_type(f, PackageType::kTextMessage); s != Status::kOk) return s;
  ByteReader r(f.payload, f.payload_size);
  uint8_t level = 0;
  if (protocol_version >= 2) {
    m->message = r.str(r.u8());
    m->source = r.str(r.u8());
    level = r.u8();
    if (!r.ok()) return Status::kTruncated;
    if (r.remaining() != 0) return Status::kOversize;
  } else {
    level = r.u8();
    if (!r.ok()) return Status::kTruncated;
    m->message = r.rest();
    m->source.clear();
  }
  // Unknown levels are kept as the most severe one rather than dropped: an operator should
  // see a message the controller thought worth sending.
  m->level = level <= 3 ? static_cast<MessageLevel>(level) : MessageLevel::kException;
  return Status::kOk;
}

// ---- O / I ----
std::vector<uint8_t> encode_setup_outputs(const OutputSetupRequest& req, int protocol_version) {
  auto w = start_package(PackageType::kSetupOutputs);
  if (protocol_version >= 2) w.f64(req.frequency);
  w.bytes(join_names(req.names));
  return finish(w);
}

Status decode_setup_outputs(const Frame& f, int protocol_version, OutputSetupRequest* req) {
  if (auto s = expect_type(f, PackageType::kSetupOutputs); s != Status::kOk) return s;
  ByteReader r(f.payload, f.payload_size);
  req->frequency = protocol_version >= 2 ? r.f64() : 0.0;
  if (!r.ok() || r.remaining() == 0) return Status::kTruncated;
  req->names = split(r.rest());
  return names_ok(req->names) ? Status::kOk : Status::kTruncated;
}

std::vector<uint8_t> encode_setup_inputs(const std::vector<std::string>& names) {
  auto w = start_package(PackageType::kSetupInputs);
  w.bytes(join_names(names));
  return finish(w);
}

Status decode_setup_inputs(const Frame& f, std::vector<std::string>* names) {
  if (auto s = expect_type(f, PackageType::kSetupInputs); s != Status::kOk) return s;
  if (f.payload_size == 0) return Status::kTruncated;
  *names = split(std::string(reinterpret_cast<const char*>(f.payload), f.payload_size));
  return names_ok(*names) ? Status::kOk : Status::kTruncated;
}

bool SetupReply::all_valid() const {
  if (types.empty()) return false;
  for (const auto& t : types)
    if (!parse_data_type(t)) return false;
  return true;
}

std::vector<DataType> SetupReply::data_types() const {
  std::vector<DataType> out;
  for (const auto& t : types)
    if (auto d = parse_data_type(t)) out.push_back(*d);
  return out;
}

std::vector<uint8_t> encode_setup_reply(PackageType type, const SetupReply& reply,
                                        bool has_recipe_id) {
  auto w = start_package(type);
  if (has_recipe_id) w.u8(reply.recipe_id);
  std::string joined;
  for (const auto& t : reply.types) {
    if (!joined.empty()) joined += ',';
    joined += t;
  }
  w.bytes(joined);
  return finish(w);
}

Status decode_setup_reply(const Frame& f, bool has_recipe_id, SetupReply* reply) {
  if (f.type != 'O' && f.type != 'I') return Status::kUnknownType;
  ByteReader r(f.payload, f.payload_size);
  reply->recipe_id = has_recipe_id ? r.u8() : 0;
  if (!r.ok()) return Status::kTruncated;
  const std::string rest = r.rest();
  reply->types = rest.empty() ? std::vector<std::string>{} : split(rest);
  for (const auto& t : reply->types) {
    if (t.empty()) return Status::kBadTypeString;
    if (!parse_data_type(t) && t != "NOT_FOUND" && t != "IN_USE") return Status::kBadTypeString;
  }
  return Status::kOk;
}

// ---- S / P ----
std::vector<uint8_t> encode_start() {
  auto w = start_package(PackageType::kStart);
  return finish(w);
}

std::vector<uint8_t> encode_pause() {
  auto w = start_package(PackageType::kPause);
  return finish(w);
}

// ---- U ----
size_t Recipe::payload_size(bool has_id) const {
  size_t n = has_id ? 1 : 0;
  for (DataType t : types) n += wire_size(t);
  return n;
}

std::vector<uint8_t> encode_data(const Recipe& recipe, const std::vector<Value>& values,
                                 bool has_id) {
  if (values.size() != recipe.types.size())
    throw harc::InvalidArgument("RTDE data: " + std::to_string(values.size()) +
                                " values for a recipe of " + std::to_string(recipe.types.size()));
  auto w = start_package(PackageType::kDataPackage);
  if (has_id) w.u8(recipe.id);
  for (size_t i = 0; i < values.size(); ++i) {
    if (type_of(values[i]) != recipe.types[i])
      throw harc::InvalidArgument("RTDE data: value " + std::to_string(i) + " is " +
                                  std::string(to_string(type_of(values[i]))) + ", recipe says " +
                                  std::string(to_string(recipe.types[i])));
    std::visit(
        [&w](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, bool>) w.u8(v ? 1 : 0);
          else if constexpr (std::is_same_v<T, uint8_t>) w.u8(v);
          else if constexpr (std::is_same_v<T, uint32_t>) w.u32(v);
          else if constexpr (std::is_same_v<T, uint64_t>) w.u64(v);
          else if constexpr (std::is_same_v<T, int32_t>) w.i32(v);
          else if constexpr (std::is_same_v<T, double>) w.f64(v);
          else if constexpr (std::is_same_v<T, std::array<double, 3>> ||
                             std::is_same_v<T, std::array<double, 6>>) {
            for (double x : v) w.f64(x);
          } else if constexpr (std::is_same_v<T, std::array<int32_t, 6>>) {
            for (int32_t x : v) w.i32(x);
          } else {
            for (uint32_t x : v) w.u32(x);
          }
        },
        values[i]);
  }
  return finish(w);
}

Status decode_data(const Frame& f, const Recipe& recipe, bool has_id, std::vector<Value>* values) {
  if (auto s = expect_type(f, PackageType::kDataPackage); s != Status::kOk) return s;
  if (f.payload_size != recipe.payload_size(has_id)) return Status::kRecipeMismatch;
  ByteReader r(f.payload, f.payload_size);
  if (has_id && r.u8() != recipe.id) return Status::kRecipeMismatch;
  values->clear();
  values->reserve(recipe.types.size());
  for (DataType t : recipe.types) {
    switch (t) {
      case DataType::kBool: values->emplace_back(r.u8() != 0); break;
      case DataType::kUint8: values->emplace_back(r.u8()); break;
      case DataType::kUint32: values->emplace_back(r.u32()); break;
      case DataType::kUint64: values->emplace_back(r.u64()); break;
      case DataType::kInt32: values->emplace_back(r.i32()); break;
      case DataType::kDouble: values->emplace_back(r.f64()); break;
      case DataType::kVector3d:
        values->emplace_back(read_array<double, 3>([&r] { return r.f64(); }));
        break;
      case DataType::kVector6d:
        values->emplace_back(read_array<double, 6>([&r] { return r.f64(); }));
        break;
      case DataType::kVector6Int32:
        values->emplace_back(read_array<int32_t, 6>([&r] { return r.i32(); }));
        break;
      case DataType::kVector6Uint32:
        values->emplace_back(read_array<uint32_t, 6>([&r] { return r.u32(); }));
        break;
    }
  }
  return r.ok() ? Status::kOk : Status::kTruncated;
}

}  // namespace harc::ur::rtde
