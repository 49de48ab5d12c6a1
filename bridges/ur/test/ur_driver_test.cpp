// UrDriver against the controller simulator over loopback TCP (no DDS): setup, streaming,
// servo, trajectory, stop, reconnect, command silence, and a misbehaving controller.
#include "harc/ur/ur_driver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <thread>

#include "harc/ur/byte_io.hpp"
#include "harc/ur_sim/ur_controller_sim.hpp"

using namespace harc::ur;
using harc::Diagnostic;
using harc::Duration;
using namespace std::chrono;
using namespace std::chrono_literals;

namespace {

Duration mono() { return duration_cast<Duration>(steady_clock::now().time_since_epoch()); }

UrDriverConfig driver_config(uint16_t rtde, uint16_t primary) {
  UrDriverConfig c;
  c.rtde_port = rtde;
  c.primary_port = primary;
  c.reverse_port = 0;
  c.script_sender_port = 0;
  c.trajectory_port = 0;
  c.script_command_port = 0;
  c.reconnect_min = 20ms;
  c.reconnect_max = 200ms;
  c.io_timeout = 500ms;
  // 100 ms instead of the 20 ms default: the shared test machine can starve a thread for
  // tens of ms, which a real robot program would rightly treat as silence.
  c.supervisor.read_timeout_ms = 100;
  c.supervisor.command_timeout = 200ms;
  return c;
}

harc::ur_sim::SimConfig sim_config(uint16_t sender_port, uint16_t rtde = 0) {
  harc::ur_sim::SimConfig c;
  c.rtde_port = rtde;
  c.primary_port = 0;
  c.secondary_port = 0;
  c.script_sender_port = sender_port;
  c.fetch_retry = 50ms;
  return c;
}

/// Polls the driver until `pred` holds or `timeout` passes; collects everything seen.
struct Runner {
  explicit Runner(UrDriver& driver) : d(driver) {}
  UrDriver& d;
  std::vector<StateSample> states;
  std::vector<Diagnostic> logs;
  std::vector<ec::TrajectoryResult> results;
  std::vector<UrStatus> statuses;
  bool until(const std::function<bool()>& pred, milliseconds timeout) {
    const auto end = steady_clock::now() + timeout;
    while (steady_clock::now() < end) {
      auto r = d.poll(2ms, mono());
      states.insert(states.end(), r.states.begin(), r.states.end());
      logs.insert(logs.end(), r.logs.begin(), r.logs.end());
      results.insert(results.end(), r.trajectory_results.begin(), r.trajectory_results.end());
      if (r.status) statuses.push_back(*r.status);
      if (pred()) return true;
    }
    return false;
  }
  /// The latest actual joint positions, as a servo setpoint.
  std::vector<double> last_q() const {
    const auto& q = states.back().state.actual_q;
    return {q.begin(), q.end()};
  }
  /// Every log line, for failure messages.
  std::string dump() const {
    std::string out;
    for (const auto& l : logs) out += "\n  " + l.text;
    return out;
  }
  bool logged(const std::string& what) const {
    for (const auto& l : logs)
      if (l.text.find(what) != std::string::npos) return true;
    return false;
  }
};

class DriverSimTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // The simulator must know the script sender port before the driver (which needs the
    // simulator's RTDE port) exists: take a free port and hand it to both.
    const uint16_t sender = harc::ur::net::Listener::bind("127.0.0.1", 0).port();
    sim = std::make_unique<harc::ur_sim::UrControllerSim>(sim_config(sender));
    auto cfg = driver_config(sim->rtde_port(), sim->primary_port());
    cfg.script_sender_port = sender;
    driver = std::make_unique<UrDriver>(cfg);
    sim->start();
  }
  /// The robot program is connected and `run` has seen a state sample.
  bool program_streaming(const Runner& run) const {
    return driver->status().program_connected && !run.states.empty();
  }
  std::unique_ptr<harc::ur_sim::UrControllerSim> sim;
  std::unique_ptr<UrDriver> driver;
};

}  // namespace

