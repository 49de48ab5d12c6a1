// skeleton_player + skeleton_forecaster in one process over real DDS: forecasts arrive at the
// player's 30 Hz, carry K hypotheses whose probabilities sum to 1, and bad skeletons are
// rejected without a forecast while the component keeps running.
#include <harc/msg/skeleton.hpp>
#include <harc/runtime/testing.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <mutex>
#include <vector>

namespace harc {
namespace {

using testing::Probe;

struct Received {
  std::mutex m;
  std::vector<harc_msgs::msg::SkeletonForecast> msgs;
  std::size_t size() {
    std::lock_guard<std::mutex> l(m);
    return msgs.size();
  }
};

double stamp(const harc_msgs::msg::SkeletonForecast& f) {
  return f.header().stamp().sec() + 1e-9 * f.header().stamp().nanosec();
}

TEST(SkeletonIntegration, PlayerAndForecasterForecastAt30HzWithKHypotheses) {
  // knn_guarded is the component's default: the lookup plus the damped-velocity fallback (K = 2)
  for (const std::string method : {"gmm", "constant_velocity", "knn_guarded"}) {
    SCOPED_TRACE(method);
    Context ctx(testing::test_context_options());
    ParameterOverrides params;
    add_parameter_override("skeleton_forecaster.method:=" + method, params);
    add_parameter_override("skeleton_player.seconds:=10", params);
    Container c(ctx, params);
    c.add("skeleton_player");
    Component& forecaster = c.add("skeleton_forecaster");
    auto& probe = c.add_as<Probe>("probe");
    Received rx;
    probe.create_subscription<harc_msgs::msg::SkeletonForecast>(
        "/human/skeleton_forecast", qos::sensor(50),
        [&](const harc_msgs::msg::SkeletonForecast& f) {
          std::lock_guard<std::mutex> l(rx.m);
          rx.msgs.push_back(f);
        });
    c.start();
    ASSERT_TRUE(c.spin_until([&] { return rx.size() >= 45; }, 30s))
        << "got " << rx.size() << " forecasts";
    c.stop();
    std::lock_guard<std::mutex> l(rx.m);
    const std::size_t expected_k = method == "gmm" ? 3u : method == "knn_guarded" ? 2u : 1u;
    for (const auto& f : rx.msgs) {
      ASSERT_EQ(f.frames(), 60u);
      ASSERT_EQ(f.joint_count(), 25u);
      EXPECT_EQ(f.method(), method);
      ASSERT_EQ(f.hypotheses().size(), expected_k);
      double sum = 0, prev = 2.0;
      for (const auto& h : f.hypotheses()) {
        ASSERT_EQ(h.positions().size(), 60u * 25u * 3u);
        for (float v : h.positions()) ASSERT_TRUE(std::isfinite(v));
        EXPECT_LE(h.probability(), prev);
        prev = h.probability();
        sum += h.probability();
      }
      EXPECT_NEAR(sum, 1.0, 1e-9);
    }
    // one forecast per skeleton frame: the stamps advance by the 30 Hz frame period
    const double span = stamp(rx.msgs.back()) - stamp(rx.msgs.front());
    const double rate = static_cast<double>(rx.msgs.size() - 1) / span;
    EXPECT_GT(rate, 24.0);
    EXPECT_LT(rate, 36.0);
    EXPECT_GE(forecaster.counters()["forecasts"], 45);
    EXPECT_EQ(forecaster.counters()["rejected"], 0);
  }
}

TEST(SkeletonIntegration, BadSkeletonsAreRejectedAndNothingIsPublished) {
  Context ctx(testing::test_context_options());
  ParameterOverrides params;
  add_parameter_override("skeleton_forecaster.method:=zero_velocity", params);
  Container c(ctx, params);
  Component& forecaster = c.add("skeleton_forecaster");
  auto& probe = c.add_as<Probe>("probe");
  Received rx;
  probe.create_subscription<harc_msgs::msg::SkeletonForecast>(
      "/human/skeleton_forecast", qos::sensor(50), [&](const harc_msgs::msg::SkeletonForecast& f) {
        std::lock_guard<std::mutex> l(rx.m);
        rx.msgs.push_back(f);
      });
  auto pub = probe.create_publisher<harc_msgs::msg::Skeleton>("/human/skeleton", qos::sensor());
  c.activate();
  ASSERT_TRUE(c.spin_until([&] { return pub.matched_count() >= 1; }, 10s));
  auto skeleton = [](int i, int joints, bool nan) {
    harc_msgs::msg::Skeleton s;
    const double t = 100.0 + i / 30.0;
    s.header().stamp().sec(static_cast<int32_t>(t));
    s.header().stamp().nanosec(static_cast<uint32_t>((t - std::floor(t)) * 1e9));
    s.tracked(true);
    for (int j = 0; j < joints; ++j) {
      harc_msgs::msg::Joint jt;
      jt.position().x(0.01 * j + 0.001 * i);
      jt.position().y(nan && j == 7 ? std::nan("") : 0.2);
      jt.position().z(1.0);
      jt.tracking(2);
      s.joints().push_back(jt);
    }
    return s;
  };
  // 20 frames, each with a NaN joint or 32 joints: all rejected, nothing published
  for (int i = 0; i < 20; ++i) {
    pub.publish(skeleton(i, i % 2 ? 32 : 25, i % 2 == 0));
    c.spin_until([&] { return forecaster.counters()["rejected"] > i; }, 2s);
  }
  EXPECT_EQ(forecaster.counters()["rejected"], 20);
  // then good frames: it forecasts again
  for (int i = 20; i < 40; ++i) {
    pub.publish(skeleton(i, 25, false));
    c.spin_until(
        [&] {
          return forecaster.counters()["warming_up"] + forecaster.counters()["forecasts"] > i - 20;
        },
        2s);
  }
  ASSERT_TRUE(c.spin_until([&] { return rx.size() >= 5; }, 5s));
  std::lock_guard<std::mutex> l(rx.m);
  for (const auto& f : rx.msgs)
    EXPECT_GE(f.header().stamp().sec() + 1e-9 * f.header().stamp().nanosec(),
              100.0 + 31 / 30.0 - 1e-6);
}

}  // namespace
}  // namespace harc
