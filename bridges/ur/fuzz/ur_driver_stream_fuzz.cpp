// libFuzzer target: a fuzzed byte stream into a running UrDriver, not only the codecs. The
// driver's RTDE and primary connections are socket pairs (through UrDriverConfig::connect),
// its External Control links real loopback connections; the input is cut into chunks, each
// sent to one of them, followed by one process() at an advancing time. After every
// process() the driver's per-poll results, its diagnostics and everything it buffers must
// stay within their bounds; it must never crash.
//
// Input: byte 0 bit 0 set = a valid RTDE handshake comes first (the stream path is reached
// at once), clear = the fuzzer's first chunk holds the handshake replies. Then chunks of
// [tag][length][bytes]: tag % 4 picks RTDE, primary, trajectory link or reverse link;
// tag / 4 is the time step in ms before the process() that follows.
#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "harc/ur/robot_state.hpp"
#include "harc/ur/rtde_codec.hpp"
#include "harc/ur/ur_driver.hpp"

using namespace harc;
using namespace harc::ur;
using namespace std::chrono_literals;

namespace {

constexpr uint16_t kRtdePort = 30004, kPrimaryPort = 30001;

void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "bound violated: %s\n", what);
    std::abort();
  }
}

/// One socket pair: the driver's end handed out by the connector (once), ours kept.
struct Pair {
  net::Socket ours, theirs;
  Pair() {
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) std::abort();
    for (int fd : fds) fcntl(fd, F_SETFL, fcntl(fd, F_GETFL, 0) | O_NONBLOCK);
    ours = net::Socket(fds[0]);
    theirs = net::Socket(fds[1]);
  }
  void send(const uint8_t* d, size_t n) {
    if (ours.valid() && n > 0) (void)::send(ours.fd(), d, n, MSG_NOSIGNAL | MSG_DONTWAIT);
  }
  void send(const std::vector<uint8_t>& b) { send(b.data(), b.size()); }
  void drain() {  // what the driver wrote (requests, inputs): read and dropped
    uint8_t buf[4096];
    while (ours.valid() && ::recv(ours.fd(), buf, sizeof buf, MSG_DONTWAIT) > 0) {
    }
  }
};

void handshake(Pair* p) {
  p->send(rtde::encode_accepted(rtde::PackageType::kRequestProtocolVersion, true));
  p->send(rtde::encode_urcontrol_version({5, 15, 0, 0}));
  rtde::SetupReply o{1, {}};
  for (auto t : output_recipe_types()) o.types.emplace_back(rtde::to_string(t));
  p->send(rtde::encode_setup_reply(rtde::PackageType::kSetupOutputs, o, true));
  p->send(rtde::encode_setup_reply(rtde::PackageType::kSetupInputs, {0, {"NOT_FOUND", "NOT_FOUND"}},
                                   true));
  p->send(rtde::encode_accepted(rtde::PackageType::kStart, true));
}

void check(const UrDriver& d, const PollResult& r, const UrDriverConfig& c) {
  require(r.states.size() <= c.read_budget.max_frames, "states per poll");
  require(r.logs.size() <= 65, "diagnostics per poll");  // capacity 64 + the summary line
  require(r.trajectory_results.size() <= c.link_read_max / 4 + 4, "trajectory results per poll");
  // RTDE: one package (u16 size) + one chunk; primary: one packet + one chunk; the links;
  // the script sender's clients.
  require(d.buffered() <= 65535 + primary::kMaxPacketSize + 2 * c.read_budget.chunk +
                              3 * c.link_read_max + c.script_sender.max_clients,
          "bytes buffered in the driver");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  Pair rtde, primary;
  bool rtde_given = false, primary_given = false;
  if (data[0] & 1) handshake(&rtde);

  UrDriverConfig c;
  c.reverse_port = c.script_sender_port = c.trajectory_port = c.script_command_port = 0;
  c.io_timeout = 2ms;  // a stalled handshake costs the fuzzer little
  c.reconnect_min = 1ms;
  c.read_budget.max_frames = 64;  // small budgets reach the "budget spent" paths often
  c.read_budget.max_bytes = 2048;
  c.read_budget.chunk = 512;
  c.link_read_max = 256;
  c.connect = [&](const std::string&, uint16_t port, std::chrono::milliseconds,
                  std::string* error) {
    // One connection each: a reconnect after the driver dropped the stream is refused.
    if (port == kRtdePort && !rtde_given) {
      rtde_given = true;
      return std::move(rtde.theirs);
    }
    if (port == kPrimaryPort && !primary_given) {
      primary_given = true;
      return std::move(primary.theirs);
    }
    *error = "refused";
    return net::Socket();
  };
  UrDriver driver(c);
  std::string error;
  net::Socket trajectory = net::connect_tcp("127.0.0.1", driver.trajectory_port(), 100ms, &error);
  net::Socket reverse = net::connect_tcp("127.0.0.1", driver.reverse_port(), 100ms, &error);

  Duration now = 1s;
  auto step = [&] {
    const PollResult r = driver.process(now);
    check(driver, r, c);
    rtde.drain();
    primary.drain();
  };
  // No process() before the first chunk: without the canned handshake, that chunk is what
  // the driver's setup reads.
  size_t pos = 1;
  while (pos + 2 <= size) {
    const uint8_t tag = data[pos];
    const size_t len = std::min<size_t>(data[pos + 1], size - pos - 2);
    const uint8_t* bytes = data + pos + 2;
    pos += 2 + len;
    switch (tag % 4) {
      case 0: rtde.send(bytes, len); break;
      case 1: primary.send(bytes, len); break;
      case 2:
        if (trajectory.valid()) (void)::send(trajectory.fd(), bytes, len, MSG_NOSIGNAL);
        break;
      case 3:
        if (reverse.valid()) (void)::send(reverse.fd(), bytes, len, MSG_NOSIGNAL);
        break;
    }
    now += std::chrono::milliseconds(tag / 4);
    step();
  }
  // Whatever is still buffered is worked off within its budget, a few polls at most.
  for (int i = 0; i < 4; ++i) {
    now += 2ms;
    step();
  }
  return 0;
}
