#pragma once
// The wire form of service requests and replies (internal to the runtime). ROS 2 has two:
// rmw_fastrtps correlates a reply with its request by the reply's related_sample_identity
// (Fast DDS write parameters, nothing in the payload); rmw_cyclonedds puts a 16-byte header
// {uint64 client guid, int64 sequence number} between the encapsulation and the message
// (rmw_cyclonedds serdata.hpp, cdds_request_header_t). One participant registers a type
// name once, so both forms go through this one TopicDataType: it serializes a message with
// or without the header, and keeps received payloads raw until the SampleInfo tells which
// form the writer used (decode()).

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace harc::detail {

/// rmw_cyclonedds's request header, serialised in the payload's byte order.
struct CycloneRequestHeader {
  uint64_t guid = 0;  ///< the client's own id for its request writer
  int64_t seq = 0;    ///< the client's request counter
};
inline constexpr uint32_t kCycloneHeaderBytes = 16;

/// A sample of a ServiceMessageType: the message (`body`, of the inner type, not owned),
/// the header written before it, and what was received (payload incl. encapsulation).
struct ServiceMessage {
  void* body = nullptr;
  std::optional<CycloneRequestHeader> header;
  std::vector<uint8_t> received;
};

/// Whether a writer is Eclipse Cyclone DDS's (vendor 0x0110 in its GUID prefix, as RTPS
/// 2.3 §8.2.4.2 recommends and Cyclone does), whose service messages carry the header.
bool uses_cyclone_header(const eprosima::fastrtps::rtps::GUID_t& writer);

class ServiceMessageType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit ServiceMessageType(std::unique_ptr<eprosima::fastdds::dds::TopicDataType> inner);

  eprosima::fastdds::dds::TopicDataType& inner() { return *inner_; }
  /// Decodes `m.received` into `body` (an inner-type sample): after a header, read into
  /// `header`, when `with_header`. False when the payload is malformed or too short.
  bool decode(const ServiceMessage& m, bool with_header, void* body,
              CycloneRequestHeader* header) const;

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override { return new ServiceMessage(); }
  void deleteData(void* data) override { delete static_cast<ServiceMessage*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }

 private:
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> inner_;
};

}  // namespace harc::detail
