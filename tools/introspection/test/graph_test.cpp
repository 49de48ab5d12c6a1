#include "harc/introspection/graph.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace harc::introspection {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using R = QosSummary::Reliability;
using D = QosSummary::Durability;

Endpoint ep(const std::string& guid, const std::string& part, bool writer, const std::string& topic,
            const std::string& type = "std_msgs::msg::dds_::String_") {
  Endpoint e;
  e.guid = guid;
  e.participant_guid = part;
  e.is_writer = writer;
  e.topic = topic;
  e.type_name = type;
  return e;
}

TEST(Qos, CompatiblePairsHaveNoReasons) {
  QosSummary w, r;
  w.reliability = R::kReliable;
  w.durability = D::kTransientLocal;
  EXPECT_TRUE(qos_incompatibilities(w, r).empty());  // stronger offer than request
}

TEST(Qos, EachBrokenPolicyIsNamedWithBothValues) {
  QosSummary w, r;
  r.reliability = R::kReliable;
  r.durability = D::kTransientLocal;
  r.deadline_s = 0.02;
  w.deadline_s = 0.1;
  r.partitions = {"lab"};
  const auto why = qos_incompatibilities(w, r);
  ASSERT_EQ(why.size(), 4u);
  EXPECT_EQ(why[0], "reliability: writer offers best_effort, reader requests reliable");
  EXPECT_THAT(why[1],
              HasSubstr("durability: writer offers volatile, reader requests transient_local"));
  EXPECT_EQ(why[2], "deadline: writer offers a period of 0.1 s, reader requests at most 0.02 s");
  EXPECT_THAT(why[3], HasSubstr("partition"));
}

TEST(Qos, DescribeIsReadable) {
  QosSummary q;
  q.reliability = R::kReliable;
  q.deadline_s = 0.02;
  EXPECT_EQ(q.describe(), "reliable, volatile, deadline 0.02 s, liveliness automatic");
}

TEST(Graph, TopicsCountEndpointsAndHosts) {
  Graph g;
  g.upsert_participant({"p1", "walker", "nuc", "walker", 10, {"walker_arbitration"}, false});
  g.upsert_participant({"p2", "can", "bbb", "can", 11, {"can_bridge"}, false});
  g.upsert_endpoint(ep("w1", "p1", true, "rt/walker/odom"));
  g.upsert_endpoint(ep("r1", "p2", false, "rt/walker/odom"));
  g.upsert_endpoint(ep("r2", "p1", false, "rt/walker/odom"));
  g.upsert_endpoint(ep("s1", "p2", false, "rq/can_bridge/enableRequest"));
  auto t = g.topics();
  ASSERT_EQ(t.size(), 1u);  // services hidden by default
  EXPECT_EQ(t[0].publishers, 1);
  EXPECT_EQ(t[0].subscribers, 2);
  EXPECT_THAT(t[0].hosts, ElementsAre("bbb", "nuc"));
  EXPECT_EQ(g.topics(true).size(), 2u);
  g.remove_participant("p2");
  t = g.topics();
  EXPECT_EQ(t[0].subscribers, 1);
  EXPECT_THAT(t[0].hosts, ElementsAre("nuc"));
  EXPECT_EQ(g.participant("p2"), nullptr);
}

TEST(Graph, IncompatibilitiesIncludeTypeMismatch) {
  Graph g;
  auto w = ep("w", "p", true, "rt/x", "a::msg::dds_::A_");
  auto r = ep("r", "p", false, "rt/x", "a::msg::dds_::B_");
  r.qos.reliability = R::kReliable;
  g.upsert_endpoint(w);
  g.upsert_endpoint(r);
  g.upsert_endpoint(ep("r2", "p", false, "rt/x", "a::msg::dds_::A_"));
  const auto bad = g.incompatibilities("rt/x");
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(bad[0].reader.guid, "r");
  ASSERT_EQ(bad[0].reasons.size(), 2u);
  EXPECT_THAT(bad[0].reasons[0], HasSubstr("type: writer publishes a::msg::dds_::A_"));
  EXPECT_EQ(g.host_of(w), "?");
}

TEST(ClosestNames, SuggestsNearAndContainingNames) {
  const std::vector<std::string> names = {"/walker/odom", "/walker/goal", "/can/devices",
                                          "/ur/status"};
  EXPECT_THAT(closest_names("/walker/odm", names), ElementsAre("/walker/odom", "/walker/goal"));
  EXPECT_THAT(closest_names("devices", names), ElementsAre("/can/devices"));
  EXPECT_TRUE(closest_names("/completely/different/thing", names).empty());
}

}  // namespace
}  // namespace harc::introspection

namespace harc::introspection {
namespace {

TEST(Graph, ServicesComeFromTheirRequestTopics) {
  Graph g;
  auto server = ep("s1", "p1", false, "rq/can_bridge/enableRequest");
  server.type_name = "std_srvs::srv::dds_::Trigger_Request_";
  g.upsert_endpoint(server);
  auto client = ep("c1", "p2", true, "rq/can_bridge/enableRequest");
  client.type_name = "std_srvs::srv::dds_::Trigger_Request_";
  g.upsert_endpoint(client);
  g.upsert_endpoint(ep("r1", "p1", true, "rr/can_bridge/enableReply"));  // not a request topic
  g.upsert_endpoint(ep("x1", "p1", false, "rq/Request"));                // no name
  g.upsert_endpoint(ep("t1", "p1", true, "rt/chatter"));
  const auto services = g.services();
  ASSERT_EQ(services.size(), 1u);
  EXPECT_EQ(services[0].name, "/can_bridge/enable");
  EXPECT_EQ(services[0].servers, 1);
  EXPECT_EQ(services[0].clients, 1);
  EXPECT_EQ(services[0].request_types,
            std::vector<std::string>{"std_srvs::srv::dds_::Trigger_Request_"});
}

}  // namespace
}  // namespace harc::introspection
