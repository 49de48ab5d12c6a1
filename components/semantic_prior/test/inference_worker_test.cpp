// The inference worker: a job gives what predict_map gives, a newer superseding job replaces
// a waiting one, the queue is bounded, and stop() abandons a running inference at its next
// crop batch instead of finishing the map.
#include "harc/semantic_prior/inference_worker.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <thread>

#include "model_test_scene.hpp"

namespace harc::semantic_prior {
namespace {

using namespace std::chrono_literals;

struct Collected {
  std::promise<InferenceOutcome> promise;
  std::future<InferenceOutcome> future = promise.get_future();
  InferenceJob job(const SemanticMap& map, int stride, bool supersedes = false) {
    InferenceJob j;
    j.map = map;
    j.config.stride = stride;
    j.supersedes = supersedes;
    j.done = [this](InferenceOutcome o) { promise.set_value(std::move(o)); };
    return j;
  }
};

TEST(InferenceWorker, AJobGivesWhatPredictMapGives) {
  const ModelConfig cfg = testing::tiny_vit();
  const SemanticMap map = testing::stripe_scene(40, 52, 3).map;
  InferenceConfig ic;
  ic.stride = 5;
  const PriorMaps expected = predict_map(map, PriorModel(cfg, 7), ic);
  InferenceWorker worker(PriorModel(cfg, 7));
  Collected c;
  ASSERT_EQ(worker.submit(c.job(map, 5)), InferenceWorker::Submitted::kQueued);
  ASSERT_EQ(c.future.wait_for(30s), std::future_status::ready);
  const InferenceOutcome o = c.future.get();
  ASSERT_TRUE(o.priors) << o.error;
  EXPECT_FALSE(o.abandoned);
  EXPECT_GT(o.milliseconds, 0.0);
  EXPECT_EQ(o.priors->occupancy.values, expected.occupancy.values);
  EXPECT_EQ(o.priors->stop.values, expected.stop.values);
  EXPECT_EQ(o.priors->speed.values, expected.speed.values);
}

TEST(InferenceWorker, ABadMapIsAnErrorNotACrash) {
  InferenceWorker worker(PriorModel(testing::tiny_vit(), 1));
  SemanticMap bad = testing::stripe_scene(20, 20, 1).map;
  bad.cells[17] = 42;
  Collected c;
  worker.submit(c.job(bad, 8));
  ASSERT_EQ(c.future.wait_for(30s), std::future_status::ready);
  const InferenceOutcome o = c.future.get();
  EXPECT_FALSE(o.priors);
  EXPECT_FALSE(o.error.empty());
}

TEST(InferenceWorker, SupersedingReplacesTheWaitingJobAndTheQueueIsBounded) {
  InferenceWorker worker(PriorModel(testing::tiny_vit(), 1));
  const SemanticMap big = testing::stripe_scene(256, 256, 2).map;  // stride 1: ~60k crops
  const SemanticMap small = testing::stripe_scene(20, 20, 2).map;
  Collected running, older, newer;
  worker.submit(running.job(big, 1));
  std::this_thread::sleep_for(200ms);  // the worker has taken it: nothing waits
  EXPECT_EQ(worker.submit(older.job(small, 8, true)), InferenceWorker::Submitted::kQueued);
  EXPECT_EQ(worker.submit(newer.job(small, 8, true)), InferenceWorker::Submitted::kSupersededOne);
  ASSERT_EQ(older.future.wait_for(1s), std::future_status::ready);
  EXPECT_TRUE(older.future.get().abandoned);
  Collected fill[InferenceWorker::kMaxPending];
  std::size_t queued = 1;  // `newer`
  for (auto& f : fill)
    if (worker.submit(f.job(small, 8)) == InferenceWorker::Submitted::kQueued) ++queued;
  EXPECT_EQ(queued, InferenceWorker::kMaxPending);
  worker.stop();
  EXPECT_TRUE(running.future.get().abandoned);
  EXPECT_TRUE(newer.future.get().abandoned);
}

TEST(InferenceWorker, StopAbandonsARunningInferenceWithinACropBatch) {
  // The shipped model's size (ViT, crop 64) on a 256 x 256 map at stride 4: 2401 crops, far
  // longer than a second on this machine; stop() must return after one batch of 32.
  InferenceWorker worker(PriorModel(ModelConfig{}, 1));
  const SemanticMap map = testing::stripe_scene(256, 256, 4).map;
  Collected c;
  worker.submit(c.job(map, 4));
  std::this_thread::sleep_for(300ms);  // the inference is under way
  const auto t0 = std::chrono::steady_clock::now();
  worker.stop();
  const double stop_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const InferenceOutcome o = c.future.get();
  EXPECT_TRUE(o.abandoned);
  EXPECT_FALSE(o.priors);
  EXPECT_LT(stop_s, 1.0);
  EXPECT_EQ(worker.submit(c.job(map, 4)), InferenceWorker::Submitted::kRefusedStopped);
}

}  // namespace
}  // namespace harc::semantic_prior
