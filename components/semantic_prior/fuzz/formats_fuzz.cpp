// libFuzzer target: the data formats a user hands in — .npy layers, SDD annotation text (then
// tracks and ground-truth priors over a small grid) and class-index PNGs. The first byte picks
// the format (so do the seeds in fuzz/corpus: 0x00 + .npy, 0x01 + annotations, 0x02 + PNG).
// Any input must parse or throw a harc::Error; never crash, hang or leak.
#include <harc/base/error.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

#include "../src/index_png.hpp"
#include "harc/semantic_prior/ground_truth.hpp"
#include "harc/semantic_prior/npy.hpp"
#include "harc/semantic_prior/sdd.hpp"

namespace sp = harc::semantic_prior;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 3) {
      case 0: (void)sp::parse_npy(bytes, "fuzz.npy"); break;
      case 1: {
        const auto rows = sp::parse_sdd_annotations(bytes, "fuzz.txt");
        const auto tracks = sp::sdd_trajectories(rows, {0.05, 30.0}, {}, "fuzz.txt");
        (void)sp::ground_truth_priors(tracks, 32, 32, 0.4);
        break;
      }
      default: (void)sp::detail::decode_index_png(bytes, "fuzz.png"); break;
    }
  } catch (const harc::Error&) {
    // rejected with a message: what bad input must get
  }
  return 0;
}