TEST_F(DriverSimTest, StreamsStateAtControllerRateAndConnectsProgram) {
  Runner run{*driver};
  ASSERT_TRUE(run.until(
      [&] { return driver->status().connected && driver->status().program_connected; }, 5s));
  EXPECT_TRUE(run.logged("RTDE connected: protocol 2"));
  EXPECT_TRUE(run.logged("500 Hz"));
  const size_t before = run.states.size();
  const auto t0 = steady_clock::now();
  run.until([] { return false; }, 500ms);
  const double secs = duration<double>(steady_clock::now() - t0).count();
  const double rate = static_cast<double>(run.states.size() - before) / secs;
  EXPECT_GT(rate, 350.0);  // nominal 500 Hz; loose bound for a shared machine
  EXPECT_LT(rate, 600.0);
  const auto& s = run.states.back().state;
  EXPECT_NEAR(s.actual_q[1], -1.57, 1e-9);
  EXPECT_EQ(s.robot_mode, 7);
  EXPECT_EQ(s.runtime_state, 2u);  // program playing
  for (size_t i = 1; i < run.states.size(); ++i)
    ASSERT_GT(run.states[i].state.timestamp, run.states[i - 1].state.timestamp);
  EXPECT_EQ(driver->counters().rtde_rejected, 0);
  EXPECT_GE(driver->counters().programs_served, 1);
  // Gap detection: counted skips must match what the timestamps show.
  int64_t skipped = 0;
  for (size_t i = 1; i < run.states.size(); ++i)
    skipped +=
        std::lround((run.states[i].state.timestamp - run.states[i - 1].state.timestamp) / 0.002) -
        1;
  EXPECT_EQ(driver->counters().rtde_gaps, skipped);
  EXPECT_FALSE(driver->status().controller_version.empty());
}

TEST_F(DriverSimTest, ServoStreamMovesArmAndSilenceStopsIt) {
  Runner run{*driver};
  ASSERT_TRUE(run.until([&] { return program_streaming(run); }, 5s));
  std::vector<double> q = run.last_q();
  const double q0 = q[0];
  // 0.3 s of setpoints ramping joint 0 at 0.5 rad/s.
  const auto t0 = steady_clock::now();
  while (steady_clock::now() - t0 < 300ms) {
    q[0] = q0 + 0.5 * duration<double>(steady_clock::now() - t0).count();
    ASSERT_EQ(driver->servo(q, mono()), CommandStatus::kAccepted);
    run.until([] { return false; }, 2ms);
  }
  // The arm catches up with the last setpoint (bounded wait: a loaded machine lags).
  EXPECT_TRUE(run.until([&] { return std::abs(sim->snapshot().q[0] - q[0]) < 0.01; }, 150ms))
      << sim->snapshot().q[0] << " vs " << q[0] << run.dump();
  EXPECT_EQ(sim->snapshot().control_mode, 1);
  // Silence: after command_timeout (200 ms here) the bridge switches to idle and the arm stops.
  ASSERT_TRUE(run.until([&] { return driver->counters().supervisor.command_timeouts == 1; }, 1s));
  ASSERT_TRUE(run.until([&] { return sim->snapshot().control_mode == 0; }, 200ms));
  run.until([] { return false; }, 300ms);
  EXPECT_DOUBLE_EQ(sim->snapshot().qd[0], 0.0);
  EXPECT_TRUE(sim->snapshot().program_running);  // keepalive continues: program stays up
  EXPECT_TRUE(run.logged("servo commands stopped arriving"));
}

TEST_F(DriverSimTest, BadSetpointsNeverReachTheArm) {
  Runner run{*driver};
  ASSERT_TRUE(run.until([&] { return program_streaming(run); }, 5s));
  const auto before = sim->snapshot().q;
  std::vector<double> q(before.begin(), before.end());
  q[0] = std::nan("");
  EXPECT_EQ(driver->servo(q, mono()), CommandStatus::kNotFinite);
  q[0] = 10.0;
  EXPECT_EQ(driver->servo(q, mono()), CommandStatus::kOutOfLimits);
  run.until([] { return false; }, 100ms);
  EXPECT_EQ(sim->snapshot().control_mode, 0);
  EXPECT_NEAR(sim->snapshot().q[0], before[0], 1e-12);
  EXPECT_EQ(driver->counters().supervisor.rejected_commands, 2);
}

TEST_F(DriverSimTest, ForwardsTrajectoryAndReportsSuccess) {
  Runner run{*driver};
  ASSERT_TRUE(run.until([&] { return program_streaming(run); }, 5s));
  auto q = run.states.back().state.actual_q;
  std::vector<Waypoint> traj;
  for (int i = 1; i <= 4; ++i) {
    Waypoint w;
    w.positions.assign(q.begin(), q.end());
    w.positions[0] += 0.05 * i;
    w.velocities = {i < 4 ? 0.2 : 0.0, 0, 0, 0, 0, 0};
    w.time_from_start = 0.25 * i;
    traj.push_back(w);
  }
  ASSERT_EQ(driver->trajectory(traj, mono()), CommandStatus::kAccepted);
  ASSERT_TRUE(run.until([&] { return !run.results.empty(); }, 3s)) << run.dump();
  EXPECT_EQ(run.results.front(), ec::TrajectoryResult::kSuccess);
  EXPECT_NEAR(sim->snapshot().q[0], q[0] + 0.2, 1e-5);
  EXPECT_EQ(driver->motion_mode(), MotionMode::kIdle);
}

