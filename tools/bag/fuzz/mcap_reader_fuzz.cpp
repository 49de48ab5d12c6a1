// libFuzzer target: arbitrary bytes as an MCAP bag through the reader (summary section,
// scan, every record inside chunks). Must end in messages, a problem() or a BagError,
// never a crash or a hang. The input becomes a memfd so the reader opens a real regular
// file, as `harc bag play|info` does.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "harc/bag/mcap_reader.hpp"

using namespace harc::bag;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const int fd = memfd_create("mcap_fuzz", MFD_CLOEXEC);
  if (fd < 0) return 0;
  if (write(fd, data, size) == static_cast<ssize_t>(size)) {
    try {
      McapReader r("/proc/self/fd/" + std::to_string(fd));
      (void)r.summary();
      uint64_t bytes = 0;
      r.read_messages([&](const MessageView& m) {
        bytes += m.size;
        return true;
      });
      (void)r.problem();
    } catch (const BagError&) {
    }
  }
  close(fd);
  return 0;
}
