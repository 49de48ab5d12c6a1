// What `harc security policy` grants comes from here: a component built declare-only records
// every topic it would use, runs past its own listing-mode return, and opens nothing.
#include <harc/base/check.hpp>
#include <harc/msg/common.hpp>
#include <harc/runtime/container.hpp>
#include <harc/runtime/testing.hpp>

#include <gtest/gtest.h>

#include <algorithm>

namespace harc {
namespace {

class Declarer final : public Component {
 public:
  explicit Declarer(ComponentContext& ctx) : Component(ctx) {
    const auto topic = declare_parameter<std::string>("topic", "/out", "published topic");
    if (listing_only()) return;  // as real components do before loading their files
    create_publisher<std_msgs::msg::String>(topic, qos::reliable());
    create_subscription<std_msgs::msg::String>("~/in", qos::reliable(),
                                               [](const std_msgs::msg::String&) {});
    create_service<std_srvs::srv::Trigger>("~/reset", [](const std_srvs::srv::Trigger::Request&) {
      return std_srvs::srv::Trigger::Response{};
    });
    create_client<std_srvs::srv::Trigger>("/other/enable");
  }
};
HARC_REGISTER_COMPONENT(Declarer, "test_declarer")

bool has(const std::vector<DeclaredEndpoint>& v, DeclaredEndpoint::Direction d,
         const std::string& topic) {
  return std::any_of(v.begin(), v.end(),
                     [&](const auto& e) { return e.direction == d && e.dds_topic == topic; });
}

TEST(DeclaredEndpoints, EveryTopicOfTheConstructorWithParameterOverrides) {
  Context context(testing::test_context_options());
  ParameterOverrides overrides;
  add_parameter_override("d.topic:=/renamed", overrides);
  const auto e = declared_endpoints(context, "test_declarer", "d", overrides);
  using D = DeclaredEndpoint::Direction;
  EXPECT_TRUE(has(e, D::kPublish, "rt/renamed"));
  EXPECT_FALSE(has(e, D::kPublish, "rt/out"));
  EXPECT_TRUE(has(e, D::kSubscribe, "rt/d/in"));
  EXPECT_TRUE(has(e, D::kSubscribe, "rq/d/resetRequest"));
  EXPECT_TRUE(has(e, D::kPublish, "rr/d/resetReply"));
  EXPECT_TRUE(has(e, D::kPublish, "rq/other/enableRequest"));
  EXPECT_TRUE(has(e, D::kSubscribe, "rr/other/enableReply"));
  EXPECT_TRUE(has(e, D::kPublish, "rt/harc/health"));
  EXPECT_TRUE(has(e, D::kSubscribe, "rq/d/get_parametersRequest"));
  EXPECT_THROW(declared_endpoints(context, "no_such_component", "x", {}), ConfigError);
  EXPECT_THROW(declared_endpoints(context, "test_declarer", "d",
                                  [] {
                                    ParameterOverrides o;
                                    add_parameter_override("d.nope:=1", o);
                                    return o;
                                  }()),
               ConfigError);
}

}  // namespace
}  // namespace harc
