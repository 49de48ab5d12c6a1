// A DDS participant that is not harc: plain Fast DDS, its own IDL, no harc libraries.
// Publishes foreign::ForeignReading on rt/foreign/reading at 10 Hz, advertising
// TypeInformation and answering TypeLookup (as a typical XTypes-aware application does).
//   foreign_publisher SECONDS      (domain: $HARC_DOMAIN_ID)
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "foreign_types.h"
#include "foreign_typesPubSubTypes.h"
#include "foreign_typesTypeObject.h"

using namespace eprosima::fastdds::dds;

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 10.0;
  const char* env = std::getenv("HARC_DOMAIN_ID");
  const int domain = env ? std::atoi(env) : 0;
  registerforeign_typesTypes();
  DomainParticipantQos pq;
  DomainParticipantFactory::get_instance()->get_default_participant_qos(pq);
  pq.name("foreign_publisher");
  pq.wire_protocol().builtin.typelookup_config.use_server = true;
  auto* participant = DomainParticipantFactory::get_instance()->create_participant(domain, pq);
  if (!participant) return 1;
  TypeSupport type(new foreign::ForeignReadingPubSubType());
  type->auto_fill_type_information(true);
  type->auto_fill_type_object(false);
  type.register_type(participant);
  auto* topic =
      participant->create_topic("rt/foreign/reading", type.get_type_name(), TOPIC_QOS_DEFAULT);
  auto* publisher = participant->create_publisher(PUBLISHER_QOS_DEFAULT);
  auto* writer = publisher->create_datawriter(topic, DATAWRITER_QOS_DEFAULT);
  if (!topic || !writer) return 1;
  foreign::ForeignReading r;
  r.header().stamp().sec(7);
  r.header().stamp().nanosec(500);
  r.header().frame("lab");
  r.values({0.5, -2.25, 1e-3});
  r.labels({"left", "right"});
  r.code(-3);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    writer->write(&r);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  publisher->delete_datawriter(writer);
  participant->delete_publisher(publisher);
  participant->delete_topic(topic);
  DomainParticipantFactory::get_instance()->delete_participant(participant);
  return 0;
}
