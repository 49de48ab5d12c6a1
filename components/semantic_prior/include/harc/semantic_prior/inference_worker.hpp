#pragma once
// Whole-map inference on a thread of its own, so that the semantic_prior component's executor
// stays responsive while a map is predicted (~70 ms of CPU for 256 x 256, ~0.3 s for 512 x 512
// on this machine; predict_map spreads it over the job's InferenceConfig::workers). Jobs run one at
// a time in submission order; each job's `done` is called on the worker thread with the priors or
// the reason there are none.
//
// Bounded: at most kMaxPending jobs wait (submit() refuses more). A job submitted with
// `supersedes` replaces a waiting job that also had it (a newer /semantic/map makes the older
// one's inference pointless); a running job is never interrupted for that.
// Stopping (stop() or the destructor) abandons a running inference at its next crop batch
// (predict_map's `abandon`), answers every waiting job with `abandoned`, and joins: a
// shutdown waits for one crop batch at most (~0.1 s), never for a whole map.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "harc/semantic_prior/inference.hpp"
#include "harc/semantic_prior/model.hpp"
#include "harc/semantic_prior/semantic_map.hpp"

namespace harc::semantic_prior {

struct InferenceOutcome {
  std::shared_ptr<const PriorMaps> priors;  ///< null unless the inference succeeded
  bool abandoned = false;                   ///< stopped or superseded before it finished
  std::string error;                        ///< why it failed (a bad map, a model error)
  double milliseconds = 0.0;                ///< wall time of predict_map
};

struct InferenceJob {
  SemanticMap map;
  InferenceConfig config;
  bool supersedes = false;
  std::function<void(InferenceOutcome)> done;
};

class InferenceWorker {
 public:
  static constexpr std::size_t kMaxPending = 4;

  /// Starts the thread; `model` is used by it alone from then on.
  explicit InferenceWorker(PriorModel model);
  ~InferenceWorker();
  InferenceWorker(const InferenceWorker&) = delete;
  InferenceWorker& operator=(const InferenceWorker&) = delete;

  enum class Submitted { kQueued, kSupersededOne, kRefusedFull, kRefusedStopped };
  /// Queues a job (see above). A refused job's `done` is not called.
  Submitted submit(InferenceJob job);

  /// Abandons the running job, answers the waiting ones and joins the thread. Idempotent.
  void stop();

  const ModelConfig& model_config() const { return model_config_; }

 private:
  void run();

  const ModelConfig model_config_;
  std::unique_ptr<PriorModel> model_;
  std::atomic<bool> abandon_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<InferenceJob> pending_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace harc::semantic_prior
