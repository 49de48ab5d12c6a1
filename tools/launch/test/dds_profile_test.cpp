#include "harc/launch/dds_profile.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <atomic>
#include <string>

namespace harc::launch {
namespace {

using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastdds::dds::DomainParticipantQos;
using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
using ::testing::HasSubstr;

Deployment two_host(const std::string& discovery) {
  return parse_deployment(
      "domain_id: 5\n"
      "discovery: " +
      discovery +
      "\n"
      "hosts: {nuc: {address: 10.77.0.1}, bbb: {address: 10.77.0.2}}\n"
      "processes:\n"
      " - {name: a, host: nuc, command: [x]}\n"
      " - {name: b, host: nuc, command: [x]}\n"
      " - {name: c, host: bbb, command: [x]}\n");
}

// Loads the XML through Fast DDS itself and returns the participant QoS it defines, so
// the test checks what Fast DDS will do, not what the text looks like.
DomainParticipantQos load(const std::string& xml) {
  static std::atomic<int> n{0};
  // Each load registers the profile name; rename per call so loads do not collide.
  // (transport ids and the profile name are global in Fast DDS's XML manager).
  std::string renamed = xml;
  const std::string prefix = "t" + std::to_string(n++) + "_";
  for (std::size_t at; (at = renamed.find("harc_")) != std::string::npos;)
    renamed.replace(at, 5, prefix);
  const std::string name = prefix + "participant";
  auto* f = DomainParticipantFactory::get_instance();
  EXPECT_EQ(f->load_XML_profiles_string(renamed.c_str(), renamed.size()),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      << renamed;
  DomainParticipantQos qos;
  EXPECT_EQ(f->get_participant_qos_from_profile(name, qos),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  return qos;
}

TEST(DdsProfile, UnicastListsEveryHostWithExplicitPortsAndBindsOwnAddress) {
  const auto d = two_host("unicast");
  const int range = initial_peers_range(d);
  EXPECT_EQ(range, 3 + 4);  // --all may run all three here, plus tools
  const auto qos = load(dds_profile_xml(d, "bbb"));
  const auto& b = qos.wire_protocol().builtin;
  EXPECT_EQ(b.initialPeersList.size(), static_cast<std::size_t>(2 * range));
  bool saw_nuc_first = false, saw_bbb_last = false;
  for (const auto& l : b.initialPeersList) {
    const auto ip = eprosima::fastrtps::rtps::IPLocator::toIPv4string(l);
    if (ip == "10.77.0.1" && l.port == 7400u + 250 * 5 + 10) saw_nuc_first = true;
    if (ip == "10.77.0.2" && l.port == 7400u + 250 * 5 + 10 + 2 * (range - 1)) saw_bbb_last = true;
  }
  EXPECT_TRUE(saw_nuc_first);
  EXPECT_TRUE(saw_bbb_last);
  ASSERT_EQ(b.metatrafficUnicastLocatorList.size(), 1u);
  EXPECT_EQ(
      eprosima::fastrtps::rtps::IPLocator::toIPv4string(*b.metatrafficUnicastLocatorList.begin()),
      "10.77.0.2");
  EXPECT_TRUE(b.metatrafficMulticastLocatorList.empty());
  EXPECT_EQ(b.discovery_config.leaseDuration.seconds, 10);
  EXPECT_EQ(b.discovery_config.leaseDuration_announcementperiod.seconds, 2);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  EXPECT_EQ(qos.transport().user_transports.size(), 2u);
}

TEST(DdsProfile, SharedMemoryCanBeTurnedOff) {
  const auto qos = load(dds_profile_xml(two_host("{mode: unicast, shared_memory: false}"), "nuc"));
  EXPECT_EQ(qos.transport().user_transports.size(), 1u);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
}

TEST(DdsProfile, AllLocalUnicastUsesLoopbackOnly) {
  const auto qos = load(dds_profile_xml(two_host("unicast"), ""));
  for (const auto& l : qos.wire_protocol().builtin.initialPeersList) {
    EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(l), "127.0.0.1");
  }
}

TEST(DdsProfile, MulticastSetsOnlyTheLease) {
  const auto d = two_host("{mode: multicast, lease_duration_s: 4.5, announcement_period_s: 1}");
  const auto qos = load(dds_profile_xml(d, "nuc"));
  const auto& b = qos.wire_protocol().builtin;
  EXPECT_TRUE(b.initialPeersList.empty());
  EXPECT_TRUE(b.metatrafficUnicastLocatorList.empty());
  EXPECT_EQ(b.discovery_config.discoveryProtocol, DiscoveryProtocol_t::SIMPLE);
  EXPECT_EQ(b.discovery_config.leaseDuration.seconds, 4);
  EXPECT_EQ(b.discovery_config.leaseDuration.nanosec, 500000000u);
}

TEST(DdsProfile, ServerModeMakesClientsOfTheServerHost) {
  const auto d = two_host("{mode: server, host: nuc, port: 11900, id: 3}");
  const auto qos = load(dds_profile_xml(d, "bbb"));
  const auto& dc = qos.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(dc.discoveryProtocol, DiscoveryProtocol_t::CLIENT);
  ASSERT_EQ(dc.m_DiscoveryServers.size(), 1u);
  const auto& server = dc.m_DiscoveryServers.front();
  std::ostringstream prefix;
  prefix << server.guidPrefix;
  EXPECT_EQ(prefix.str(), "44.53.03.5f.45.50.52.4f.53.49.4d.41");
  const auto& loc = *server.metatrafficUnicastLocatorList.begin();
  EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(loc), "10.77.0.1");
  EXPECT_EQ(loc.port, 11900u);
  // Only the server host runs the server.
  EXPECT_TRUE(server_command(d, "bbb").empty());
  EXPECT_EQ(server_command(d, "nuc"), (std::vector<std::string>{"fast-discovery-server", "-i", "3",
                                                                "-l", "10.77.0.1", "-p", "11900"}));
}

TEST(DdsProfile, UnknownHostThrows) {
  EXPECT_THROW(dds_profile_xml(two_host("unicast"), "nope"), DeploymentError);
}

}  // namespace
}  // namespace harc::launch
