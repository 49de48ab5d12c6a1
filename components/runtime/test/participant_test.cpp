// The one participant builder: transports, environment, profiles, discovery and TypeLookup
// settings as the created participant reports them.
#include <harc/base/check.hpp>
#include <harc/runtime/participant.hpp>
#include <harc/runtime/testing.hpp>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>

namespace harc {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastdds::rtps::SharedMemTransportDescriptor;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;

struct Deleter {
  void operator()(fdds::DomainParticipant* p) const {
    p->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
  }
};
using ParticipantPtr = std::unique_ptr<fdds::DomainParticipant, Deleter>;

ParticipantOptions options() {
  ParticipantOptions o;
  o.domain_id = testing::unique_domain_id();
  o.name = "participant_test";
  return o;
}

/// The segment sizes of the participant's SHM transports.
std::vector<uint32_t> shm_segments(const fdds::DomainParticipantQos& q) {
  std::vector<uint32_t> out;
  for (const auto& t : q.transport().user_transports) {
    if (auto shm = std::dynamic_pointer_cast<SharedMemTransportDescriptor>(t))
      out.push_back(shm->segment_size());
  }
  return out;
}

TEST(Participant, OwnTransportsDiscoveryTimingPropertiesAndUserData) {
  unsetenv("HARC_SHM_SEGMENT_KIB");
  auto o = options();
  o.properties = {{"harc.host", "here"}, {"harc.tool", "1"}};
  o.type_lookup.client = true;
  const ParticipantPtr p(create_participant(o));
  const auto q = p->get_qos();
  EXPECT_EQ(q.name().to_string(), "participant_test");
  EXPECT_FALSE(q.transport().use_builtin_transports);
  ASSERT_EQ(q.transport().user_transports.size(), 2u);
  EXPECT_TRUE(
      std::dynamic_pointer_cast<SharedMemTransportDescriptor>(q.transport().user_transports[0]));
  EXPECT_TRUE(
      std::dynamic_pointer_cast<UDPv4TransportDescriptor>(q.transport().user_transports[1]));
  EXPECT_EQ(shm_segments(q), std::vector<uint32_t>{8u << 20});
  const auto& disc = q.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(disc.leaseDuration, eprosima::fastrtps::Duration_t(10, 0));
  EXPECT_EQ(disc.leaseDuration_announcementperiod, eprosima::fastrtps::Duration_t(2, 0));
  EXPECT_TRUE(q.wire_protocol().builtin.typelookup_config.use_server);
  EXPECT_TRUE(q.wire_protocol().builtin.typelookup_config.use_client);
  std::map<std::string, std::string> props;
  for (const auto& prop : q.properties().properties()) {
    if (prop.name().rfind("harc.", 0) != 0) continue;  // Fast DDS adds its own
    EXPECT_TRUE(prop.propagate()) << prop.name();
    props[prop.name()] = prop.value();
  }
  EXPECT_EQ(props["harc.host"], "here");
  EXPECT_EQ(props["harc.tool"], "1");
  const auto& ud = q.user_data().data_vec();
  EXPECT_EQ(std::string(ud.begin(), ud.end()), "enclave=/;");
}

TEST(Participant, SegmentFromOptionThenEnvironment) {
  setenv("HARC_SHM_SEGMENT_KIB", "1024", 1);
  {
    const ParticipantPtr p(create_participant(options()));
    EXPECT_EQ(shm_segments(p->get_qos()), std::vector<uint32_t>{1u << 20});
  }
  auto o = options();
  o.shm_segment_bytes = size_t{2} << 20;  // explicit wins
  {
    const ParticipantPtr p(create_participant(o));
    EXPECT_EQ(shm_segments(p->get_qos()), std::vector<uint32_t>{2u << 20});
  }
  setenv("HARC_SHM_SEGMENT_KIB", "lots", 1);
  EXPECT_THROW(create_participant(options()), ConfigError);
  unsetenv("HARC_SHM_SEGMENT_KIB");
}

TEST(Participant, BadDomainAndProfileAreConfigErrorsNamingThem) {
  auto o = options();
  o.domain_id = 233;
  EXPECT_THROW(create_participant(o), ConfigError);
  o = options();
  o.profile_file = "/nonexistent/harc-profile.xml";
  try {
    create_participant(o);
    ADD_FAILURE() << "accepted a missing profile file";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/harc-profile.xml"), std::string::npos)
        << e.what();
  }
}

// A profile's SHM transport keeps the profile's settings but takes $HARC_SHM_SEGMENT_KIB.
TEST(Participant, ProfileDecidesTransportsEnvironmentSizesItsSegment) {
  const std::string file = "/tmp/harc_participant_test_" + std::to_string(getpid()) + ".xml";
  {
    std::ofstream out(file);
    out << R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor><transport_id>shm_t</transport_id><type>SHM</type>
        <segment_size>262144</segment_size></transport_descriptor>
    </transport_descriptors>
    <participant profile_name="harc_participant_test">
      <rtps>
        <userTransports><transport_id>shm_t</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
)";
  }
  auto o = options();
  o.profile_file = file;
  o.participant_profile = "harc_participant_test";
  unsetenv("HARC_SHM_SEGMENT_KIB");
  {
    const ParticipantPtr p(create_participant(o));
    EXPECT_EQ(shm_segments(p->get_qos()), std::vector<uint32_t>{256u << 10});
    EXPECT_EQ(p->get_qos().transport().user_transports.size(), 1u);
  }
  setenv("HARC_SHM_SEGMENT_KIB", "512", 1);
  {
    const ParticipantPtr p(create_participant(o));
    EXPECT_EQ(shm_segments(p->get_qos()), std::vector<uint32_t>{512u << 10});
  }
  unsetenv("HARC_SHM_SEGMENT_KIB");
  o.participant_profile = "no_such_profile";
  EXPECT_THROW(create_participant(o), ConfigError);
  std::remove(file.c_str());
}

}  // namespace
}  // namespace harc
