// Simulator conformance: the controller simulator exercised as an RTDE / primary /
// External Control client would, with requests written as raw bytes.
#include <gtest/gtest.h>

#include <thread>

#include "harc/ur/byte_io.hpp"
#include "harc/ur/primary_codec.hpp"
#include "harc/ur/rtde_codec.hpp"
#include "harc/ur/tcp.hpp"
#include "harc/ur_sim/ur_controller_sim.hpp"

using namespace harc::ur;
using namespace harc::ur_sim;
using namespace std::chrono_literals;

namespace {

SimConfig test_config() {
  SimConfig c;
  c.rtde_port = 0;
  c.primary_port = 0;
  c.secondary_port = 0;
  c.script_sender_port = 0;
  return c;
}

/// A raw RTDE client: send bytes, read one package of a given type.
class RawClient {
 public:
  explicit RawClient(uint16_t port) {
    std::string err;
    s_ = net::connect_tcp("127.0.0.1", port, 1000ms, &err);
    EXPECT_TRUE(s_.valid()) << err;
  }
  void send(const std::vector<uint8_t>& b) { ASSERT_TRUE(net::write_all(s_, b, 100ms)); }
  /// Next package of `type` (others skipped), or type 0 on timeout.
  std::pair<uint8_t, std::vector<uint8_t>> expect(uint8_t type,
                                                  std::chrono::milliseconds timeout = 2000ms) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      rtde::Frame f;
      size_t used = 0;
      while (rtde::next_frame(buf_.data(), buf_.size(), &f, &used) == rtde::Status::kOk) {
        std::vector<uint8_t> body(f.payload, f.payload + f.payload_size);
        const uint8_t t = f.type;
        buf_.erase(buf_.begin(), buf_.begin() + static_cast<long>(used));
        if (t == type) return {t, body};
        if (t == 'M') texts.push_back(body);
      }
      net::wait_readable({s_.fd()}, 10ms);
      net::read_available(s_, &buf_);
    }
    return {0, {}};
  }
  std::vector<std::vector<uint8_t>> texts;

 private:
  net::Socket s_;
  std::vector<uint8_t> buf_;
};

class SimTest : public ::testing::Test {
 protected:
  SimTest() : sim(test_config()) { sim.start(); }
  UrControllerSim sim;
};

std::vector<uint8_t> pkg(uint8_t type, std::vector<uint8_t> body) {
  ByteWriter w;
  w.u16(static_cast<uint16_t>(body.size() + 3));
  w.u8(type);
  w.bytes(body.data(), body.size());
  return w.take();
}

std::vector<uint8_t> text(const std::string& s) { return {s.begin(), s.end()}; }

std::vector<uint8_t> setup_outputs(double f, const std::string& names) {
  ByteWriter w;
  w.f64(f);
  w.bytes(names);
  return pkg('O', w.take());
}

}  // namespace

TEST_F(SimTest, AcceptsVersion2And1RefusesOthers) {
  RawClient c(sim.rtde_port());
  for (uint16_t v : {0, 3, 0xFFFF}) {
    c.send(pkg('V', {static_cast<uint8_t>(v >> 8), static_cast<uint8_t>(v)}));
    EXPECT_EQ(c.expect('V').second, std::vector<uint8_t>{0}) << v;
  }
  c.send(pkg('V', {0, 2}));
  EXPECT_EQ(c.expect('V').second, std::vector<uint8_t>{1});
  RawClient c1(sim.rtde_port());
  c1.send(pkg('V', {0, 1}));
  EXPECT_EQ(c1.expect('V').second, std::vector<uint8_t>{1});
}

TEST_F(SimTest, ControllerVersionIsESeries) {
  RawClient c(sim.rtde_port());
  c.send(pkg('v', {}));
  auto [t, body] = c.expect('v');
  ASSERT_EQ(t, 'v');
  ASSERT_EQ(body.size(), 16u);
  ByteReader r(body);
  EXPECT_EQ(r.u32(), 5u);
  EXPECT_EQ(r.u32(), 15u);
}

TEST_F(SimTest, OutputSetupReturnsRealTypesAndNotFound) {
  RawClient c(sim.rtde_port());
  c.send(pkg('V', {0, 2}));
  c.expect('V');
  c.send(setup_outputs(
      500, "timestamp,actual_q,robot_mode,runtime_state,joint_mode,actual_digital_input_bits"));
  auto [t, body] = c.expect('O');
  ASSERT_EQ(t, 'O');
  EXPECT_EQ(body[0], 1);  // recipe id
  EXPECT_EQ(std::string(body.begin() + 1, body.end()),
            "DOUBLE,VECTOR6D,INT32,UINT32,VECTOR6INT32,UINT64");
  c.send(setup_outputs(500, "timestamp,no_such_field"));
  auto nf = c.expect('O').second;
  EXPECT_EQ(nf[0], 0);
  EXPECT_EQ(std::string(nf.begin() + 1, nf.end()), "DOUBLE,NOT_FOUND");
}

