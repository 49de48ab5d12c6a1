#pragma once
// How harc participants tell each other what their types are, without the TypeInformation
// (PID 0x75) that Fast DDS 2.9 would put in discovery: Cyclone DDS 0.10 — what many ROS 2
// machines run — rejects that parameter and with it the whole endpoint. The runtime turns
// it off for every type (context.cpp) and instead writes one latched sample per type it
// registers on rt/_harc/type_information (harc_msgs/TypeDescription, keyed by type name):
// the CDR of the TypeInformation, whose hashes a tool resolves over TypeLookup exactly as
// if discovery had carried them, and the ros2idl text that MCAP and Foxglove use.
// docs/architecture.md, "Type information", has the measurement behind this.

#include <harc/msg/system.hpp>

#include <fastrtps/types/TypeObject.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <cstdint>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace harc {

inline constexpr char kTypeDescriptionTopic[] = "rt/_harc/type_information";
/// Descriptions and type names larger than these are not written, and ignored when read.
inline constexpr std::size_t kMaxTypeInformationBytes = 64 * 1024;
inline constexpr std::size_t kMaxTypeNameBytes = 1024;
/// Types one participant describes, and descriptions a reader keeps, at most.
inline constexpr int kMaxDescribedTypes = 4096;

/// Latched (reliable, transient local), one sample per type, up to kMaxDescribedTypes.
eprosima::fastdds::dds::DataWriterQos type_description_writer_qos();
eprosima::fastdds::dds::DataReaderQos type_description_reader_qos();

/// The description of `wire_name` as this process knows it: the TypeInformation of the
/// TypeObject bound under that name (empty when none is), the ros2idl schema of harc's
/// type registry (empty for types that are not harc's).
harc_msgs::msg::TypeDescription describe_type(const std::string& wire_name);

std::vector<uint8_t> encode_type_information(const eprosima::fastrtps::types::TypeInformation& t);
/// @throws FormatError when `bytes` are not a CDR TypeInformation or exceed the bound.
eprosima::fastrtps::types::TypeInformation decode_type_information(
    const std::vector<uint8_t>& bytes);

/// Registers the TypeDescription type (without TypeInformation of its own) and returns the
/// participant's rt/_harc/type_information topic, creating it on first use.
/// @throws DdsError when Fast DDS refuses.
eprosima::fastdds::dds::Topic* type_description_topic(
    eprosima::fastdds::dds::DomainParticipant* participant);

/// One participant's writer of descriptions: describe() writes each type name once.
/// Thread-safe.
class TypeDescriptionWriter {
 public:
  /// @throws DdsError when the writer cannot be created.
  TypeDescriptionWriter(eprosima::fastdds::dds::DomainParticipant* participant,
                        eprosima::fastdds::dds::Publisher* publisher);
  ~TypeDescriptionWriter();
  TypeDescriptionWriter(const TypeDescriptionWriter&) = delete;
  TypeDescriptionWriter& operator=(const TypeDescriptionWriter&) = delete;

  /// Writes the description of `wire_name` unless it was written already or there is
  /// nothing to say (no TypeObject and no IDL).
  void describe(const std::string& wire_name);

 private:
  eprosima::fastdds::dds::Publisher* publisher_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::mutex mutex_;
  std::set<std::string> described_;
};

}  // namespace harc
