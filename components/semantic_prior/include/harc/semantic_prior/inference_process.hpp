#pragma once
// The process-wide settings whole-map inference runs with on this CPU, in one place. They
// change the whole process (every thread, every library sharing libtorch, OpenBLAS and
// glibc's allocator), so only a process's owner applies them, once, at start-up: the
// semantic_prior component's constructor, the tools' and benchmarks' main. The model loader
// (PriorModel::load) and predict_map change no process state.
//
// Why each (measured: docs/semantic_prior.md, "Whole-map inference speed"):
//  - libtorch's intra-op (OpenMP) threads and OpenBLAS's pthreads pool, set to the same count
//    (libtorch's set_num_threads does not reach OpenBLAS): idle pool workers spin in
//    sched_yield on a busy 2-core machine. predict_map uses both cores by splitting the crops
//    over InferenceConfig::workers threads, each running single-threaded libtorch, so the
//    default is 1.
//  - glibc keeps the ~10 MB of activations a forward pass frees (M_MMAP_THRESHOLD 32 MiB,
//    M_TRIM_THRESHOLD 256 MiB) instead of returning them to the kernel and page-faulting them
//    back on the next batch.
#include <cstddef>

namespace harc::semantic_prior {

/// Threads a process gives whole-map inference by default (InferenceConfig::workers in the
/// semantic_prior component and the tools): both cores of the 2-core target machine.
constexpr int kDefaultInferenceThreads = 2;

struct InferenceProcessSettings {
  int intra_op_threads = 1;  ///< libtorch (OpenMP) threads per operation
  int blas_threads = 1;      ///< OpenBLAS's own pool (when OpenBLAS is the BLAS)
  std::size_t mmap_threshold_bytes = 32U << 20;   ///< glibc M_MMAP_THRESHOLD
  std::size_t trim_threshold_bytes = 256U << 20;  ///< glibc M_TRIM_THRESHOLD
};

/// Applies `s` to the whole process; call before inference starts on any thread (a thread that
/// already ran libtorch keeps its OpenMP thread count).
/// @throws harc::InvalidArgument for a thread count < 1 or a threshold over INT_MAX.
void apply_inference_process_settings(const InferenceProcessSettings& s);

}  // namespace harc::semantic_prior
