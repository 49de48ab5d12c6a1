// An intruder on the walker's command topic: a plain Fast DDS participant (not built by
// harc's participant builder, on purpose) that publishes steering torque on
// rt/walker/wheels/torque_cmd at 100 Hz and reports what it could see and reach.
//
//   intruder DOMAIN SECONDS plain             no certificates at all
//   intruder DOMAIN SECONDS noaccess DIR      valid identity (DIR = an enclave), no access
//                                             control: it skips its own permissions check
//   intruder DOMAIN SECONDS access DIR        the enclave's identity and permissions
//
// Prints one line: `intruder: participants P publications W subscriptions R matched M
// writer yes|no sent N`; exit 0 whatever it reached (the test judges the figures).
#include <harc/msg/walker.hpp>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
using eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;

namespace {

struct Seen : DomainParticipantListener {
  std::atomic<int> participants{0}, publications{0}, subscriptions{0}, matched{0};
  std::atomic<DomainParticipant*> self{nullptr};  // its own endpoints are reported too
  bool foreign(const eprosima::fastrtps::rtps::GUID_t& guid) const {
    const DomainParticipant* p = self.load();
    return p == nullptr || guid.guidPrefix != p->guid().guidPrefix;
  }
  void on_participant_discovery(DomainParticipant*, ParticipantDiscoveryInfo&& info) override {
    if (info.status == ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) ++participants;
  }
  void on_subscriber_discovery(DomainParticipant*, ReaderDiscoveryInfo&& info) override {
    if (info.status == ReaderDiscoveryInfo::DISCOVERED_READER && foreign(info.info.guid()))
      ++subscriptions;
  }
  void on_publisher_discovery(DomainParticipant*, WriterDiscoveryInfo&& info) override {
    if (info.status == WriterDiscoveryInfo::DISCOVERED_WRITER && foreign(info.info.guid()))
      ++publications;
  }
  void on_publication_matched(DataWriter*, const PublicationMatchedStatus& s) override {
    matched = s.current_count;
  }
};

void add(DomainParticipantQos& pq, const std::string& name, const std::string& value) {
  pq.properties().properties().emplace_back(name, value);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: intruder DOMAIN SECONDS plain|noaccess|access [ENCLAVE_DIR]\n");
    return 2;
  }
  const int domain = std::atoi(argv[1]);
  const double seconds = std::atof(argv[2]);
  const std::string mode = argv[3];
  DomainParticipantQos pq;
  DomainParticipantFactory::get_instance()->get_default_participant_qos(pq);
  pq.name("intruder");
  if (mode != "plain") {
    if (argc < 5) return 2;
    const std::string dir = std::string("file://") + argv[4];
    add(pq, "dds.sec.auth.plugin", "builtin.PKI-DH");
    add(pq, "dds.sec.auth.builtin.PKI-DH.identity_ca", dir + "/identity_ca.cert.pem");
    add(pq, "dds.sec.auth.builtin.PKI-DH.identity_certificate", dir + "/cert.pem");
    add(pq, "dds.sec.auth.builtin.PKI-DH.private_key", dir + "/key.pem");
    add(pq, "dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
    if (mode == "access") {
      add(pq, "dds.sec.access.plugin", "builtin.Access-Permissions");
      add(pq, "dds.sec.access.builtin.Access-Permissions.permissions_ca",
          dir + "/permissions_ca.cert.pem");
      add(pq, "dds.sec.access.builtin.Access-Permissions.governance", dir + "/governance.p7s");
      add(pq, "dds.sec.access.builtin.Access-Permissions.permissions", dir + "/permissions.p7s");
    }
  }
  Seen seen;
  auto* participant = DomainParticipantFactory::get_instance()->create_participant(
      domain, pq, &seen, StatusMask::all());
  if (participant == nullptr) {
    std::printf("intruder: no participant\n");
    return 0;
  }
  seen.self = participant;
  TypeSupport type(new harc::MessageTraits<harc_msgs::msg::SteeringTorque>::PubSubType());
  type.register_type(participant);
  auto* topic = participant->create_topic("rt/walker/wheels/torque_cmd", type.get_type_name(),
                                          TOPIC_QOS_DEFAULT);
  auto* publisher = participant->create_publisher(PUBLISHER_QOS_DEFAULT);
  DataWriterQos wq = DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = RELIABLE_RELIABILITY_QOS;
  DataWriter* writer =
      topic && publisher ? publisher->create_datawriter(topic, wq, &seen) : nullptr;
  int sent = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  harc_msgs::msg::SteeringTorque cmd;
  while (std::chrono::steady_clock::now() < end) {
    if (writer != nullptr) {
      cmd.seq(777000 + static_cast<uint32_t>(sent));  // the witness looks for 777xxx
      cmd.tau_right(0.5);
      cmd.tau_left(0.5);
      if (writer->write(&cmd)) ++sent;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::printf(
      "intruder: participants %d publications %d subscriptions %d matched %d writer %s sent %d\n",
      seen.participants.load(), seen.publications.load(), seen.subscriptions.load(),
      seen.matched.load(), writer ? "yes" : "no", sent);
  std::fflush(stdout);
  participant->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant);
  return 0;
}
