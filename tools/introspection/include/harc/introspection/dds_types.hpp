#pragma once
// DDS-side type plumbing for generic tools:
//  - RawType: a TopicDataType that carries the serialized payload as bytes (encapsulation
//    header included) under any wire type name, so echo/record/play never need the
//    generated class of a type;
//  - type resolution: wire name -> DynamicType from the TypeObjects this binary links
//    (harc's own IDL), -> TypeDesc for the CDR codec.
#include <fastrtps/types/DynamicTypePtr.h>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "harc/introspection/type_desc.hpp"

namespace harc::introspection {

/// Sample type of RawType: the payload exactly as on the wire.
using RawBytes = std::vector<uint8_t>;

class RawType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  /// @param wire_name the remote type name, e.g. "std_msgs::msg::dds_::String_".
  /// @param typical_size initial payload buffer size (larger samples reallocate).
  explicit RawType(const std::string& wire_name, uint32_t typical_size = 64 * 1024);
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5) override;
};

/// The DynamicType of a type this binary links (harc's IDL), built from its registered
/// TypeObject; nullptr when the name is not one of them.
eprosima::fastrtps::types::DynamicType_ptr linked_dynamic_type(const std::string& wire_name);

/// Converts a DynamicType (from linked TypeObjects or TypeLookup) into a TypeDesc.
/// String and sequence bounds are dropped: fastddsgen 2.3.0 writes 255/100 into the
/// TypeObjects of unbounded members. @throws CodecError for kinds the codec cannot handle
/// (union, map, bitset, wide characters, long double).
TypeDescPtr describe(const eprosima::fastrtps::types::DynamicType_ptr& type);

/// IDL text for a type (MCAP schema): harc's own ros2idl schema when linked, else "".
std::string schema_text(const std::string& wire_name);

}  // namespace harc::introspection
