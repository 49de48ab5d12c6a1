#include <harc/base/error.hpp>
#include <harc/msg/type_registry.hpp>
#include <harc/runtime/qos_fastdds.hpp>
#include <harc/runtime/type_description.hpp>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <fastrtps/types/TypeObjectFactory.h>

namespace harc {

namespace fdds = eprosima::fastdds::dds;
namespace xt = eprosima::fastrtps::types;

namespace {
template <class EndpointQos>
EndpointQos with_one_sample_per_type(EndpointQos q) {
  q.resource_limits().max_instances = kMaxDescribedTypes;
  q.resource_limits().max_samples = kMaxDescribedTypes;
  q.resource_limits().max_samples_per_instance = 1;
  return q;
}
}  // namespace

fdds::DataWriterQos type_description_writer_qos() {
  return with_one_sample_per_type(to_writer_qos(qos::latched()));
}
fdds::DataReaderQos type_description_reader_qos() {
  return with_one_sample_per_type(to_reader_qos(qos::latched()));
}

harc_msgs::msg::TypeDescription describe_type(const std::string& wire_name) {
  harc_msgs::msg::TypeDescription d;
  d.type_name(wire_name);
  if (const auto* info = xt::TypeObjectFactory::get_instance()->get_type_information(wire_name)) {
    d.fastdds_type_information(encode_type_information(*info));
  }
  d.ros2idl(msg::TypeRegistry::instance().ros2idl_schema(wire_name));
  return d;
}

std::vector<uint8_t> encode_type_information(const xt::TypeInformation& t) {
  std::vector<uint8_t> bytes(xt::TypeInformation::getCdrSerializedSize(t) + 8);
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(bytes.data()), bytes.size());
  eprosima::fastcdr::Cdr cdr(buffer);
  t.serialize(cdr);
  bytes.resize(cdr.getSerializedDataLength());
  return bytes;
}

xt::TypeInformation decode_type_information(const std::vector<uint8_t>& bytes) {
  if (bytes.empty() || bytes.size() > kMaxTypeInformationBytes) {
    throw FormatError("a TypeInformation of " + std::to_string(bytes.size()) + " bytes (1 to " +
                      std::to_string(kMaxTypeInformationBytes) + " expected)");
  }
  std::vector<uint8_t> copy = bytes;  // FastBuffer wants a mutable buffer
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(copy.data()), copy.size());
  eprosima::fastcdr::Cdr cdr(buffer);
  xt::TypeInformation info;
  try {
    info.deserialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    throw FormatError(std::string("malformed TypeInformation: ") + e.what());
  }
  return info;
}

fdds::Topic* type_description_topic(fdds::DomainParticipant* participant) {
  using Description = harc_msgs::msg::TypeDescription;
  const std::string type_name = MessageTraits<Description>::kTypeName;
  if (participant->find_type(type_name).empty()) {
    auto* type = new MessageTraits<Description>::PubSubType();
    type->auto_fill_type_object(false);
    type->auto_fill_type_information(false);
    fdds::TypeSupport support(type);
    if (support.register_type(participant) != ReturnCode_t::RETCODE_OK)
      throw DdsError("cannot register type " + type_name);
  }
  if (auto* existing = participant->lookup_topicdescription(kTypeDescriptionTopic))
    return static_cast<fdds::Topic*>(existing);
  auto* topic =
      participant->create_topic(kTypeDescriptionTopic, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DdsError(std::string("cannot create topic ") + kTypeDescriptionTopic);
  return topic;
}

TypeDescriptionWriter::TypeDescriptionWriter(fdds::DomainParticipant* participant,
                                             fdds::Publisher* publisher)
    : publisher_(publisher) {
  writer_ = publisher_->create_datawriter(type_description_topic(participant),
                                          type_description_writer_qos());
  if (writer_ == nullptr)
    throw DdsError(std::string("cannot create the writer of ") + kTypeDescriptionTopic);
}

TypeDescriptionWriter::~TypeDescriptionWriter() { publisher_->delete_datawriter(writer_); }

void TypeDescriptionWriter::describe(const std::string& wire_name) {
  if (wire_name.size() > kMaxTypeNameBytes) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (described_.size() >= static_cast<std::size_t>(kMaxDescribedTypes)) return;
  if (!described_.insert(wire_name).second) return;
  auto description = describe_type(wire_name);
  if (description.fastdds_type_information().empty() && description.ros2idl().empty()) return;
  writer_->write(&description);
}

}  // namespace harc
