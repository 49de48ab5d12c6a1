#pragma once
// XCDR1 (plain CDR) codec driven by a TypeDesc: decodes a serialized payload — the 4-byte
// encapsulation header included, as DDS sends it and MCAP stores it — into a Value tree, and
// encodes YAML into a payload for `harc topic pub`. Alignment follows CDR: each primitive at
// a multiple of its size (8-byte types at 8) counted from the end of the encapsulation
// header. Both directions reject malformed input with a message naming the field.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <harc/base/error.hpp>

#include "harc/introspection/type_desc.hpp"
#include "harc/introspection/value.hpp"

namespace YAML {
class Node;
}

namespace harc::introspection {

/// Bytes or YAML that do not fit the type.
class CodecError : public FormatError {
 public:
  using FormatError::FormatError;
};

/// @throws CodecError for a short buffer, an unknown encapsulation, a string without its
/// terminator, a sequence longer than its bound or than the bytes left.
Value decode_cdr(const TypeDesc& type, const uint8_t* data, std::size_t size);

/// Encodes little-endian CDR (encapsulation CDR_LE). Members missing from `yaml` take their
/// zero value; unknown keys, wrong shapes and out-of-range numbers throw CodecError with the
/// field path and the YAML line.
std::vector<uint8_t> encode_cdr(const TypeDesc& type, const YAML::Node& yaml);

/// Parses `text` as YAML and encodes it. @throws CodecError ("<pub>:LINE: ...").
std::vector<uint8_t> encode_cdr_yaml(const TypeDesc& type, const std::string& text,
                                     const std::string& source = "<yaml>");

/// A YAML template with every member at its zero value (for `harc topic pub --help TYPE`).
std::string yaml_template(const TypeDesc& type);

}  // namespace harc::introspection