TEST_F(SimTest, FrequencyAboveMaximumRefusedWithText) {
  RawClient c(sim.rtde_port());
  c.send(pkg('V', {0, 2}));
  c.expect('V');
  c.send(setup_outputs(501, "timestamp"));
  auto body = c.expect('O').second;
  EXPECT_EQ(body, std::vector<uint8_t>{0});
  c.send(pkg('S', {}));  // nothing set up: start refused
  EXPECT_EQ(c.expect('S').second, std::vector<uint8_t>{0});
  EXPECT_FALSE(c.texts.empty());
}

TEST_F(SimTest, InputRecipesGetOneIdEachAndInUseForOthers) {
  RawClient a(sim.rtde_port()), b(sim.rtde_port());
  for (auto* c : {&a, &b}) {
    c->send(pkg('V', {0, 2}));
    c->expect('V');
  }
  a.send(pkg('I', text("input_int_register_24")));
  auto r1 = a.expect('I').second;
  a.send(pkg('I', text("input_double_register_24,speed_slider_mask")));
  auto r2 = a.expect('I').second;
  ASSERT_FALSE(r1.empty());
  ASSERT_FALSE(r2.empty());
  EXPECT_NE(r1[0], 0);
  EXPECT_NE(r2[0], 0);
  EXPECT_NE(r1[0], r2[0]);
  EXPECT_EQ(std::string(r1.begin() + 1, r1.end()), "INT32");
  EXPECT_EQ(std::string(r2.begin() + 1, r2.end()), "DOUBLE,UINT32");
  b.send(pkg('I', text("input_int_register_24,input_int_register_25,bogus")));
  auto rb = b.expect('I').second;
  EXPECT_EQ(rb[0], 0);
  EXPECT_EQ(std::string(rb.begin() + 1, rb.end()), "IN_USE,INT32,NOT_FOUND");
}

TEST_F(SimTest, InputsReleasedWhenOwnerDisconnects) {
  {
    RawClient a(sim.rtde_port());
    a.send(pkg('I', text("input_int_register_30")));
    ASSERT_NE(a.expect('I').second.at(0), 0);
  }
  std::this_thread::sleep_for(50ms);
  RawClient b(sim.rtde_port());
  b.send(pkg('I', text("input_int_register_30")));
  EXPECT_NE(b.expect('I').second.at(0), 0);
}

TEST_F(SimTest, StreamsAt500HzWithMonotonicTimestamps) {
  RawClient c(sim.rtde_port());
  c.send(pkg('V', {0, 2}));
  c.expect('V');
  c.send(setup_outputs(0, "timestamp,actual_q"));
  ASSERT_EQ(c.expect('O').first, 'O');
  c.send(pkg('S', {}));
  ASSERT_EQ(c.expect('S').second, std::vector<uint8_t>{1});
  rtde::Recipe recipe{
      1, {"timestamp", "actual_q"}, {rtde::DataType::kDouble, rtde::DataType::kVector6d}};
  double first = -1, last = -1;
  int n = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < 500ms) {
    auto [t, body] = c.expect('U', 100ms);
    ASSERT_EQ(t, 'U');
    std::vector<rtde::Value> v;
    ASSERT_EQ(rtde::decode_data(rtde::Frame{'U', body.data(), body.size()}, recipe, true, &v),
              rtde::Status::kOk);
    const double ts = std::get<double>(v[0]);
    EXPECT_GT(ts, last);
    if (first < 0) first = ts;
    last = ts;
    ++n;
  }
  // Controller time advances with the wall clock at 2 ms per package (loose: shared machine).
  EXPECT_GT(n, 100);
  EXPECT_NEAR((last - first) / (n - 1), 0.002, 0.001);
  c.send(pkg('P', {}));
  EXPECT_EQ(c.expect('P').second, std::vector<uint8_t>{1});
}

TEST_F(SimTest, GarbageRequestsGetErrorTextAndMalformedSizeDropsClient) {
  RawClient c(sim.rtde_port());
  c.send(pkg('V', {0, 2}));
  c.expect('V');
  c.send(pkg('Z', {1, 2, 3}));
  auto m = c.expect('M');
  ASSERT_EQ(m.first, 'M');
  EXPECT_NE(std::string(m.second.begin(), m.second.end()).find("unknown package type"),
            std::string::npos);
  c.send({0x00, 0x01, 'V'});  // size < header: unrecoverable
  std::this_thread::sleep_for(50ms);
  EXPECT_GE(sim.snapshot().rtde.requests_rejected, 2);
  EXPECT_EQ(sim.snapshot().rtde_clients, 0u);
}

