// Component semantic_prior — the DDS shell around whole-map inference (issue 14 item 6).
//   in:  /semantic/map     harc_msgs/SemanticMap   latched
//   out: /semantic/priors  harc_msgs/PriorLayers   latched; the priors of the latest map, with
//        the map message's header (stamp and frame say which map they belong to)
//   service: ~/predict (/semantic_prior/predict)  harc_msgs/Predict: the priors of the map in
//        the request, success false and the reason for a refused map
//   parameters: model_dir (a folder holding model.pt, or a model file; empty: the shipped
//        model in HARC_SEMANTIC_PRIOR_MODEL_DIR), stride (px between crops, 1..crop, run-time
//        changeable: the latest map is predicted again), threads (the crops of a map are split over
//        this many threads), cache_size,
//        predict_wait_s, max_cells (a larger map is refused with the reason: its priors,
//        12 bytes a cell, would be a sample of over 12 MiB at the default 2^20)
//   health: counters maps_received, map_rejected, cache_hits, cache_misses, inferences,
//        inference_failed, inference_abandoned, superseded, busy_refused, priors_published,
//        predict_requests, predict_refused, predict_busy; gauges inference_last_us and
//        inference_p50_us (over the last 64 inferences).
// Inference runs on an InferenceWorker thread (and `threads` - 1 helpers it starts per map);
// results come back to the executor (post) and go through the cache (prior_cache.hpp), so a
// republished map is answered at once. Start-up applies the process-wide inference settings
// (inference_process.hpp: libtorch and OpenBLAS single-threaded per call, glibc's allocator
// thresholds) before the model is loaded: they are this process's, not the model loader's.
// The runtime's services answer synchronously, so a predict request for a map not cached
// must not wait for its inference on the executor: it starts the inference (or joins the one
// already running for the same map and stride), waits at most predict_wait_s (0.05 s: a
// small map's inference finishes within it), and otherwise answers success false, "busy:
// ... retry"; the finished inference lands in the cache, so the retry is answered at once.
#include <harc/base/data_path.hpp>
#include <harc/base/error.hpp>
#include <harc/msg/semantic.hpp>
#include <harc/runtime/component.hpp>
#include <harc/runtime/registry.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <future>
#include <memory>
#include <optional>
#include <vector>

#include "harc/semantic_prior/inference_process.hpp"
#include "harc/semantic_prior/inference_worker.hpp"
#include "harc/semantic_prior/prior_cache.hpp"
#include "harc/semantic_prior/semantic_msg.hpp"

// The shipped model, under the data root (harc::data_path).
#define HARC_SEMANTIC_PRIOR_MODEL_DIR "components/semantic_prior/models"

namespace harc::semantic_prior {

class SemanticPriorComponent final : public Component {
 public:
  explicit SemanticPriorComponent(ComponentContext& ctx) : Component(ctx) {
    std::string model_dir = declare_parameter("model_dir", "",
                                              "folder holding model.pt, or a model file; empty: "
                                              "the shipped " HARC_SEMANTIC_PRIOR_MODEL_DIR);
    stride_ = declare_parameter("stride", 32, "px between crop origins, 1..crop (run time)",
                                range(1, 1024).dynamic());
    inference_.workers = declare_parameter(
        "threads", kDefaultInferenceThreads,
        "threads a map's crops are split over (each runs libtorch single-threaded)",
        range(1, kMaxInferenceWorkers));
    const int cache_size =
        declare_parameter("cache_size", 8, "whole-map results kept, by map content", range(1, 64));
    max_cells_ = declare_parameter(
        "max_cells", 1 << 20,
        "largest map served, cells (priors are 12 B a cell: 2^20 = 1024 x 1024, 12 MiB)",
        range(1, static_cast<double>(kMaxGridCells)));
    predict_wait_ = from_seconds(declare_parameter(
        "predict_wait_s", 0.05,
        "longest a predict request for an uncached map holds the executor, s; then: busy, retry",
        range(0.0, 0.5)));
    if (listing_only()) return;
    if (model_dir.empty()) model_dir = data_path(HARC_SEMANTIC_PRIOR_MODEL_DIR);
    std::filesystem::path model_path(model_dir);
    if (std::filesystem::is_directory(model_path)) model_path /= "model.pt";
    apply_inference_process_settings(InferenceProcessSettings{});
    try {
      worker_ = std::make_unique<InferenceWorker>(PriorModel::load(model_path.string()));
    } catch (const Error& e) {  // a missing or foreign model file is a configuration error
      parameter_error("model_dir", e.what());
    }
    crop_ = worker_->model_config().crop;
    if (stride_ > crop_) parameter_error("stride", str(stride_, " > the model's crop ", crop_));
    cache_ = std::make_unique<PriorCache>(static_cast<std::size_t>(cache_size));
    parameters().set_validator("stride", [this](const ParameterValue& v) {
      const auto s = std::get<int64_t>(v);
      return s > crop_
                 ? std::optional<std::string>(str("stride ", s, " > the model's crop ", crop_))
                 : std::nullopt;
    });
    parameters().on_change("stride", [this](const ParameterValue& v) {
      stride_ = static_cast<int>(std::get<int64_t>(v));
      if (latest_) on_map(*latest_, latest_header_);
    });
    log().info("model ", model_path.string(), " (", to_string(worker_->model_config().kind),
               ", crop ", crop_, "), stride ", stride_);

    priors_pub_ = create_publisher<harc_msgs::msg::PriorLayers>("/semantic/priors", qos::latched());
    create_subscription<harc_msgs::msg::SemanticMap>(
        "/semantic/map", qos::latched(), [this](const harc_msgs::msg::SemanticMap& m) {
          count("maps_received");
          std::string why;
          auto map = map_from_msg(m, &why);
          if (!map) {
            count("map_rejected");
            report_error("/semantic/map refused: " + why);
            return;
          }
          if (const auto too_big = over_limit(*map)) {
            count("map_rejected");
            report_error("/semantic/map refused: " + *too_big);
            return;
          }
          latest_ = std::make_shared<const SemanticMap>(std::move(*map));
          latest_header_ = m.header();
          ++latest_id_;
          on_map(*latest_, latest_header_);
        });
    create_service<harc_msgs::srv::Predict>(
        "~/predict",
        [this](const harc_msgs::srv::Predict::Request& req) { return on_predict(req); });
  }

