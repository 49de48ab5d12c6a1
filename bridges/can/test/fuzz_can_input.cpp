// libFuzzer target for everything the bridge reads from outside: cannelloni packets and
// streams, CAN frames into the CANopen master (PDO, SDO, EMCY, heartbeat, error frames), and
// device-file text. Built as `can_input_fuzz` by harc_fuzzer (clang, -DHARC_FUZZ=ON) and run
// from the repository root (it reads the device file) by tools/run-fuzzers:
//   tools/run-fuzzers 60 build-fuzz can_input_fuzz
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "harc/can/cannelloni.hpp"
#include "harc/can/device_file.hpp"
#include "harc/can/error.hpp"
#include "harc/can/walker_drives.hpp"

using namespace harc::can;
using harc::Duration;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const DeviceConfig cfg = load_device_file("deploy/walker/walker_can.yaml");
  if (size < 1) return 0;
  const uint8_t mode = data[0] % 3;
  ++data;
  --size;
  if (mode == 0) {
    // A UDP packet, then its frames into a running master, with time moving on.
    const auto pkt = cannelloni::decode_packet(data, size);
    // Whole or not at all: a malformed packet delivers nothing and is not DATA.
    if (pkt.status != cannelloni::DecodeStatus::kOk &&
        (!pkt.frames.empty() || pkt.opcode == cannelloni::kOpData)) {
      std::abort();
    }
    WalkerDrives d(cfg);
    Duration t{0};
    d.start(t);
    d.enable(t);
    for (const auto& f : pkt.frames) {
      t += Duration(3'000'000);
      d.on_frame(f, t);
      d.command_torque(static_cast<double>(f.data[0]) / 100.0 - 1.0,
                       static_cast<double>(f.data[1]) / 100.0 - 1.0, t);
      d.tick(t);
      d.take_tx();
      d.take_events();
    }
  } else if (mode == 1) {
    // The TCP stream, split at every 7th byte.
    cannelloni::StreamDecoder dec;
    std::vector<CanFrame> out;
    for (size_t i = 0; i < size; i += 7) dec.feed(data + i, size - i < 7 ? size - i : 7, out);
  } else {
    try {
      parse_device_file(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
    } catch (const DeviceFileError&) {
    }
  }
  return 0;
}
