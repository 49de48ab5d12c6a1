#include "harc/semantic_prior/inference_process.hpp"

#include <harc/base/check.hpp>

#include <malloc.h>
#include <torch/torch.h>

#include <climits>

// OpenBLAS's own thread count (libtorch's set_num_threads does not reach it). Weak: a BLAS
// other than OpenBLAS behind libblas.so.3 leaves it null, and its threads as they are.
extern "C" void openblas_set_num_threads(int num_threads) __attribute__((weak));

namespace harc::semantic_prior {

void apply_inference_process_settings(const InferenceProcessSettings& s) {
  HARC_THROW_UNLESS(s.intra_op_threads >= 1 && s.blas_threads >= 1, s.intra_op_threads,
                    s.blas_threads);
  HARC_THROW_UNLESS(s.mmap_threshold_bytes <= INT_MAX && s.trim_threshold_bytes <= INT_MAX,
                    s.mmap_threshold_bytes, s.trim_threshold_bytes);
  torch::set_num_threads(s.intra_op_threads);
  if (openblas_set_num_threads != nullptr) openblas_set_num_threads(s.blas_threads);
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(s.mmap_threshold_bytes));
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(s.trim_threshold_bytes));
}

}  // namespace harc::semantic_prior
