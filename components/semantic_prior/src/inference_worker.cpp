#include "harc/semantic_prior/inference_worker.hpp"

#include <algorithm>
#include <chrono>

namespace harc::semantic_prior {

InferenceWorker::InferenceWorker(PriorModel model)
    : model_config_(model.config()), model_(std::make_unique<PriorModel>(std::move(model))) {
  thread_ = std::thread([this] { run(); });
}

InferenceWorker::~InferenceWorker() { stop(); }

InferenceWorker::Submitted InferenceWorker::submit(InferenceJob job) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (stopping_) return Submitted::kRefusedStopped;
  Submitted result = Submitted::kQueued;
  InferenceJob replaced;
  if (job.supersedes) {
    const auto it = std::find_if(pending_.begin(), pending_.end(),
                                 [](const InferenceJob& j) { return j.supersedes; });
    if (it != pending_.end()) {
      replaced = std::move(*it);
      *it = std::move(job);
      result = Submitted::kSupersededOne;
    }
  }
  if (result == Submitted::kQueued) {
    if (pending_.size() >= kMaxPending) return Submitted::kRefusedFull;
    pending_.push_back(std::move(job));
  }
  lock.unlock();
  cv_.notify_one();
  if (replaced.done) {  // outside the lock: `done` may submit again
    InferenceOutcome o;
    o.abandoned = true;
    replaced.done(std::move(o));
  }
  return result;
}

void InferenceWorker::stop() {
  std::deque<InferenceJob> waiting;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    waiting.swap(pending_);
  }
  abandon_ = true;
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  for (auto& job : waiting) {
    InferenceOutcome o;
    o.abandoned = true;
    if (job.done) job.done(std::move(o));
  }
}

void InferenceWorker::run() {
  for (;;) {
    InferenceJob job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return stopping_ || !pending_.empty(); });
      if (stopping_) return;
      job = std::move(pending_.front());
      pending_.pop_front();
    }
    InferenceOutcome outcome;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      outcome.priors =
          std::make_shared<const PriorMaps>(predict_map(job.map, *model_, job.config, abandon_));
    } catch (const InferenceAbandoned&) {
      outcome.abandoned = true;
    } catch (const std::exception& e) {  // a bad map or a model failure: reported, not fatal
      outcome.error = e.what();
    }
    outcome.milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (job.done) job.done(std::move(outcome));
  }
}

}  // namespace harc::semantic_prior
