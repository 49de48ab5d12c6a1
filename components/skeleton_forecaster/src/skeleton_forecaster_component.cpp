// Component skeleton_forecaster — the DDS shell around OnlineForecaster.
//   in:  /human/skeleton (harc_msgs/Skeleton, sensor QoS, 30 Hz)
//   out: /human/skeleton_forecast (harc_msgs/SkeletonForecast, sensor QoS), one per accepted
//        frame once 12 frames are observed, published from the same callback (so within the
//        frame period while predict() is well under 33 ms)
//   parameters: method, model_file, hypotheses (GMM only uses its model's K), threads, fps,
//        max_interpolated_frames
//   counters: forecasts, warming_up, duplicate, out_of_order, rejected, person_lost,
//        gap_reset, predict_over_budget
// harc/skeleton headers (Eigen) first: see skeleton_msg.hpp
#include "harc/skeleton/error.hpp"
#include "harc/skeleton/forecaster_factory.hpp"
#include "harc/skeleton/skeleton_msg.hpp"
// (keep this order)
#include <harc/base/data_path.hpp>
#include <harc/runtime/component.hpp>
#include <harc/runtime/registry.hpp>

#include <chrono>

// The committed models, under the data root (harc::data_path).
#define HARC_SKELETON_MODEL_DIR "components/skeleton_forecaster/models"

namespace harc::skeleton {

class SkeletonForecasterComponent final : public harc::Component {
 public:
  explicit SkeletonForecasterComponent(harc::ComponentContext& ctx) : Component(ctx) {
    method_name_ =
        declare_parameter("method", kDefaultMethod, "forecasting method",
                          harc::one_of({"zero_velocity", "constant_velocity", "gmm", "gmm_guarded",
                                        "knn", "knn_guarded", "dct_mlp"}));
    std::string model = declare_parameter("model_file", "",
                                          "model of a learned method; empty: the "
                                          "committed default in " HARC_SKELETON_MODEL_DIR,
                                          harc::file_path());
    const int threads =
        declare_parameter("threads", 1, "libtorch threads (dct_mlp)", harc::range(1, 16));
    OnlineConfig oc;
    oc.fps = declare_parameter(
        "fps", 30.0, "skeleton frame rate, Hz (the models are trained at 30)", harc::range(25, 35));
    oc.max_interpolated_frames = declare_parameter(
        "max_interpolated_frames", 3, "missing frames bridged by interpolation; longer gaps reset",
        harc::range(0, 10));
    if (model.empty())
      model = default_model_path(method_name_, harc::data_path(HARC_SKELETON_MODEL_DIR));
    if (listing_only()) return;
    method_ =
        make_forecaster(method_name_, model, threads);  // a bad model file is a start-up error
    online_ = std::make_unique<OnlineForecaster>(*method_, oc);
    budget_s_ = 1.0 / oc.fps;
    pub_ = create_publisher<harc_msgs::msg::SkeletonForecast>("/human/skeleton_forecast",
                                                              harc::qos::sensor());
    create_subscription<harc_msgs::msg::Skeleton>(
        "/human/skeleton", harc::qos::sensor(10),
        [this](const harc_msgs::msg::Skeleton& m) { on_skeleton(m); });
  }

 private:
  void on_skeleton(const harc_msgs::msg::Skeleton& msg) {
    Forecast f;
    std::string why;
    const auto t0 = std::chrono::steady_clock::now();
    OnlineStatus st;
    try {
      st = online_->push(from_msg(msg), &f, &why);
    } catch (const std::exception& e) {  // a method failure must not take the process down
      count("predict_failed");
      report_error(std::string("forecast failed: ") + e.what());
      return;
    }
    count(to_string(st) + std::string(st == OnlineStatus::kForecast ? "s" : ""));
    if (st == OnlineStatus::kRejected) {
      report_error("rejected /human/skeleton: " + why);
      return;
    }
    if (st != OnlineStatus::kForecast) return;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > budget_s_)
      count("predict_over_budget");
    pub_.publish(to_msg(f, msg.header(), msg.person_id(), method_name_));
  }

  std::string method_name_;
  std::unique_ptr<Forecaster> method_;
  std::unique_ptr<OnlineForecaster> online_;
  double budget_s_ = 1.0 / 30.0;
  harc::Publisher<harc_msgs::msg::SkeletonForecast> pub_;
};

}  // namespace harc::skeleton

HARC_REGISTER_COMPONENT(harc::skeleton::SkeletonForecasterComponent, "skeleton_forecaster")
