// libFuzzer target for the stateful path: a running WalkerDrives (NodeManager,
// TorqueSupervisor, BusMonitor) joined to the simulated walker (tools/sim/walker_can), fed a
// fuzzed stream of operations — time steps, torque commands (NaN, out of range), service
// calls, liveliness loss, forged frames and error frames into the master, and the
// simulator's faults (EMCY, heartbeat loss, bus-off). The first byte picks the link
// (SocketCAN or a tunnel). After every operation it checks invariants that could fail:
//  * the torque in the last RPDO of each drive is 0 unless torque is active, and never
//    beyond the drive's max_torque_nm;
//  * a local bus-off controller sends nothing; no torque while a drive is in Fault, a drive
//    is lost, or the bus is off;
//  * the wheel state is finite and tau_applied within the limits;
//  * frames per operation, events, counters and EMCY histories stay bounded.
// Built as `can_walker_drives_fuzz` (clang, -DHARC_FUZZ=ON); tools/run-fuzzers runs it from
// the repository root (it reads the device file).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "harc/can/device_file.hpp"
#include "harc/can/pdo.hpp"
#include "harc/can/walker_drives.hpp"
#include "harc/walker_can_sim/walker_sim.hpp"

using namespace harc::can;
using harc::Duration;

namespace {

#define CHECK(cond)                                                                      \
  do {                                                                                   \
    if (!(cond)) {                                                                       \
      std::fprintf(stderr, "invariant failed: %s (%s:%d)\n", #cond, __FILE__, __LINE__); \
      std::abort();                                                                      \
    }                                                                                    \
  } while (0)

class Input {
 public:
  Input(const uint8_t* d, size_t n) : d_(d), n_(n) {}
  bool empty() const { return n_ == 0; }
  uint8_t u8() {
    if (n_ == 0) return 0;
    --n_;
    return *d_++;
  }
  uint16_t u16() { return static_cast<uint16_t>(u8() | (u8() << 8)); }

 private:
  const uint8_t* d_;
  size_t n_;
};

double torque_from(Input& in) {
  const uint8_t kind = in.u8();
  if (kind == 0xFF) return std::numeric_limits<double>::quiet_NaN();
  if (kind == 0xFE) return std::numeric_limits<double>::infinity();
  return static_cast<int16_t>(in.u16()) / 4096.0;  // about ±8 N·m: clamped and rejected too
}

struct Harness {
  explicit Harness(const DeviceConfig& c) : cfg(c), master(c) {
    sim.start(t);
    master.start(t);
  }
  DeviceConfig cfg;
  WalkerDrives master;
  harc::walker_can_sim::WalkerSim sim;
  Duration t{0};

  // Checks the frames the master just sent: nothing from a bus-off local controller, and the
  // last torque (per mille) of each drive's RPDO within its limit and 0 unless torque is on.
  void check_tx(const std::vector<CanFrame>& tx) {
    CHECK(tx.size() <= 512);
    const bool local = cfg.transport.rfind("socketcan:", 0) == 0;
    if (local && master.bus().state == BusState::kBusOff) CHECK(tx.empty());
    for (int d = 0; d < 2; ++d) {
      const DriveConfig& dc = cfg.drives[d];
      std::optional<int64_t> last;
      for (const CanFrame& f : tx) {
        for (const PdoConfig& p : dc.rpdos) {
          if (f.error || f.id != pdo_cob_id(p, dc.node_id)) continue;
          const auto v = pdo_unpack(p, f);
          CHECK(v.has_value());  // the master's own RPDOs always have the mapped length
          for (std::size_t k = 0; k < p.entries.size(); ++k) {
            if (p.entries[k].index == 0x6071) last = (*v)[k];
          }
        }
      }
      if (!last) continue;
      const double limit_pm = dc.max_torque_nm / dc.rated_torque_nm * 1000.0 + 1.0;
      CHECK(std::fabs(static_cast<double>(*last)) <= limit_pm);
      if (*last != 0) {
        CHECK(master.torque_active());
        CHECK(master.bus().state != BusState::kBusOff);
        for (int k = 0; k < 2; ++k) {
          CHECK(master.nodes()[k].drive == DriveState::kOperationEnabled);
          CHECK(master.nodes()[k].configured && !master.nodes()[k].lost);
        }
      }
    }
  }

  void check_state() {
    const WheelValues w = master.wheel_state();
    for (int d = 0; d < 2; ++d) {
      CHECK(std::isfinite(w.alpha[d]) && std::isfinite(w.alpha_rate[d]));
      CHECK(std::isfinite(w.torque_actual[d]) && std::isfinite(w.wheel_speed[d]));
      CHECK(std::isfinite(w.tau_applied[d]));
      CHECK(std::fabs(w.tau_applied[d]) <= cfg.drives[d].max_torque_nm + 1e-9);
    }
    CHECK(master.counters().size() <= 64);
    for (const NodeStatus& n : master.nodes()) {
      CHECK(n.emcy.size() <= static_cast<std::size_t>(cfg.emcy_history));
    }
    CHECK(master.take_events().size() <= 257);  // Diagnostics' bound + "N suppressed"
  }

  // Frames both ways until quiet (as an ideal bus). What the master sends is checked right
  // after the call that produced it, against the state that call left.
  void flush() {
    std::vector<CanFrame> tx = master.take_tx();
    for (int round = 0; round < 64; ++round) {
      check_tx(tx);
      for (const CanFrame& f : tx) sim.on_frame(f, t);
      const std::vector<CanFrame> rx = sim.take_tx(t);
      if (rx.empty()) break;
      tx.clear();
      for (const CanFrame& f : rx) {
        master.on_frame(f, t);
        const std::vector<CanFrame> more = master.take_tx();
        check_tx(more);
        tx.insert(tx.end(), more.begin(), more.end());
      }
      for (const CanFrame& f : tx) sim.on_frame(f, t);
      tx.clear();
    }
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const DeviceConfig shipped = load_device_file("deploy/walker/walker_can.yaml");
  Input in(data, size);
  DeviceConfig cfg = shipped;
  if (in.u8() & 1) cfg.transport = "socketcan:can0";
  Harness h(cfg);
  // Start-up as the bridge does it: every node configured, then the stream takes over.
  const auto configured = [&h] {
    for (const NodeStatus& n : h.master.nodes())
      if (!n.configured) return false;
    return true;
  };
  for (int i = 0; i < 300 && !configured(); ++i) {
    h.t += Duration(1'000'000);
    h.sim.tick(h.t);
    h.master.tick(h.t);
    h.flush();
  }
  for (int ops = 0; ops < 4000 && !in.empty(); ++ops) {
    const uint8_t op = in.u8();
    switch (op % 12) {
      case 0:
      case 1:
      case 2: {  // time passes: 1..256 ms in 1 ms steps
        const int steps = 1 + in.u8();
        for (int i = 0; i < steps; ++i) {
          h.t += Duration(1'000'000);
          h.sim.tick(h.t);
          h.master.tick(h.t);
          h.flush();
        }
        break;
      }
      case 3:
      case 4: {
        const double r = torque_from(in), l = torque_from(in);
        h.master.command_torque(r, l, h.t);
        break;
      }
      case 5: h.master.enable(h.t); break;
      case 6: h.master.disable(h.t); break;
      case 7: h.master.fault_reset(h.t); break;
      case 8: h.master.command_stream_lost(h.t); break;
      case 9: {  // a forged or broken frame straight into the master
        CanFrame f;
        f.id = in.u16() & kSffMask;
        f.rtr = (op & 0x10) != 0;
        f.len = in.u8() % 9;
        for (int k = 0; k < 8; ++k) f.data[k] = in.u8();
        h.master.on_frame(f, h.t);
        break;
      }
      case 10: {  // an error frame (bus-off, restarted, passive, ...)
        const uint32_t cls = in.u16() & 0x1FF;
        h.master.on_frame(CanFrame::make_error(cls, in.u8(), in.u8(), in.u8()), h.t);
        break;
      }
      case 11: {  // the simulator's faults
        const uint8_t which = in.u8();
        const uint8_t node = static_cast<uint8_t>(1 + which % 4);
        if (which & 0x40) {
          h.sim.inject_bus_off(Duration(1'000'000LL * (1 + in.u8())), h.t);
        } else if (which & 0x20) {
          h.sim.inject_heartbeat_loss(node, Duration(1'000'000LL * (1 + in.u8())), h.t);
        } else {
          h.sim.inject_emcy(node, in.u16(), h.t);
        }
        break;
      }
    }
    h.flush();
    h.check_state();
  }
  return 0;
}
