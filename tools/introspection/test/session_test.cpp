// The tool session on the runtime's participant builder and QoS mapping: it honours the
// same environment as a harc process, and what discovery reports of an endpoint created
// with a preset is that preset's summary.
#include "harc/introspection/session.hpp"

#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <harc/base/check.hpp>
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
    if (auto shm = std::dynamic_pointer_cast<SharedMemTransportDescriptor>(t))
      out.push_back(shm->segment_size());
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
    for (const auto& p : s.participant()->get_qos().properties().properties())
      props[p.name()] = p.value();
    EXPECT_EQ(props["harc.tool"], "1");
    EXPECT_EQ(props["harc.process"], "harc session_test");
    EXPECT_TRUE(s.participant()->get_qos().wire_protocol().builtin.typelookup_config.use_client);
  }
  setenv("HARC_SHM_SEGMENT_KIB", "16", 1);  // below 64 KiB: refused, as by harc run
  EXPECT_THROW(Session s(options("harc session_test")), ConfigError);
  unsetenv("HARC_SHM_SEGMENT_KIB");
  {
    Session s(options("harc session_test"));
    EXPECT_EQ(shm_segments(s), std::vector<uint32_t>{8u << 20});  // as a harc process
  }
}

TEST(Session, BadProfileIsAConfigErrorNamingTheFile) {
  auto o = options("harc session_test");
  o.profile_file = "/nonexistent/tool-profile.xml";
  try {
    Session s(o);
    ADD_FAILURE() << "accepted a missing profile";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/tool-profile.xml"), std::string::npos)
        << e.what();
  }
}

void expect_same(const QosSummary& got, const QosSummary& want, const std::string& what) {
  EXPECT_EQ(got.reliability, want.reliability) << what;
  EXPECT_EQ(got.durability, want.durability) << what;
  EXPECT_EQ(got.liveliness, want.liveliness) << what;
  EXPECT_DOUBLE_EQ(got.deadline_s, want.deadline_s) << what;
  EXPECT_DOUBLE_EQ(got.liveliness_lease_s, want.liveliness_lease_s) << what;
  EXPECT_EQ(got.exclusive_ownership, want.exclusive_ownership) << what;
  EXPECT_EQ(got.partitions, want.partitions) << what;
  EXPECT_EQ(got.describe(), want.describe()) << what;
}

TEST(Session, DiscoveredQosOfEachPresetIsThePresetsSummary) {
  const std::map<std::string, Qos> presets = {
      {"sensor", qos::sensor()},          {"reliable", qos::reliable()},
      {"latched", qos::latched()},        {"control_20ms", qos::control(20ms)},
      {"control_2ms", qos::control(2ms)},  // lease max(2 ms, 10 ms): the preset's rule
  };
  const std::string type = "std_msgs::msg::dds_::String_";
  auto o = options("harc session_test endpoints");
  Session endpoints(o);
  o.tool_name = "harc session_test observer";
  Session observer(o);
  std::vector<std::unique_ptr<Session::Publication>> pubs;
  std::vector<std::unique_ptr<Session::Subscription>> subs;
  for (const auto& [name, q] : presets) {
    pubs.push_back(endpoints.advertise("rt/session_test/" + name, type, q));
    subs.push_back(endpoints.subscribe("rt/session_test/" + name, type, q, [](RawSample&&) {}));
  }
  const auto count = [&](const Graph& g) {
    std::size_t n = 0;
    for (const auto& [name, q] : presets) n += g.endpoints("rt/session_test/" + name).size();
    return n;
  };
  observer.settle(std::chrono::seconds(10),
                  [&](const Graph& g) { return count(g) == 2 * presets.size(); });
  const auto g = observer.graph();
  ASSERT_EQ(count(g), 2 * presets.size());
  for (const auto& [name, q] : presets) {
    for (const auto& e : g.endpoints("rt/session_test/" + name)) {
      expect_same(e.qos, summary_of(q), name + (e.is_writer ? " writer" : " reader"));
    }
  }
  EXPECT_DOUBLE_EQ(summary_of(qos::control(2ms)).liveliness_lease_s, 0.01);
  EXPECT_DOUBLE_EQ(summary_of(qos::control(20ms)).liveliness_lease_s, 0.02);
}

TEST(Session, ReaderQosFollowsTheWriters) {
  Endpoint reliable_latched, best_effort;
  reliable_latched.is_writer = best_effort.is_writer = true;
  reliable_latched.qos = summary_of(qos::latched());
  best_effort.qos = summary_of(qos::sensor());
  const Qos both = reader_qos_for({reliable_latched, best_effort}, 100);
  EXPECT_EQ(both.reliability, Qos::Reliability::kBestEffort);
  EXPECT_EQ(both.durability, Qos::Durability::kVolatile);
  EXPECT_EQ(both.depth, 100);
  const Qos latched = reader_qos_for({reliable_latched}, 7);
  EXPECT_EQ(latched.reliability, Qos::Reliability::kReliable);
  EXPECT_EQ(latched.durability, Qos::Durability::kTransientLocal);
  EXPECT_EQ(latched.depth, 7);
}

}  // namespace
}  // namespace harc::introspection
