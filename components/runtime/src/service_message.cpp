#include "service_message.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>

namespace harc::detail {

namespace rtps = eprosima::fastrtps::rtps;

namespace {

bool little_endian_encapsulation(const uint8_t* encapsulation) { return encapsulation[1] & 1; }

void put_u64(uint8_t* out, uint64_t v, bool little) {
  for (int i = 0; i < 8; ++i) out[little ? i : 7 - i] = static_cast<uint8_t>(v >> (8 * i));
}
uint64_t get_u64(const uint8_t* in, bool little) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(in[little ? i : 7 - i]) << (8 * i);
  return v;
}

}  // namespace

bool uses_cyclone_header(const rtps::GUID_t& writer) {
  return writer.guidPrefix.value[0] == 0x01 && writer.guidPrefix.value[1] == 0x10;
}

ServiceMessageType::ServiceMessageType(std::unique_ptr<eprosima::fastdds::dds::TopicDataType> inner)
    : inner_(std::move(inner)) {
  setName(inner_->getName());
  m_typeSize = inner_->m_typeSize + kCycloneHeaderBytes;
  m_isGetKeyDefined = false;
  auto_fill_type_object(false);
  auto_fill_type_information(false);
}

bool ServiceMessageType::serialize(void* data, rtps::SerializedPayload_t* payload) {
  auto& m = *static_cast<ServiceMessage*>(data);
  if (!m.header) return inner_->serialize(m.body, payload);
  rtps::SerializedPayload_t plain(inner_->getSerializedSizeProvider(m.body)());
  if (!inner_->serialize(m.body, &plain) || plain.length < 4) return false;
  const uint32_t length = plain.length + kCycloneHeaderBytes;
  if (payload->max_size < length) payload->reserve(length);
  std::memcpy(payload->data, plain.data, 4);
  const bool little = little_endian_encapsulation(plain.data);
  put_u64(payload->data + 4, m.header->guid, little);
  put_u64(payload->data + 12, static_cast<uint64_t>(m.header->seq), little);
  std::memcpy(payload->data + 4 + kCycloneHeaderBytes, plain.data + 4, plain.length - 4);
  payload->length = length;
  payload->encapsulation = plain.encapsulation;
  return true;
}

bool ServiceMessageType::deserialize(rtps::SerializedPayload_t* payload, void* data) {
  auto& m = *static_cast<ServiceMessage*>(data);
  m.received.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<uint32_t()> ServiceMessageType::getSerializedSizeProvider(void* data) {
  auto& m = *static_cast<ServiceMessage*>(data);
  auto inner_size = inner_->getSerializedSizeProvider(m.body);
  const uint32_t extra = m.header ? kCycloneHeaderBytes : 0;
  return [inner_size, extra] { return inner_size() + extra; };
}

bool ServiceMessageType::decode(const ServiceMessage& m, bool with_header, void* body,
                                CycloneRequestHeader* header) const {
  const uint32_t skip = with_header ? kCycloneHeaderBytes : 0;
  if (m.received.size() < 4 + skip) return false;
  const uint8_t* bytes = m.received.data();
  if (with_header && header != nullptr) {
    const bool little = little_endian_encapsulation(bytes);
    header->guid = get_u64(bytes + 4, little);
    header->seq = static_cast<int64_t>(get_u64(bytes + 12, little));
  }
  const auto length = static_cast<uint32_t>(m.received.size() - skip);
  rtps::SerializedPayload_t plain(length);
  std::memcpy(plain.data, bytes, 4);
  std::memcpy(plain.data + 4, bytes + 4 + skip, length - 4);
  plain.length = length;
  plain.encapsulation = little_endian_encapsulation(bytes) ? CDR_LE : CDR_BE;
  try {
    return inner_->deserialize(&plain, body);
  } catch (...) {
    return false;  // fastcdr throws on truncated input
  }
}

}  // namespace harc::detail
