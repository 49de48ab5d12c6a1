// The tool session on the runtime's participant builder: it honours the same environment
// and reports the same errors as a harc process.
#include "harc/introspection/session.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <gtest/gtest.h>
#include <harc/runtime/error.hpp>
#include <harc/runtime/testing.hpp>

#include <cstdlib>
#include <map>

namespace harc::introspection {
namespace {

using eprosima::fastdds::rtps::SharedMemTransportDescriptor;

SessionOptions options(const std::string& name) {
  SessionOptions o;
  o.domain_id = harc::testing::unique_domain_id();
  o.tool_name = name;
  return o;
}

std::vector<uint32_t> shm_segments(Session& s) {
  std::vector<uint32_t> out;
  for (const auto& t : s.participant()->get_qos().transport().user_transports) {
    if (auto shm = std::dynamic_pointer_cast<SharedMemTransportDescriptor>(t)) out.push_back(shm->segment_size());
  }
  return out;
}

TEST(Session, HonoursShmSegmentEnvironmentAndMarksItselfATool) {
  unsetenv("HARC_DDS_PROFILE");
  setenv("HARC_SHM_SEGMENT_KIB", "1024", 1);
  {
    Session s(options("harc session_test"));
    EXPECT_EQ(shm_segments(s), std::vector<uint32_t>{1u << 20});
    std::map<std::string, std::string> props;
    for (const auto& p : s.participant()->get_qos().properties().properties()) props[p.name()] = p.value();
    EXPECT_EQ(props["harc.tool"], "1");
    EXPECT_EQ(props["harc.process"], "harc session_test");
    EXPECT_TRUE(s.participant()->get_qos().wire_protocol().builtin.typelookup_config.use_client);
  }
  setenv("HARC_SHM_SEGMENT_KIB", "16", 1);   // below 64 KiB: refused, as by harc run
  EXPECT_THROW(Session s(options("harc session_test")), ConfigError);
  unsetenv("HARC_SHM_SEGMENT_KIB");
  {
    Session s(options("harc session_test"));
    EXPECT_EQ(shm_segments(s), std::vector<uint32_t>{8u << 20});   // as a harc process
  }
}

TEST(Session, BadProfileIsAConfigErrorNamingTheFile) {
  auto o = options("harc session_test");
  o.profile_file = "/nonexistent/tool-profile.xml";
  try {
    Session s(o);
    ADD_FAILURE() << "accepted a missing profile";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/tool-profile.xml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace harc::introspection
