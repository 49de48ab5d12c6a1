// libFuzzer target: arbitrary text through the one YAML reader and the deployment loader
// (shapes, names, dependency checks, start order, DDS profile). Every input must end in a
// model or a harc::Error, never a crash, a hang or another exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "harc/launch/dds_profile.hpp"
#include "harc/launch/deployment.hpp"

using namespace harc::launch;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const Deployment d = parse_deployment(text, "fuzz.yaml");
    for (const auto* p : start_order(d, "")) (void)p;
    (void)dds_profile_xml(d, d.hosts.front().name);
  } catch (const harc::Error&) {
  }
  return 0;
}