TEST_F(DriverSimTest, StopCancelsTrajectory) {
  Runner run{*driver};
  ASSERT_TRUE(run.until([&] { return program_streaming(run); }, 5s));
  auto q = run.states.back().state.actual_q;
  Waypoint w;
  w.positions.assign(q.begin(), q.end());
  w.positions[0] += 1.0;
  w.time_from_start = 2.0;
  ASSERT_EQ(driver->trajectory({w}, mono()), CommandStatus::kAccepted);
  run.until([] { return false; }, 300ms);
  driver->stop(mono());
  ASSERT_TRUE(run.until([&] { return !run.results.empty(); }, 1s));
  EXPECT_EQ(run.results.front(), ec::TrajectoryResult::kCanceled);
  run.until([] { return false; }, 400ms);
  const auto stopped = sim->snapshot();
  EXPECT_DOUBLE_EQ(stopped.qd[0], 0.0);
  EXPECT_LT(stopped.q[0], q[0] + 0.9);
}

TEST_F(DriverSimTest, SimulatorRestartReconnectsWithoutMotion) {
  Runner run{*driver};
  ASSERT_TRUE(run.until([&] { return program_streaming(run); }, 5s));
  std::vector<double> q = run.last_q();
  ASSERT_EQ(driver->servo(q, mono()), CommandStatus::kAccepted);
  const uint16_t port = sim->rtde_port();
  const uint16_t sender = driver->script_sender_port();
  sim.reset();  // controller gone mid-stream
  ASSERT_TRUE(run.until([&] { return !driver->status().connected; }, 2s));
  EXPECT_FALSE(run.statuses.empty());
  EXPECT_FALSE(run.statuses.back().connected);
  auto cfg = sim_config(sender, port);
  sim = std::make_unique<harc::ur_sim::UrControllerSim>(cfg);
  sim->start();
  ASSERT_TRUE(run.until(
      [&] { return driver->status().connected && driver->status().program_connected; }, 5s));
  EXPECT_GE(driver->counters().rtde_reconnects, 1);
  run.until([] { return false; }, 200ms);
  // The servo command from before the restart is not replayed.
  EXPECT_EQ(sim->snapshot().control_mode, 0);
  EXPECT_EQ(driver->motion_mode(), MotionMode::kIdle);
}

TEST_F(DriverSimTest, BridgeSilenceStopsTheProgramOnTheRobot) {
  Runner run{*driver};
  ASSERT_TRUE(run.until([&] { return program_streaming(run); }, 5s));
  // The program's first read waits 1 s; after the first message, word 0 (100 ms) applies.
  ASSERT_TRUE(run.until([&] { return sim->snapshot().program.reverse_messages > 0; }, 2s));
  std::this_thread::sleep_for(400ms);  // no poll(): no reverse messages for > 100 ms
  const auto snap = sim->snapshot();
  EXPECT_GE(snap.program.reverse_timeouts, 1) << run.dump();
}

