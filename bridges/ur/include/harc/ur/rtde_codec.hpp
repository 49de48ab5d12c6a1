#pragma once
// RTDE (Real-Time Data Exchange, TCP 30004) package codec, both directions.
//
// Wire format (ur-protocols.md, "RTDE"): every package is `uint16 size` (whole package,
// header included) + `uint8 type` + payload, big-endian. Protocol version 2 adds the output
// frequency to the output setup, a recipe id to output setup replies and data packages, and
// a length-prefixed text message layout. Version 1 layouts follow the official Python client
// (rtde.py): no frequency, no recipe id in output replies and data packages (unverified
// against a v1 controller).
//
// Every decoder returns a Status and writes its result through a pointer; nothing throws on
// wire input. Encoders take values and return the whole package including the header.
#include <harc/base/error.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace harc::ur::rtde {

/// Package type byte (ASCII letter).
enum class PackageType : uint8_t {
  kRequestProtocolVersion = 'V',
  kGetUrcontrolVersion = 'v',
  kTextMessage = 'M',
  kSetupOutputs = 'O',
  kSetupInputs = 'I',
  kStart = 'S',
  kPause = 'P',
  kDataPackage = 'U',
};
/// True for the eight package types above.
bool is_known_type(uint8_t type);

/// Outcome of a decode; everything but kOk means the input was rejected.
enum class Status {
  kOk,
  kIncomplete,      ///< more bytes needed (framing only; not an error)
  kMalformed,       ///< size field smaller than the header: the stream is unrecoverable
  kTruncated,       ///< payload shorter than the layout requires
  kOversize,        ///< payload longer than the layout allows
  kUnknownType,     ///< package type byte not in PackageType
  kRecipeMismatch,  ///< data package recipe id or length does not match the recipe
  kBadTypeString,   ///< recipe reply carries a type name that is not an RTDE type
};
const char* to_string(Status s);

/// Value types of recipe fields.
enum class DataType {
  kBool,
  kUint8,
  kUint32,
  kUint64,
  kInt32,
  kDouble,
  kVector3d,
  kVector6d,
  kVector6Int32,
  kVector6Uint32
};
/// "BOOL", "UINT8", …, "VECTOR6UINT32" (the controller's spelling).
std::string_view to_string(DataType t);
/// Parses a controller type name; nullopt for anything else (including NOT_FOUND, IN_USE).
std::optional<DataType> parse_data_type(std::string_view name);
/// Bytes on the wire for one value of the type.
size_t wire_size(DataType t);

using Value =
    std::variant<bool, uint8_t, uint32_t, uint64_t, int32_t, double, std::array<double, 3>,
                 std::array<double, 6>, std::array<int32_t, 6>, std::array<uint32_t, 6>>;
/// The DataType a Value alternative stands for.
DataType type_of(const Value& v);

/// One package cut out of a byte stream. `payload` points into the caller's buffer.
struct Frame {
  uint8_t type = 0;
  const uint8_t* payload = nullptr;
  size_t payload_size = 0;
};
/// Cuts the first package out of `data`. kOk: `*frame` set, `*consumed` = package size.
/// kIncomplete: wait for more bytes. kMalformed: size < 3, the stream cannot be resynchronised.
/// Unknown types are framed (kOk) — the size is trustworthy — and rejected by the decoders.
Status next_frame(const uint8_t* data, size_t size, Frame* frame, size_t* consumed);

// ---- V: protocol version --------------------------------------------------------------
std::vector<uint8_t> encode_request_protocol_version(uint16_t version);
Status decode_request_protocol_version(const Frame& f, uint16_t* version);
/// Replies to V, S and P carry one `uint8 accepted`.
std::vector<uint8_t> encode_accepted(PackageType type, bool accepted);
Status decode_accepted(const Frame& f, bool* accepted);

// ---- v: URControl version -------------------------------------------------------------
struct ControllerVersion {
  uint32_t major = 0, minor = 0, bugfix = 0, build = 0;
  /// e-Series (major ≥ 5) streams up to 500 Hz, CB3 up to 125 Hz.
  double max_frequency() const { return major >= 5 ? 500.0 : 125.0; }
  bool operator==(const ControllerVersion& o) const {
    return major == o.major && minor == o.minor && bugfix == o.bugfix && build == o.build;
  }
};
std::vector<uint8_t> encode_get_urcontrol_version();
std::vector<uint8_t> encode_urcontrol_version(const ControllerVersion& v);
Status decode_urcontrol_version(const Frame& f, ControllerVersion* v);

// ---- M: text message ------------------------------------------------------------------
enum class MessageLevel : uint8_t { kException = 0, kError = 1, kWarning = 2, kInfo = 3 };
struct TextMessage {
  std::string message;
  std::string source;  ///< empty in protocol 1
  MessageLevel level = MessageLevel::kInfo;
};
/// @throws harc::InvalidArgument when message or source exceed 255 bytes (v2 length byte).
std::vector<uint8_t> encode_text_message(const TextMessage& m, int protocol_version);
Status decode_text_message(const Frame& f, int protocol_version, TextMessage* m);

// ---- O / I: recipe setup --------------------------------------------------------------
struct OutputSetupRequest {
  double frequency = 0.0;  ///< Hz; protocol 2 only; 0 = controller maximum
  std::vector<std::string> names;
};
/// @throws harc::InvalidArgument for an empty name list or a name containing ','.
std::vector<uint8_t> encode_setup_outputs(const OutputSetupRequest& r, int protocol_version);
Status decode_setup_outputs(const Frame& f, int protocol_version, OutputSetupRequest* r);
/// @throws harc::InvalidArgument for an empty name list or a name containing ','.
std::vector<uint8_t> encode_setup_inputs(const std::vector<std::string>& names);
Status decode_setup_inputs(const Frame& f, std::vector<std::string>* names);

/// Reply to O or I: recipe id and one type name per requested field, which may be
/// "NOT_FOUND" (unknown name) or "IN_USE" (input owned by another client).
struct SetupReply {
  uint8_t recipe_id = 0;
  std::vector<std::string> types;
  /// True when every type is a real DataType (no NOT_FOUND / IN_USE).
  bool all_valid() const;
  /// The parsed types; only meaningful when all_valid().
  std::vector<DataType> data_types() const;
};
/// `has_recipe_id` is false only for an output reply in protocol 1.
std::vector<uint8_t> encode_setup_reply(PackageType type, const SetupReply& r, bool has_recipe_id);
Status decode_setup_reply(const Frame& f, bool has_recipe_id, SetupReply* r);

// ---- S / P ----------------------------------------------------------------------------
std::vector<uint8_t> encode_start();
std::vector<uint8_t> encode_pause();

// ---- U: data package ------------------------------------------------------------------
/// A recipe as both sides know it after setup.
struct Recipe {
  uint8_t id = 0;
  std::vector<std::string> names;
  std::vector<DataType> types;
  /// Payload bytes of a data package (recipe id byte included when `has_id`).
  size_t payload_size(bool has_id) const;
};
/// @throws harc::InvalidArgument when values do not match the recipe's types.
std::vector<uint8_t> encode_data(const Recipe& r, const std::vector<Value>& values, bool has_id);
/// kRecipeMismatch for a wrong recipe id or length; kTruncated / kOversize are reported as
/// kRecipeMismatch too, because the recipe defines the length.
Status decode_data(const Frame& f, const Recipe& r, bool has_id, std::vector<Value>* values);

}  // namespace harc::ur::rtde
