#pragma once
// A DDS-free description of an IDL type, enough to decode and encode its XCDR1 bytes: what
// a generic tool learns from a TypeObject (linked or obtained by TypeLookup) through
// Fast DDS's DynamicType, without keeping Fast DDS types in the printing path.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace harc::introspection {

struct TypeDesc {
  enum class Kind {
    kBool,
    kByte,
    kChar,
    kInt8,
    kUInt8,
    kInt16,
    kUInt16,
    kInt32,
    kUInt32,
    kInt64,
    kUInt64,
    kFloat32,
    kFloat64,
    kString,
    kEnum,
    kStruct,
    kSequence,
    kArray,
  };
  Kind kind = Kind::kStruct;
  std::string name;  ///< type name (structs, enums); "" for anonymous collections
  /// kStruct: members in declaration order.
  std::vector<std::pair<std::string, std::shared_ptr<const TypeDesc>>> members;
  std::shared_ptr<const TypeDesc> element;      ///< kSequence, kArray
  uint32_t bound = 0;                           ///< kSequence/kString: 0 = unbounded
  uint32_t length = 0;                          ///< kArray: element count (all dimensions)
  std::map<uint32_t, std::string> enumerators;  ///< kEnum: value -> label
};

using TypeDescPtr = std::shared_ptr<const TypeDesc>;

/// Size in bytes of a primitive kind (1 for bool/byte/char); 0 for non-primitives.
std::size_t primitive_size(TypeDesc::Kind kind);

/// IDL-like one-line name of a type ("sequence<double>", "double[3]", "harc_msgs::...").
std::string type_label(const TypeDesc& t);

}  // namespace harc::introspection