  ~SemanticPriorComponent() override {
    if (worker_) worker_->stop();  // abandons a running inference: ~one crop batch
  }

 private:
  using Header = std_msgs::msg::Header;

  void on_map(const SemanticMap& map, const Header& header) {
    if (auto priors = cache_->find(map, stride_)) {
      count("cache_hits");
      publish(*priors, map, header);
      return;
    }
    count("cache_misses");
    InferenceJob job;
    job.map = map;
    job.config = inference_config(stride_);
    job.supersedes = true;
    const std::uint64_t id = latest_id_;
    const int stride = stride_;
    auto map_copy = std::make_shared<const SemanticMap>(map);
    job.done = [this, id, stride, map_copy, header](InferenceOutcome o) {
      executor().post([this, id, stride, map_copy, header, o = std::move(o)] {
        on_inferred(o, *map_copy, stride);
        if (o.priors && id == latest_id_ && stride == stride_)
          publish(*o.priors, *map_copy, header);
      });
    };
    switch (worker_->submit(std::move(job))) {
      case InferenceWorker::Submitted::kSupersededOne: count("superseded"); break;
      case InferenceWorker::Submitted::kRefusedFull:
        count("busy_refused");
        report_error("inference queue full: /semantic/map dropped");
        break;
      default: break;
    }
  }

  /// Bookkeeping of one finished inference (executor thread): counters, gauges, the cache.
  void on_inferred(const InferenceOutcome& o, const SemanticMap& map, int stride) {
    if (o.abandoned) {
      count("inference_abandoned");
      return;
    }
    if (!o.priors) {
      count("inference_failed");
      report_error("inference failed: " + o.error);
      return;
    }
    count("inferences");
    cache_->insert(map, stride, o.priors);
    recent_ms_.push_back(o.milliseconds);
    if (recent_ms_.size() > kLatencyWindow) recent_ms_.pop_front();
    set_gauge("inference_last_us", static_cast<int64_t>(o.milliseconds * 1e3));
    set_gauge("inference_p50_us", static_cast<int64_t>(recent_p50_ms() * 1e3));
  }

  void publish(const PriorMaps& priors, const SemanticMap& map, const Header& header) {
    if (priors_pub_.publish(priors_to_msg(priors, map, header))) count("priors_published");
  }