TEST(DriverFaults, GarbageFromControllerIsCountedAndConnectionReset) {
  // A fake controller that completes the handshake, then sends an unknown package, a data
  // package of the wrong length, a NaN state, and finally a malformed size.
  auto listener = harc::ur::net::Listener::bind("127.0.0.1", 0);
  std::thread fake([&] {
    using namespace harc::ur;
    harc::ur::net::wait_readable({listener.fd()}, 3s);
    net::Socket s = listener.accept();
    std::vector<uint8_t> buf;
    auto reply = [&](const std::vector<uint8_t>& b) { net::write_all(s, b, 100ms); };
    bool started = false;
    const auto end = steady_clock::now() + 3s;
    while (!started && steady_clock::now() < end) {
      net::wait_readable({s.fd()}, 10ms);
      net::read_available(s, &buf);
      rtde::Frame f;
      size_t used = 0;
      while (rtde::next_frame(buf.data(), buf.size(), &f, &used) == rtde::Status::kOk) {
        const uint8_t t = f.type;
        buf.erase(buf.begin(), buf.begin() + static_cast<long>(used));
        if (t == 'V')
          reply(rtde::encode_accepted(rtde::PackageType::kRequestProtocolVersion, true));
        if (t == 'v') reply(rtde::encode_urcontrol_version({5, 15, 0, 0}));
        if (t == 'O') {
          rtde::SetupReply r{1, {}};
          for (auto ty : output_recipe_types()) r.types.emplace_back(rtde::to_string(ty));
          reply(rtde::encode_setup_reply(rtde::PackageType::kSetupOutputs, r, true));
        }
        if (t == 'I')
          reply(rtde::encode_setup_reply(rtde::PackageType::kSetupInputs,
                                         {0, {"NOT_FOUND", "NOT_FOUND"}}, true));
        if (t == 'S') {
          reply(rtde::encode_accepted(rtde::PackageType::kStart, true));
          started = true;
        }
      }
    }
    rtde::Recipe recipe{1, output_recipe_names(), output_recipe_types()};
    std::vector<rtde::Value> v = {1.0,
                                  std::array<double, 6>{},
                                  std::array<double, 6>{},
                                  std::array<double, 6>{},
                                  std::array<double, 6>{},
                                  std::array<double, 6>{},
                                  int32_t{7},
                                  int32_t{1},
                                  uint32_t{1},
                                  1.0};
    reply(rtde::encode_data(recipe, v, true));            // good
    reply({0x00, 0x05, 'Z', 1, 2});                       // unknown type
    reply({0x00, 0x0C, 'U', 1, 0, 0, 0, 0, 0, 0, 0, 0});  // wrong length
    std::get<std::array<double, 6>>(v[1])[2] = std::nan("");
    reply(rtde::encode_data(recipe, v, true));  // NaN joint
    reply({0x00, 0x01, 'U'});                   // malformed: reset
    std::this_thread::sleep_for(300ms);
  });
  auto cfg = driver_config(listener.port(), 0);
  UrDriver d(cfg);
  Runner run{d};
  run.until([&] { return d.counters().rtde_rejected >= 4; }, 3s);
  fake.join();
  EXPECT_EQ(run.states.size(), 1u);  // only the good sample
  EXPECT_EQ(d.counters().rtde_rejected, 4);
  EXPECT_TRUE(run.logged("resetting the RTDE connection"));
  EXPECT_TRUE(run.logged("unknown"));
  EXPECT_TRUE(run.logged("non-finite"));
  EXPECT_TRUE(
      run.logged("input recipe refused: NOT_FOUND,NOT_FOUND"));  // skipped, streaming went on
  EXPECT_FALSE(d.status().connected);
}

TEST(DriverFaults, RefusedRecipeAndUnreachableControllerBackOff) {
  harc::ur_sim::UrControllerSim sim(sim_config(0));
  sim.start();
  auto cfg = driver_config(sim.rtde_port(), 0);
  cfg.rtde_frequency = 1000;  // above the e-Series maximum
  UrDriver d(cfg);
  Runner run{d};
  run.until([] { return false; }, 300ms);
  EXPECT_FALSE(d.status().connected);
  EXPECT_TRUE(run.logged("exceeds the controller maximum"));
  // Backoff: 20, 40, 80, 160, 200 … ms → only a handful of attempts in 300 ms.
  int attempts = 0;
  for (const auto& l : run.logs) attempts += l.text.find("RTDE connect to") != std::string::npos;
  EXPECT_GE(attempts, 2);
  EXPECT_LE(attempts, 6);
}

TEST(DriverHeadless, SendsProgramOverSecondaryAndItConnects) {
  harc::ur_sim::UrControllerSim sim(sim_config(0));  // no script sender fetching
  sim.start();
  auto cfg = driver_config(sim.rtde_port(), sim.primary_port());
  cfg.secondary_port = sim.secondary_port();
  cfg.headless = true;
  UrDriver d(cfg);
  Runner run{d};
  ASSERT_TRUE(run.until([&] { return d.status().program_connected; }, 5s));
  EXPECT_TRUE(run.logged("sent to the secondary interface"));
  EXPECT_EQ(d.counters().programs_served, 0);
  EXPECT_TRUE(sim.snapshot().program_running);
}

TEST(DriverVersions, Cb3ControllerWithProtocol1StreamsAt125Hz) {
  auto sc = sim_config(0);
  sc.version = {3, 15, 0, 0};
  sc.max_rtde_protocol = 1;
  harc::ur_sim::UrControllerSim sim(sc);
  sim.start();
  UrDriver d(driver_config(sim.rtde_port(), 0));
  Runner run{d};
  ASSERT_TRUE(run.until([&] { return d.status().connected; }, 3s));
  EXPECT_TRUE(run.logged("RTDE connected: protocol 1"));
  EXPECT_TRUE(run.logged("125 Hz"));
  const size_t before = run.states.size();
  run.until([] { return false; }, 400ms);
  const double rate = static_cast<double>(run.states.size() - before) / 0.4;
  EXPECT_GT(rate, 80.0) << run.dump();
  EXPECT_LT(rate, 160.0);
  EXPECT_NEAR(run.states.back().state.actual_q[1], -1.57, 1e-9);
  EXPECT_EQ(d.counters().rtde_rejected, 0);
}

