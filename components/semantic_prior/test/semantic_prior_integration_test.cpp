// semantic_map_publisher -> semantic_prior -> /semantic/priors in one process over real DDS
// (issue 14): the priors equal what semantic_prior_predict's library call computes for the same
// map and the shipped model; the predict service; a republished map is a counted cache hit; a
// malformed map (topic, service, file) is a clear error and nothing is published for it.
// CI-size: a 64 x 64 corner of the shipped campus map, one inference of ~50 ms per map.
#include <harc/base/error.hpp>
#include <harc/msg/semantic.hpp>
#include <harc/msg/system.hpp>
#include <harc/runtime/testing.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <thread>

#include "harc/semantic_prior/inference.hpp"
#include "harc/semantic_prior/model.hpp"
#include "harc/semantic_prior/semantic_map.hpp"
#include "harc/semantic_prior/semantic_msg.hpp"
#include "test_dir.hpp"

namespace harc::semantic_prior {
namespace {

using harc::testing::Probe;
using namespace std::chrono_literals;

const std::string kModel = std::string(HARC_SEMANTIC_PRIOR_MODEL_DIR) + "/model.pt";
const std::string kCampus =
    std::string(HARC_SEMANTIC_PRIOR_MODEL_DIR) + "/../maps/campus_demo.yaml";

/// The side x side corner of the shipped campus map starting at (row0, col0).
SemanticMap campus_corner(int side, int row0, int col0) {
  const SemanticMap campus = read_semantic_map(kCampus);
  SemanticMap m;
  m.width = m.height = side;
  m.resolution = campus.resolution;
  for (int r = 0; r < side; ++r)
    for (int c = 0; c < side; ++c) m.cells.push_back(campus.at(row0 + r, col0 + c));
  return m;
}

/// What semantic_prior_predict computes for `map` (the same library call; its default stride).
PriorMaps reference_priors(const SemanticMap& map, int stride = 32) {
  const PriorModel model = PriorModel::load(kModel);
  InferenceConfig cfg;
  cfg.stride = stride;
  return predict_map(map, model, cfg);
}

void expect_layers_near(const PriorMaps& got, const PriorMaps& want) {
  ASSERT_EQ(got.occupancy.size(), want.occupancy.size());
  for (std::size_t i = 0; i < want.occupancy.size(); ++i) {
    ASSERT_NEAR(got.occupancy.values[i], want.occupancy.values[i], 1e-6f) << "cell " << i;
    ASSERT_NEAR(got.stop.values[i], want.stop.values[i], 1e-5f) << "cell " << i;
    ASSERT_NEAR(got.speed.values[i], want.speed.values[i], 1e-5f) << "cell " << i;
  }
}

/// Calls the predict service until it answers other than "busy: ... retry" (the server's
/// answer while the map's inference runs); counts the busy answers in `busy`.
std::optional<harc_msgs::srv::Predict::Response> predict_until_answered(
    harc::Client<harc_msgs::srv::Predict>& client, const harc_msgs::srv::Predict::Request& req,
    int* busy = nullptr) {
  const auto end = std::chrono::steady_clock::now() + 60s;
  for (;;) {
    auto rep = client.call(req, 30s);
    if (!rep || rep->success() || rep->message().rfind("busy: ", 0) != 0 ||
        std::chrono::steady_clock::now() > end)
      return rep;
    if (busy != nullptr) ++*busy;
    std::this_thread::sleep_for(20ms);
  }
}

struct PriorsInbox {
  std::mutex m;
  std::vector<harc_msgs::msg::PriorLayers> msgs;
  std::size_t size() {
    std::lock_guard<std::mutex> l(m);
    return msgs.size();
  }
  harc_msgs::msg::PriorLayers last() {
    std::lock_guard<std::mutex> l(m);
    return msgs.back();
  }
};

bool wait_for(const std::function<bool()>& done, Duration timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return done();
}

class SemanticPriorIntegration : public ::testing::Test {
 protected:
  void SetUp() override {
    map_a_ = campus_corner(64, 0, 0);
    map_b_ = campus_corner(64, 96, 128);
    ASSERT_NE(map_a_.cells, map_b_.cells);
    write_semantic_map(map_a_, dir_.file("a.yaml"));
    write_semantic_map(map_b_, dir_.file("b.yaml"));
    map_c_ = campus_corner(96, 32, 32);  // more than one crop a side: the stride matters
    write_semantic_map(map_c_, dir_.file("c.yaml"));
  }
  test::TempDir dir_;
  SemanticMap map_a_, map_b_, map_c_;
};

TEST_F(SemanticPriorIntegration, PriorsArriveAndEqualTheLibraryAndRepublishIsACacheHit) {
  Context ctx(harc::testing::test_context_options());
  ParameterOverrides params;
  add_parameter_override("semantic_map_publisher.map_file:=" + dir_.file("a.yaml"), params);
  Container c(ctx, params);
  Component& publisher = c.add("semantic_map_publisher");
  Component& server = c.add("semantic_prior");
  auto& probe = c.add_as<Probe>("probe");
  PriorsInbox inbox;
  probe.create_subscription<harc_msgs::msg::PriorLayers>("/semantic/priors", qos::latched(),
                                                         [&](const harc_msgs::msg::PriorLayers& m) {
                                                           std::lock_guard<std::mutex> l(inbox.m);
                                                           inbox.msgs.push_back(m);
                                                         });
  auto set_params =
      probe.create_client<harc_msgs::srv::SetParameters>("/semantic_map_publisher/set_parameters");
  auto map_pub =
      probe.create_publisher<harc_msgs::msg::SemanticMap>("/semantic/map", qos::latched());
  c.start();
  ASSERT_TRUE(wait_for([&] { return inbox.size() >= 1; }, 30s));
  std::string why;
  auto got = priors_from_msg(inbox.last(), &why);
  ASSERT_TRUE(got) << why;
  const PriorMaps want_a = reference_priors(map_a_);
  expect_layers_near(*got, want_a);
  EXPECT_EQ(inbox.last().info().width(), 64u);
  EXPECT_EQ(inbox.last().header().frame_id(), "map");
  EXPECT_EQ(server.counters()["inferences"], 1);
  EXPECT_EQ(server.counters()["cache_misses"], 1);
  EXPECT_GT(server.counters()["inference_p50_us"], 0);
  EXPECT_EQ(server.counters()["inference_last_us"], server.counters()["inference_p50_us"]);

  // The same map again, from another publisher: a cache hit, priors republished, no inference.
  ASSERT_TRUE(wait_for([&] { return map_pub.matched_count() >= 1; }, 10s));
  map_pub.publish(map_to_msg(map_a_, probe.now(), "map"));
  ASSERT_TRUE(wait_for([&] { return inbox.size() >= 2; }, 10s));
  EXPECT_EQ(server.counters()["cache_hits"], 1);
  EXPECT_EQ(server.counters()["inferences"], 1);
  got = priors_from_msg(inbox.last(), &why);
  ASSERT_TRUE(got) << why;
  expect_layers_near(*got, want_a);

  // The publisher's map_file changed at run time: the other map, inferred; then back: a hit.
  ASSERT_TRUE(set_params.wait_for_service(10s));
  for (const char* file : {"b.yaml", "a.yaml"}) {
    harc_msgs::srv::SetParameters::Request req;
    harc_msgs::msg::ParameterAssignment a;
    a.name("map_file");
    a.value(dir_.file(file));
    req.assignments().push_back(a);
    const std::size_t before = inbox.size();
    const auto rep = set_params.call(req, 10s);
    ASSERT_TRUE(rep && rep->success()) << (rep ? rep->message() : "no reply");
    ASSERT_TRUE(wait_for([&] { return inbox.size() > before; }, 30s)) << file;
  }
  EXPECT_EQ(publisher.counters()["maps_published"], 3);
  EXPECT_EQ(server.counters()["inferences"], 2);
  EXPECT_EQ(server.counters()["cache_hits"], 2);
  got = priors_from_msg(inbox.last(), &why);
  ASSERT_TRUE(got) << why;
  expect_layers_near(*got, want_a);

  // A malformed file at run time is refused by name; the last good map stays.
  test::write_text(dir_.file("bad.yaml"), "image: missing.png\nresolution: 0.4\n");
  harc_msgs::srv::SetParameters::Request bad;
  harc_msgs::msg::ParameterAssignment a;
  a.name("map_file");
  a.value(dir_.file("bad.yaml"));
  bad.assignments().push_back(a);
  const auto rep = set_params.call(bad, 10s);
  ASSERT_TRUE(rep);
  EXPECT_FALSE(rep->success());
  EXPECT_NE(rep->message().find("bad.yaml:1:1: classes: missing"), std::string::npos)
      << rep->message();
  EXPECT_EQ(publisher.counters()["map_file_refused"], 1);
  EXPECT_EQ(publisher.counters()["maps_published"], 3);
  c.stop();
}

TEST_F(SemanticPriorIntegration, PredictServiceAnswersAndRefusesMalformedMaps) {
  Context ctx(harc::testing::test_context_options());
  Container c(ctx);
  Component& server = c.add("semantic_prior");
  auto& probe = c.add_as<Probe>("probe");
  auto client = probe.create_client<harc_msgs::srv::Predict>("/semantic_prior/predict");
  c.start();
  ASSERT_TRUE(client.wait_for_service(10s));
  harc_msgs::srv::Predict::Request req;
  req.semantic_map(map_to_msg(map_b_, Time(42'000'000'000), "campus"));
  int busy = 0;  // a loaded machine may take longer than predict_wait_s for this one crop
  auto rep = predict_until_answered(client, req, &busy);
  ASSERT_TRUE(rep);
  ASSERT_TRUE(rep->success()) << rep->message();
  EXPECT_EQ(rep->priors().header().frame_id(), "campus");
  EXPECT_EQ(rep->priors().header().stamp().sec(), 42);
  std::string why;
  const auto got = priors_from_msg(rep->priors(), &why);
  ASSERT_TRUE(got) << why;
  expect_layers_near(*got, reference_priors(map_b_));
  // asked again: from the cache (a retry after "busy" may already have been a cache hit)
  const auto hits_before = server.counters()["cache_hits"];
  EXPECT_LE(hits_before, busy > 0 ? 1 : 0);
  rep = client.call(req, 30s);
  ASSERT_TRUE(rep && rep->success());
  EXPECT_EQ(server.counters()["cache_hits"], hits_before + 1);
  EXPECT_EQ(server.counters()["inferences"], 1);

  harc_msgs::srv::Predict::Request bad = req;
  bad.semantic_map().classes()[100] = 200;
  rep = client.call(bad, 30s);
  ASSERT_TRUE(rep);
  EXPECT_FALSE(rep->success());
  EXPECT_NE(rep->message().find("holds class 200"), std::string::npos) << rep->message();
  bad = req;
  bad.semantic_map().classes().resize(10);
  rep = client.call(bad, 30s);
  ASSERT_TRUE(rep);
  EXPECT_FALSE(rep->success());
  EXPECT_NE(rep->message().find("class layer holds 10 cells"), std::string::npos) << rep->message();
  EXPECT_EQ(server.counters()["predict_refused"], 2);
  EXPECT_EQ(server.counters()["predict_busy"], busy);
  EXPECT_EQ(server.counters()["predict_requests"], 4 + busy);
  c.stop();
}

// A predict request for a map not cached does not hold the executor for its inference: with
// predict_wait_s 0 it is answered "busy: ... retry" at once (the old server waited for the
// priors), the executor goes on serving (a malformed request is answered meanwhile), and the
// retries join the one inference instead of starting others; the priors are the library's.
TEST_F(SemanticPriorIntegration, PredictAnswersBusyInsteadOfWaitingForTheInference) {
  Context ctx(harc::testing::test_context_options());
  ParameterOverrides params;
  add_parameter_override("semantic_prior.predict_wait_s:=0", params);
  Container c(ctx, params);
  Component& server = c.add("semantic_prior");
  auto& probe = c.add_as<Probe>("probe");
  auto client = probe.create_client<harc_msgs::srv::Predict>("/semantic_prior/predict");
  c.start();
  ASSERT_TRUE(client.wait_for_service(10s));
  const SemanticMap map = campus_corner(128, 0, 0);  // 9 crops at stride 32
  harc_msgs::srv::Predict::Request req;
  req.semantic_map(map_to_msg(map, Time(7'000'000'000), "campus"));
  auto rep = client.call(req, 30s);
  ASSERT_TRUE(rep);
  EXPECT_FALSE(rep->success());
  EXPECT_EQ(rep->message().rfind("busy: this map's inference is under way", 0), 0u)
      << rep->message();
  harc_msgs::srv::Predict::Request bad = req;
  bad.semantic_map().classes().resize(10);
  const auto bad_rep = client.call(bad, 30s);
  ASSERT_TRUE(bad_rep);
  EXPECT_NE(bad_rep->message().find("class layer holds 10 cells"), std::string::npos);
  int busy = 1;
  rep = predict_until_answered(client, req, &busy);
  ASSERT_TRUE(rep);
  ASSERT_TRUE(rep->success()) << rep->message();
  std::string why;
  const auto got = priors_from_msg(rep->priors(), &why);
  ASSERT_TRUE(got) << why;
  expect_layers_near(*got, reference_priors(map));
  EXPECT_EQ(server.counters()["predict_busy"], busy);
  // booked on the executor after the reply that used it, at the latest
  EXPECT_TRUE(wait_for([&] { return server.counters()["inferences"] >= 1; }, 10s));
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(server.counters()["inferences"], 1);
  EXPECT_EQ(server.counters()["predict_refused"], 1);
  c.stop();
}

TEST_F(SemanticPriorIntegration, MalformedMapOnTheTopicIsCountedAndNothingIsPublished) {
  Context ctx(harc::testing::test_context_options());
  Container c(ctx);
  Component& server = c.add("semantic_prior");
  auto& probe = c.add_as<Probe>("probe");
  PriorsInbox inbox;
  probe.create_subscription<harc_msgs::msg::PriorLayers>("/semantic/priors", qos::latched(),
                                                         [&](const harc_msgs::msg::PriorLayers& m) {
                                                           std::lock_guard<std::mutex> l(inbox.m);
                                                           inbox.msgs.push_back(m);
                                                         });
  auto map_pub =
      probe.create_publisher<harc_msgs::msg::SemanticMap>("/semantic/map", qos::latched());
  c.start();
  ASSERT_TRUE(wait_for([&] { return map_pub.matched_count() >= 1; }, 10s));
  auto bad = map_to_msg(map_a_, probe.now(), "map");
  bad.classes()[7] = 13;
  map_pub.publish(bad);  // latched, keep last 1: one at a time
  ASSERT_TRUE(wait_for([&] { return server.counters()["map_rejected"] >= 1; }, 10s));
  bad = map_to_msg(map_a_, probe.now(), "map");
  bad.info().resolution(-0.4f);
  map_pub.publish(bad);
  ASSERT_TRUE(wait_for([&] { return server.counters()["map_rejected"] >= 2; }, 10s));
  // a good map still goes through afterwards
  map_pub.publish(map_to_msg(map_a_, probe.now(), "map"));
  ASSERT_TRUE(wait_for([&] { return inbox.size() >= 1; }, 30s));
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(inbox.size(), 1u);
  EXPECT_EQ(server.counters()["map_rejected"], 2);
  EXPECT_EQ(server.counters()["inferences"], 1);
  c.stop();
}

TEST_F(SemanticPriorIntegration, AStrideChangePredictsTheLatestMapAgain) {
  Context ctx(harc::testing::test_context_options());
  ParameterOverrides params;
  add_parameter_override("semantic_map_publisher.map_file:=" + dir_.file("c.yaml"), params);
  Container c(ctx, params);
  c.add("semantic_map_publisher");
  Component& server = c.add("semantic_prior");
  auto& probe = c.add_as<Probe>("probe");
  PriorsInbox inbox;
  probe.create_subscription<harc_msgs::msg::PriorLayers>("/semantic/priors", qos::latched(),
                                                         [&](const harc_msgs::msg::PriorLayers& m) {
                                                           std::lock_guard<std::mutex> l(inbox.m);
                                                           inbox.msgs.push_back(m);
                                                         });
  auto set_params =
      probe.create_client<harc_msgs::srv::SetParameters>("/semantic_prior/set_parameters");
  c.start();
  ASSERT_TRUE(wait_for([&] { return inbox.size() >= 1; }, 30s));
  ASSERT_TRUE(set_params.wait_for_service(10s));
  auto set_stride = [&](const std::string& value) {
    harc_msgs::srv::SetParameters::Request req;
    harc_msgs::msg::ParameterAssignment a;
    a.name("stride");
    a.value(value);
    req.assignments().push_back(a);
    return set_params.call(req, 10s);
  };
  auto rep = set_stride("65");  // over the model's crop of 64
  ASSERT_TRUE(rep);
  EXPECT_FALSE(rep->success());
  EXPECT_NE(rep->message().find("stride 65 > the model's crop 64"), std::string::npos)
      << rep->message();
  rep = set_stride("8");
  ASSERT_TRUE(rep && rep->success()) << (rep ? rep->message() : "no reply");
  ASSERT_TRUE(wait_for([&] { return inbox.size() >= 2; }, 30s));
  std::string why;
  const auto got = priors_from_msg(inbox.last(), &why);
  ASSERT_TRUE(got) << why;
  const PriorMaps want8 = reference_priors(map_c_, 8);
  expect_layers_near(*got, want8);
  // not the stride-32 result: the change took effect
  EXPECT_NE(want8.stop.values, reference_priors(map_c_, 32).stop.values);
  EXPECT_EQ(server.counters()["inferences"], 2);
  c.stop();
}

TEST_F(SemanticPriorIntegration, AMapOverMaxCellsIsRefusedWithItsSize) {
  Context ctx(harc::testing::test_context_options());
  ParameterOverrides params;
  add_parameter_override("semantic_prior.max_cells:=4095", params);
  Container c(ctx, params);
  Component& server = c.add("semantic_prior");
  auto& probe = c.add_as<Probe>("probe");
  auto client = probe.create_client<harc_msgs::srv::Predict>("/semantic_prior/predict");
  c.start();
  ASSERT_TRUE(client.wait_for_service(10s));
  harc_msgs::srv::Predict::Request req;
  req.semantic_map(map_to_msg(map_a_, Time(0), "map"));
  const auto rep = client.call(req, 30s);
  ASSERT_TRUE(rep);
  EXPECT_FALSE(rep->success());
  EXPECT_NE(rep->message().find("64 x 64 = 4096 cells, over max_cells 4095"), std::string::npos)
      << rep->message();
  EXPECT_EQ(server.counters()["inferences"], 0);
  c.stop();
}

TEST_F(SemanticPriorIntegration, AMalformedMapFileIsAStartUpErrorNamingTheFile) {
  test::write_text(dir_.file("broken.yaml"), "image: a.png\nresolution: -1\n");
  Context ctx(harc::testing::test_context_options());
  ParameterOverrides params;
  add_parameter_override("semantic_map_publisher.map_file:=" + dir_.file("broken.yaml"), params);
  Container c(ctx, params);
  try {
    c.add("semantic_map_publisher");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("map_file"), std::string::npos) << e.what();
  }
  ParameterOverrides no_model;
  add_parameter_override("semantic_prior.model_dir:=" + dir_.path(), no_model);
  Container c2(ctx, no_model);
  EXPECT_THROW(c2.add("semantic_prior"), ConfigError);
}

}  // namespace
}  // namespace harc::semantic_prior