  harc_msgs::srv::Predict::Response on_predict(const harc_msgs::srv::Predict::Request& req) {
    count("predict_requests");
    harc_msgs::srv::Predict::Response rep;
    auto refuse = [&](const std::string& why) {
      count("predict_refused");
      rep.success(false);
      rep.message(why);
      return rep;
    };
    std::string why;
    const auto map = map_from_msg(req.semantic_map(), &why);
    if (!map) return refuse("map refused: " + why);
    if (const auto too_big = over_limit(*map)) return refuse("map refused: " + *too_big);
    const int stride = stride_;
    std::shared_ptr<const PriorMaps> priors = cache_->find(*map, stride);
    if (priors) {
      count("cache_hits");
    } else {
      count("cache_misses");
      const auto result = predict_in_flight(*map, stride);
      if (!result) return refuse("busy: the inference queue is full; retry");
      if (result->wait_for(predict_wait_) != std::future_status::ready) {
        count("predict_busy");  // not refused: the retry gets the priors
        rep.success(false);
        rep.message(str("busy: this map's inference is under way (p50 ",
                        std::lround(recent_p50_ms()), " ms a map); retry"));
        return rep;
      }
      const InferenceOutcome& o = result->get();
      if (!o.priors) return refuse(o.abandoned ? "inference abandoned" : o.error);
      priors = o.priors;
    }
    rep.success(true);
    rep.message(str(map->width, " x ", map->height, ", stride ", stride));
    rep.priors(priors_to_msg(*priors, *map, req.semantic_map().header()));
    return rep;
  }

  /// The result of the inference of `map` at `stride` for predict requests: the one already
  /// running, or a new one; nullopt when the worker's queue is full. A finished inference is
  /// booked (on_inferred: counters, cache) on the executor and leaves the in-flight list.
  std::optional<std::shared_future<InferenceOutcome>> predict_in_flight(const SemanticMap& map,
                                                                        int stride) {
    for (const auto& f : in_flight_)
      if (f.stride == stride && same_map_key(*f.map, map)) return f.result;
    auto promise = std::make_shared<std::promise<InferenceOutcome>>();
    InFlight entry{std::make_shared<const SemanticMap>(map), stride, promise->get_future().share(),
                   ++in_flight_ids_};
    InferenceJob job;
    job.map = map;
    job.config = inference_config(stride);
    job.done = [this, promise, entry](InferenceOutcome o) {
      promise->set_value(o);
      executor().post([this, entry, o = std::move(o)] {
        on_inferred(o, *entry.map, entry.stride);
        in_flight_.erase(std::remove_if(in_flight_.begin(), in_flight_.end(),
                                        [&](const InFlight& f) { return f.id == entry.id; }),
                         in_flight_.end());
      });
    };
    if (worker_->submit(std::move(job)) != InferenceWorker::Submitted::kQueued) return std::nullopt;
    in_flight_.push_back(entry);
    return entry.result;
  }

  InferenceConfig inference_config(int stride) const {
    InferenceConfig c = inference_;
    c.stride = stride;
    return c;
  }

  /// The median of the last kLatencyWindow inference times, ms (0 before the first).
  double recent_p50_ms() const {
    if (recent_ms_.empty()) return 0.0;
    std::vector<double> sorted(recent_ms_.begin(), recent_ms_.end());
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    return sorted[sorted.size() / 2];
  }

  std::optional<std::string> over_limit(const SemanticMap& map) const {
    const std::int64_t cells = std::int64_t{map.width} * map.height;
    if (cells <= max_cells_) return std::nullopt;
    return str(map.width, " x ", map.height, " = ", cells, " cells, over max_cells ", max_cells_,
               " (", 12 * cells, " bytes of priors)");
  }

  /// A counter holding a value rather than a count (the health message has counters only).
  void set_gauge(const std::string& name, int64_t value) {
    int64_t& shown = gauges_[name];
    count(name, value - shown);
    shown = value;
  }

  static constexpr std::size_t kLatencyWindow = 64;

  /// A predict request's inference under way (executor thread only).
  struct InFlight {
    std::shared_ptr<const SemanticMap> map;
    int stride = 0;
    std::shared_future<InferenceOutcome> result;
    std::uint64_t id = 0;
  };

  std::unique_ptr<InferenceWorker> worker_;
  std::unique_ptr<PriorCache> cache_;
  int crop_ = 64;
  int stride_ = 32;
  InferenceConfig inference_;  ///< workers and batch; the stride is stride_
  std::int64_t max_cells_ = 1 << 20;
  Duration predict_wait_ = std::chrono::milliseconds(50);
  std::vector<InFlight> in_flight_;
  std::uint64_t in_flight_ids_ = 0;
  std::shared_ptr<const SemanticMap> latest_;
  Header latest_header_;
  std::uint64_t latest_id_ = 0;
  std::deque<double> recent_ms_;
  std::map<std::string, int64_t> gauges_;
  Publisher<harc_msgs::msg::PriorLayers> priors_pub_;
};

}  // namespace harc::semantic_prior

HARC_REGISTER_COMPONENT(harc::semantic_prior::SemanticPriorComponent, "semantic_prior")
