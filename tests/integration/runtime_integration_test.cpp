// Several components in one process over real DDS (intra-process).
#include <harc/msg/common.hpp>
#include <harc/msg/system.hpp>
#include <harc/runtime/testing.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <thread>

namespace harc {
namespace {

using testing::Probe;

TEST(RuntimeIntegration, TalkerAndListenerInOneContainer) {
  Context ctx(testing::test_context_options());
  ParameterOverrides params;
  add_parameter_override("demo_talker.rate_hz:=50", params);
  Container c(ctx, params);
  c.add("demo_talker");
  Component& listener = c.add("demo_listener");
  c.activate();
  ASSERT_TRUE(c.spin_until([&] { return listener.counters()["received"] >= 5; }, 10s));
}

TEST(RuntimeIntegration, ServiceRoundTrip) {
  Context ctx(testing::test_context_options());
  Container c(ctx);
  auto& server = c.add_as<Probe>("server");
  auto& caller = c.add_as<Probe>("caller");
  server.create_service<std_srvs::srv::SetBool>("~/toggle",
                                                [](const std_srvs::srv::SetBool::Request& r) {
                                                  std_srvs::srv::SetBool::Response out;
                                                  out.success(r.data());
                                                  out.message(r.data() ? "on" : "off");
                                                  return out;
                                                });
  c.start();
  auto client = caller.create_client<std_srvs::srv::SetBool>("/server/toggle");
  ASSERT_TRUE(client.wait_for_service(5s));
  for (bool value : {true, false, true}) {
    std_srvs::srv::SetBool::Request req;
    req.data(value);
    const auto reply = client.call(req, 2s);
    ASSERT_TRUE(reply.has_value());
    EXPECT_EQ(reply->success(), value);
    EXPECT_EQ(reply->message(), value ? "on" : "off");
  }
}

TEST(RuntimeIntegration, ParameterServicesValidateOnTheComponent) {
  Context ctx(testing::test_context_options());
  Container c(ctx);
  auto& target = c.add_as<Probe>("target");
  auto& caller = c.add_as<Probe>("caller");
  target.declare_parameter("gain", 1.0, "a gain", range(0, 10).dynamic());
  target.declare_parameter("fixed", 3, "start-up only");
  c.start();
  auto set = caller.create_client<harc_msgs::srv::SetParameters>("/target/set_parameters");
  auto list = caller.create_client<harc_msgs::srv::ListParameters>("/target/list_parameters");
  ASSERT_TRUE(set.wait_for_service(5s));
  ASSERT_TRUE(list.wait_for_service(5s));
  auto assign = [&](const std::string& name, const std::string& value) {
    harc_msgs::srv::SetParameters::Request req;
    harc_msgs::msg::ParameterAssignment a;
    a.name(name);
    a.value(value);
    req.assignments().push_back(a);
    return set.call(req, 2s);
  };
  auto ok = assign("gain", "2.5");
  ASSERT_TRUE(ok.has_value());
  EXPECT_TRUE(ok->success()) << ok->message();
  EXPECT_EQ(std::get<double>(*target.parameters().get("gain")), 2.5);
  auto out_of_range = assign("gain", "12");
  ASSERT_TRUE(out_of_range.has_value());
  EXPECT_FALSE(out_of_range->success());
  EXPECT_NE(out_of_range->message().find("out of range"), std::string::npos);
  auto read_only = assign("fixed", "4");
  ASSERT_TRUE(read_only.has_value());
  EXPECT_NE(read_only->message().find("read-only"), std::string::npos);
  const auto listed = list.call({}, 2s);
  ASSERT_TRUE(listed.has_value());
  ASSERT_EQ(listed->parameters().size(), 2u);
  EXPECT_EQ(listed->parameters()[0].name(), "gain");
  EXPECT_EQ(listed->parameters()[0].value(), "2.5");
}

TEST(RuntimeIntegration, SimulatedTimeRunsFasterThanRealTimeWithExactTimerCounts) {
  Context ctx(testing::test_context_options(ClockType::kSimulated));
  Container c(ctx);
  auto& clock_source = c.add_as<Probe>("clock_source");
  auto& ticker = c.add_as<Probe>("ticker");
  int ticks = 0;
  ticker.create_timer(100ms, [&] { ++ticks; });
  auto clock_pub =
      clock_source.create_publisher<rosgraph_msgs::msg::Clock>("/clock", qos::reliable(1));
  const auto wall_start = std::chrono::steady_clock::now();
  // 10 s of simulated time in 10 ms steps; each step waits until the clock has moved.
  for (int64_t step = 1; step <= 1000; ++step) {
    rosgraph_msgs::msg::Clock m;
    m.clock().sec(static_cast<int32_t>(step / 100));
    m.clock().nanosec(static_cast<uint32_t>((step % 100) * 10'000'000));
    clock_pub.publish(m);
    ASSERT_TRUE(c.spin_until([&] { return ctx.clock().now() == Time(step * 10'000'000); }, 5s))
        << step;
    c.spin_some();
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  EXPECT_EQ(ticks, 100);
  EXPECT_LT(wall, 10.0) << "simulated time must outpace real time";
  EXPECT_EQ(ctx.clock().now().seconds(), 10.0);
}

TEST(RuntimeIntegration, HealthIsPublishedForEveryComponent) {
  Context ctx(testing::test_context_options());
  Container c(ctx);
  c.add("demo_listener");
  auto& watcher = c.add_as<Probe>("watcher");
  std::set<std::string> seen;
  harc_msgs::msg::Health last;
  watcher.create_subscription<harc_msgs::msg::Health>("/harc/health", qos::sensor(10),
                                                      [&](const harc_msgs::msg::Health& h) {
                                                        seen.insert(h.node());
                                                        if (h.node() == "demo_listener") last = h;
                                                      });
  c.start();
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (seen.size() < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(50ms);
  c.stop();
  EXPECT_TRUE(seen.count("demo_listener") && seen.count("watcher"));
  EXPECT_EQ(last.pid(), ctx.pid());
  EXPECT_EQ(last.component_type(), "demo_listener");
  EXPECT_EQ(last.state(), static_cast<uint8_t>(LifecycleState::kActive));
}

TEST(RuntimeIntegration, BadConfigurationIsRejectedBeforeRunning) {
  Context ctx(testing::test_context_options());
  ParameterOverrides params;
  add_parameter_override("demo_talker.rate_hz:=0", params);
  add_parameter_override("demo_listener.topik:=/x", params);
  Container c(ctx, params);
  try {
    c.add("demo_talker");
    FAIL() << "out-of-range rate accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("component 'demo_talker': parameter 'rate_hz'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(c.add("demo_listener"), ConfigError);
  EXPECT_THROW(c.add("no_such_component"), ConfigError);
  EXPECT_TRUE(c.components().empty());
}

TEST(RuntimeIntegration, IncompatibleQosAndMissedDeadlinesAreReported) {
  Context ctx(testing::test_context_options());
  Container c(ctx);
  auto& pub_side = c.add_as<testing::Probe>("pub_side");
  auto& sub_side = c.add_as<testing::Probe>("sub_side");
  // A best-effort writer cannot serve a reliable reader: Fast DDS refuses the match.
  auto weak = pub_side.create_publisher<std_msgs::msg::String>("/qos_check", qos::sensor());
  sub_side.create_subscription<std_msgs::msg::String>("/qos_check", qos::reliable(),
                                                      [](const auto&) {});
  // A control topic whose publisher goes silent.
  int misses = 0;
  auto control =
      pub_side.create_publisher<std_msgs::msg::String>("/control_check", qos::control(20ms));
  SubscriptionOptions options;
  options.on_deadline_missed = [&] { ++misses; };
  int received = 0;
  sub_side.create_subscription<std_msgs::msg::String>(
      "/control_check", qos::control(20ms), [&](const auto&) { ++received; }, options);
  ASSERT_TRUE(c.spin_until([&] { return control.matched_count() > 0; }, 5s));
  control.publish(std_msgs::msg::String());
  ASSERT_TRUE(c.spin_until([&] { return received == 1 && misses >= 1; }, 5s));
  ASSERT_TRUE(c.spin_until([&] { return sub_side.counters()["dds.incompatible_qos"] >= 1; }, 5s));
  EXPECT_GE(pub_side.counters()["dds.incompatible_qos"], 1);
  EXPECT_EQ(weak.matched_count(), 0);
  EXPECT_GE(sub_side.counters()["dds.deadline_missed"], 1);
}

// inline_when_idle: before the component is activated samples wait for its executor; then,
// with the executor idle, the callback runs on the delivering thread (nobody spins); with it
// busy the samples queue and run after, in order, never overlapping the busy callback.
TEST(RuntimeIntegration, InlineSubscriptionRunsWhenIdleAndQueuesWhenBusy) {
  Context ctx(testing::test_context_options());
  Container c(ctx);
  auto& pub_side = c.add_as<testing::Probe>("pub_side");
  auto& sub_side = c.add_as<testing::Probe>("sub_side");
  auto pub = pub_side.create_publisher<std_msgs::msg::String>("/inline", qos::reliable(100));
  std::mutex m;
  std::vector<std::string> seen;
  std::atomic<bool> busy{false};
  std::atomic<int> overlaps{0};
  SubscriptionOptions options;
  options.inline_when_idle = true;
  auto sub = sub_side.create_subscription<std_msgs::msg::String>(
      "/inline", qos::reliable(100),
      [&](const std_msgs::msg::String& msg) {
        if (busy) overlaps++;
        std::lock_guard<std::mutex> lock(m);
        seen.push_back(msg.data());
      },
      options);
  auto count = [&] {
    std::lock_guard<std::mutex> lock(m);
    return seen.size();
  };
  auto say = [&](const std::string& text) {
    std_msgs::msg::String msg;
    msg.data(text);
    pub.publish(msg);
  };
  // Not activated yet: a sample must wait for the executor, never run on a half-built component.
  const auto match_deadline = std::chrono::steady_clock::now() + 5s;
  while ((pub.matched_count() == 0 || sub.matched_count() == 0) &&
         std::chrono::steady_clock::now() < match_deadline) {
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_GT(sub.matched_count(), 0);
  say("before-activate");
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(count(), 0u);
  c.activate();
  ASSERT_TRUE(c.spin_until([&] { return count() == 1; }, 5s));
  auto wait_without_spinning = [&](size_t n) {
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (count() < n && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(1ms);
    return count() >= n;
  };
  say("idle-1");
  say("idle-2");
  ASSERT_TRUE(wait_without_spinning(3));

  // Hold the subscriber's executor in a callback of its own, on another thread.
  std::atomic<bool> release{false};
  sub_side.executor().post([&] {
    busy = true;
    while (!release) std::this_thread::sleep_for(1ms);
    busy = false;
  });
  std::thread spinner([&] { sub_side.executor().spin_once(5s); });
  while (!busy) std::this_thread::yield();
  say("busy-1");
  say("busy-2");
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(count(), 3u);  // queued, not run beside the busy callback
  release = true;
  spinner.join();
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (count() < 5 && std::chrono::steady_clock::now() < deadline)
    sub_side.executor().spin_once(10ms);
  std::lock_guard<std::mutex> lock(m);
  EXPECT_EQ(seen,
            (std::vector<std::string>{"before-activate", "idle-1", "idle-2", "busy-1", "busy-2"}));
  EXPECT_EQ(overlaps.load(), 0);
}

// The hand-over queue holds the reader's depth; what does not fit stays in the DDS reader's
// history (its own depth) and is taken once the executor has made room: a busy component
// gets every sample DDS could keep, in order, none dropped by harc's queue.
TEST(RuntimeIntegration, ABusyExecutorLeavesTheBacklogInTheReaderNotDropped) {
  Context ctx(testing::test_context_options());
  Container c(ctx);
  auto& pub_side = c.add_as<testing::Probe>("pub_side");
  auto& sub_side = c.add_as<testing::Probe>("sub_side");
  constexpr int kDepth = 8;
  auto pub = pub_side.create_publisher<std_msgs::msg::String>("/backlog", qos::reliable(kDepth));
  std::mutex m;
  std::vector<std::string> seen;
  auto sub = sub_side.create_subscription<std_msgs::msg::String>(
      "/backlog", qos::reliable(kDepth), [&](const std_msgs::msg::String& msg) {
        std::lock_guard<std::mutex> lock(m);
        seen.push_back(msg.data());
      });
  c.activate();
  ASSERT_TRUE(c.spin_until([&] { return pub.matched_count() > 0 && sub.matched_count() > 0; }, 5s));
  std::atomic<bool> busy{false}, release{false};
  sub_side.executor().post([&] {
    busy = true;
    while (!release) std::this_thread::sleep_for(1ms);
  });
  std::thread spinner([&] { sub_side.executor().spin_once(5s); });
  while (!busy) std::this_thread::yield();
  std::vector<std::string> sent;
  for (int i = 0; i < 2 * kDepth; ++i) {
    std_msgs::msg::String msg;
    msg.data("s" + std::to_string(i));
    sent.push_back(msg.data());
    pub.publish(msg);
    std::this_thread::sleep_for(2ms);  // each delivered before the next: nothing overwritten
  }
  std::this_thread::sleep_for(50ms);
  release = true;
  spinner.join();
  ASSERT_TRUE(c.spin_until(
      [&] {
        std::lock_guard<std::mutex> lock(m);
        return seen.size() >= sent.size();
      },
      5s));
  std::lock_guard<std::mutex> lock(m);
  EXPECT_EQ(seen, sent);
  EXPECT_GE(sub_side.counters()["dds.handover_backlog"], 1);
}

// A handle kept past its component's end must not reach into the destroyed component: DDS
// events (a missed deadline on a control topic here) keep arriving for the kept writer.
TEST(RuntimeIntegration, HandlesOutlivingTheirComponentAreHarmless) {
  Context ctx(testing::test_context_options());
  Publisher<std_msgs::msg::String> kept;
  {
    Container c(ctx);
    auto& pub_side = c.add_as<testing::Probe>("pub_side");
    auto& sub_side = c.add_as<testing::Probe>("sub_side");
    kept = pub_side.create_publisher<std_msgs::msg::String>("/kept", qos::control(5ms));
    int received = 0;
    sub_side.create_subscription<std_msgs::msg::String>("/kept", qos::control(5ms),
                                                        [&](const auto&) { ++received; });
    ASSERT_TRUE(c.spin_until([&] { return kept.matched_count() > 0; }, 5s));
    kept.publish(std_msgs::msg::String());
    ASSERT_TRUE(c.spin_until([&] { return received == 1; }, 5s));
  }  // both components gone; the writer lives on in `kept`, missing its 5 ms deadline
  std::this_thread::sleep_for(100ms);
  EXPECT_TRUE(kept.publish(std_msgs::msg::String()));
  std::this_thread::sleep_for(50ms);
}

}  // namespace
}  // namespace harc
