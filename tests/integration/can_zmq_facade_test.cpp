// The ZeroMQ facade in front of can_bridge (+ walker_can_sim), on simulated time: a REQ
// client enables, commands torque and reads the state the way old BeagleBone scripts did.
#include <gtest/gtest.h>

#include <zmq.hpp>

#include "can_rig.hpp"

namespace harc::can {
namespace {

using std::chrono::milliseconds;

TEST(CanZmqFacade, ScriptEnablesCommandsAndReadsStateOverZeroMq) {
  const uint16_t port = testing::free_port_range(2);
  const std::string rep = "tcp://127.0.0.1:" + std::to_string(port);
  const std::string pub = "tcp://127.0.0.1:" + std::to_string(port + 1);
  testing::CanRig rig(
      {"can_zmq_facade.rep_endpoint:=" + rep, "can_zmq_facade.pub_endpoint:=" + pub},
      {"can_zmq_facade"});
  rig.start();
  zmq::context_t zctx;
  zmq::socket_t req(zctx, zmq::socket_type::req);
  req.set(zmq::sockopt::rcvtimeo, 5000);
  req.connect(rep);
  zmq::socket_t sub(zctx, zmq::socket_type::sub);
  sub.set(zmq::sockopt::subscribe, "wheel_state");
  sub.set(zmq::sockopt::rcvtimeo, 50);
  sub.connect(pub);
  auto ask = [&](const std::string& text) {
    req.send(zmq::buffer(text), zmq::send_flags::none);
    zmq::message_t m;
    EXPECT_TRUE(req.recv(m, zmq::recv_flags::none)) << "no reply to " << text;
    return m.to_string();
  };
  rig.advance(milliseconds(500));  // nodes configured
  EXPECT_EQ(ask("torque 0.1 nan").rfind("error", 0), 0u) << "NaN never leaves the facade";
  EXPECT_EQ(ask("steer left").rfind("error unknown request", 0), 0u);
  const std::string en = ask("enable");
  ASSERT_EQ(en.rfind("ok", 0), 0u) << en;
  bool enabled = false;
  for (int i = 0; i < 60 && !enabled; ++i) {
    ASSERT_EQ(ask("torque 0.3 0.3"), "ok");
    rig.advance(milliseconds(10));
    enabled = ask("state").find("enabled=1") != std::string::npos;
  }
  ASSERT_TRUE(enabled);
  for (int i = 0; i < 30; ++i) {
    ask("torque 0.3 0.3");
    rig.advance(milliseconds(10));
  }
  const std::string st = ask("state");
  EXPECT_NE(st.find("tau_applied_right=0.300000"), std::string::npos) << st;
  zmq::message_t m;
  bool got_pub = false;
  for (int i = 0; i < 40 && !got_pub; ++i) {
    rig.advance(milliseconds(10));
    got_pub = static_cast<bool>(sub.recv(m, zmq::recv_flags::none)) &&
              m.to_string().rfind("wheel_state ", 0) == 0;
  }
  EXPECT_TRUE(got_pub) << "PUB wheel_state";
  // The script stops: the bridge's watchdog still applies.
  rig.advance(milliseconds(200));
  EXPECT_NE(ask("state").find("enabled=0"), std::string::npos);
  req.close();
  sub.close();
}

}  // namespace
}  // namespace harc::can