TEST_F(SimTest, PrimaryInterfaceSendsVersionThenState) {
  std::string err;
  auto s = net::connect_tcp("127.0.0.1", sim.primary_port(), 1000ms, &err);
  ASSERT_TRUE(s.valid()) << err;
  std::vector<uint8_t> buf;
  bool version = false, state = false;
  const auto t0 = std::chrono::steady_clock::now();
  while ((!version || !state) && std::chrono::steady_clock::now() - t0 < 2s) {
    net::wait_readable({s.fd()}, 20ms);
    net::read_available(s, &buf);
    primary::Frame f;
    size_t used = 0;
    while (primary::next_frame(buf.data(), buf.size(), &f, &used) == primary::Status::kOk) {
      if (f.type == primary::kRobotMessage) {
        primary::RobotMessage m;
        ASSERT_EQ(primary::parse_robot_message(f, &m), primary::Status::kOk);
        if (m.version) {
          version = true;
          EXPECT_EQ(m.version->major, 5);
        }
      } else if (f.type == primary::kRobotState) {
        primary::RobotState st;
        ASSERT_EQ(primary::parse_robot_state(f, &st), primary::Status::kOk);
        ASSERT_TRUE(st.joints && st.mode && st.cartesian);
        EXPECT_NEAR((*st.joints)[1].q_actual, -1.57, 1e-9);
        state = true;
      }
      buf.erase(buf.begin(), buf.begin() + static_cast<long>(used));
    }
  }
  EXPECT_TRUE(version);
  EXPECT_TRUE(state);
}

TEST(SimExternalControl, ParsesProgramEndpoints) {
  const auto ep = parse_program(
      "def p():\n  socket_open(\"10.0.0.2\", 50001, \"reverse_socket\")\n"
      "  socket_open(\"10.0.0.2\", 50003, \"trajectory_socket\")\nend\n");
  ASSERT_TRUE(ep);
  EXPECT_EQ(ep->host, "10.0.0.2");
  EXPECT_EQ(ep->reverse, 50001);
  EXPECT_EQ(ep->trajectory, 50003);
  EXPECT_EQ(ep->script_command, 0);
  EXPECT_FALSE(parse_program("def p():\n  textmsg(\"hi\")\nend\n"));
  EXPECT_FALSE(parse_program("socket_open(\"h\", 99999, \"reverse_socket\")"));
  EXPECT_FALSE(parse_program("socket_open(\"h\", 5, \"reverse_socket\""));  // no ')'
  const auto spaced = parse_program("socket_open( \"1.2.3.4\" ,\t50001 , \"reverse_socket\" )");
  ASSERT_TRUE(spaced);
  EXPECT_EQ(spaced->host, "1.2.3.4");
}

TEST(SimExternalControl, FetchesProgramServosAndStopsOnReadTimeout) {
  // The PC side, by hand: a script sender and a reverse server.
  auto sender = net::Listener::bind("127.0.0.1", 0);
  auto reverse = net::Listener::bind("127.0.0.1", 0);
  SimConfig cfg = test_config();
  cfg.script_sender_port = sender.port();
  cfg.fetch_retry = 50ms;
  UrControllerSim sim(cfg);
  sim.start();

  ASSERT_GT(net::wait_readable({sender.fd()}, 2s), 0);
  net::Socket req = sender.accept();
  std::vector<uint8_t> buf;
  while (std::string(buf.begin(), buf.end()).find("request_program\n") == std::string::npos) {
    ASSERT_GT(net::wait_readable({req.fd()}, 2s), 0);
    ASSERT_NE(net::read_available(req, &buf), net::IoResult::kClosed);
  }
  const std::string program = "def harc():\n  socket_open(\"127.0.0.1\", " +
                              std::to_string(reverse.port()) + ", \"reverse_socket\")\nend\n";
  ASSERT_TRUE(
      net::write_all(req, reinterpret_cast<const uint8_t*>(program.data()), program.size(), 100ms));
  req.close();
  ASSERT_GT(net::wait_readable({reverse.fd()}, 3s), 0);
  net::Socket rev = reverse.accept();
  ASSERT_TRUE(rev.valid());

  // servoj to joint 0 = +0.2 rad from start (0) for 300 ms, with the largest read timeout
  // (200 ms) so that a starved test thread on a loaded machine is not mistaken for silence.
  auto send_servo = [&](double q0) {
    ByteWriter w;
    w.i32(200);
    w.i32(static_cast<int32_t>(q0 * 1e6));
    for (int32_t v : {-1570000, 1570000, -1570000, -1570000, 0}) w.i32(v);
    w.i32(1);
    ASSERT_TRUE(net::write_all(rev, w.data(), 50ms));
  };
  for (int i = 0; i < 150; ++i) {
    send_servo(0.2);
    std::this_thread::sleep_for(2ms);
  }
  auto snap = sim.snapshot();
  EXPECT_TRUE(snap.program_running);
  EXPECT_EQ(snap.control_mode, 1);
  EXPECT_NEAR(snap.q[0], 0.2, 1e-6);
  EXPECT_GT(snap.program.reverse_messages, 100);
  // Silence: the program's 200 ms read times out, the arm stops, the program halts.
  std::this_thread::sleep_for(700ms);
  snap = sim.snapshot();
  EXPECT_FALSE(snap.program_running);
  EXPECT_EQ(snap.program.reverse_timeouts, 1);
  EXPECT_DOUBLE_EQ(snap.qd[0], 0.0);
  bool told = false;
  for (const auto& t : snap.texts) told = told || t.find("timed out") != std::string::npos;
  EXPECT_TRUE(told);
}