TEST_F(DriverSimTest, ProtectiveStopIsReportedAndBlocksCommands) {
  Runner run{*driver};
  ASSERT_TRUE(run.until([&] { return program_streaming(run); }, 5s));
  std::vector<double> q = run.last_q();
  ASSERT_EQ(driver->servo(q, mono()), CommandStatus::kAccepted);
  sim->set_safety_mode(3);
  ASSERT_TRUE(run.until([&] { return driver->status().protective_stop; }, 2s));
  EXPECT_EQ(driver->status().safety_mode, 3);
  EXPECT_EQ(run.statuses.back().safety_mode, 3);  // published on change
  EXPECT_EQ(driver->motion_mode(), MotionMode::kIdle);
  EXPECT_EQ(driver->servo(q, mono()), CommandStatus::kSafetyStop);
  EXPECT_EQ(driver->counters().supervisor.safety_stops, 1);
  EXPECT_TRUE(run.logged("Safety mode 3"));  // the controller's text message, as a log line
  sim->set_safety_mode(1);
  ASSERT_TRUE(run.until([&] { return !driver->status().protective_stop; }, 2s));
  // Recovery needs a new command; the old one is not resumed.
  EXPECT_EQ(driver->motion_mode(), MotionMode::kIdle);
  EXPECT_EQ(driver->servo(q, mono()), CommandStatus::kAccepted);
}

TEST_F(DriverSimTest, SpeedSliderOverRtdeInputsScalesTheArm) {
  Runner run{*driver};
  ASSERT_TRUE(run.until([&] { return program_streaming(run); }, 5s));
  EXPECT_FALSE(driver->set_speed_fraction(1.5));
  EXPECT_FALSE(driver->set_speed_fraction(std::nan("")));
  ASSERT_TRUE(driver->set_speed_fraction(0.25));
  ASSERT_TRUE(
      run.until([&] { return std::abs(driver->status().speed_scaling - 0.25) < 1e-9; }, 2s));
  EXPECT_TRUE(run.logged("speed slider set to 0.25"));
  // A far servo target now moves at most 0.25 × 180 °/s.
  std::vector<double> q = run.last_q();
  q[0] += 0.4;
  const auto t0 = steady_clock::now();
  double peak = 0;
  while (steady_clock::now() - t0 < 300ms) {
    ASSERT_EQ(driver->servo(q, mono()), CommandStatus::kAccepted);
    run.until([] { return false; }, 2ms);
    peak = std::max(peak, std::abs(sim->snapshot().qd[0]));
  }
  EXPECT_NEAR(peak, 0.25 * M_PI, 1e-6);
}

TEST_F(DriverSimTest, ScriptCommandZeroesFtSensor) {
  Runner run{*driver};
  EXPECT_FALSE(driver->zero_ft_sensor());  // no program yet
  ASSERT_TRUE(run.until([&] { return program_streaming(run); }, 5s));
  ASSERT_TRUE(run.until([&] { return driver->zero_ft_sensor(); }, 1s));
  ASSERT_TRUE(run.until([&] { return sim->snapshot().ft_zeroed; }, 1s));
  EXPECT_EQ(sim->snapshot().program.script_commands, 1);
}

TEST(ControlScript, RendersEveryPlaceholderAndNamesTheServers) {
  ControlScriptParams p;
  p.host = "192.168.56.1";
  p.reverse_port = 51001;
  p.trajectory_port = 51003;
  p.script_command_port = 51004;
  const std::string s = render_control_script(p);
  EXPECT_EQ(s.find("{{"), std::string::npos);
  EXPECT_EQ(s.rfind("def harc_external_control():\n", 0), 0u);
  EXPECT_EQ(s.substr(s.size() - 4), "end\n");
  EXPECT_NE(s.find("servoj(cmd_q, 0, 0, STEPTIME, 0.03, 1000)"), std::string::npos);
  // What a robot (here: the simulator's reading of socket_open) connects to.
  const auto ep = harc::ur_sim::parse_program(s);
  ASSERT_TRUE(ep.has_value());
  EXPECT_EQ(ep->host, "192.168.56.1");
  EXPECT_EQ(ep->reverse, 51001);
  EXPECT_EQ(ep->trajectory, 51003);
  EXPECT_EQ(ep->script_command, 51004);
}
