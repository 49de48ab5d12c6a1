#include "scenario_plot.hpp"

#include <harc/base/error.hpp>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "harc/walker_arbitration/roadmap.hpp"

namespace harc::walker_arbitration {

namespace {
constexpr int kMapSide = 800;  ///< px of the longer side of the map panel
constexpr int kPlotHeight = 220;
constexpr double kTorqueScale = 0.7;  ///< N·m at full red / full plot height

cv::Scalar torque_colour(double tau) {
  const double f = std::clamp(std::abs(tau) / kTorqueScale, 0.0, 1.0);
  return {255.0 * (1.0 - f), 0.0, 255.0 * f};  // BGR
}
}  // namespace

void write_scenario_png(const OccupancyMap& map, const std::vector<ScenarioSample>& samples,
                        Point2 goal, const std::string& path) {
  const MapBox box = map_box(map);
  const double scale = kMapSide / std::max(box.x1 - box.x0, box.y1 - box.y0);  // px per m
  const int w = static_cast<int>(std::ceil((box.x1 - box.x0) * scale));
  const int h = static_cast<int>(std::ceil((box.y1 - box.y0) * scale));
  cv::Mat img(h + kPlotHeight, w, CV_8UC3, cv::Scalar(255, 255, 255));
  auto to_px = [&](double x, double y) {
    return cv::Point(static_cast<int>((x - box.x0) * scale),
                     static_cast<int>((box.y1 - y) * scale));  // image y grows downwards
  };
  for (int py = 0; py < h; ++py) {
    for (int px = 0; px < w; ++px) {
      const Point2 p{box.x0 + (px + 0.5) / scale, box.y1 - (py + 0.5) / scale};
      const CellState s = map.state_at(p);
      cv::Vec3b c = s == CellState::kFree       ? cv::Vec3b(255, 255, 255)
                    : s == CellState::kOccupied ? cv::Vec3b(40, 40, 40)
                                                : cv::Vec3b(170, 170, 170);
      if (map.dangerous_at(p)) c = cv::Vec3b(80, 160, 255);  // orange: stairs
      img.at<cv::Vec3b>(py, px) = c;
    }
  }
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const auto& a = samples[i - 1];
    const auto& b = samples[i];
    const double tau = std::max(std::abs(b.torque_right), std::abs(b.torque_left));
    cv::line(img, to_px(a.pose.x, a.pose.y), to_px(b.pose.x, b.pose.y), torque_colour(tau), 3,
             cv::LINE_AA);
  }
  if (!samples.empty())
    cv::circle(img, to_px(samples.front().pose.x, samples.front().pose.y), 6,
               cv::Scalar(200, 120, 0), cv::FILLED);
  cv::circle(img, to_px(goal.x, goal.y), 8, cv::Scalar(0, 170, 0), cv::FILLED);

  // The time plot: τ_r (red), τ_l (blue) on ±kTorqueScale, λ (green) on [0, 1].
  const int top = h + 10, bottom = h + kPlotHeight - 20, mid = (top + bottom) / 2;
  cv::line(img, {0, h}, {w, h}, cv::Scalar(0, 0, 0), 1);
  cv::line(img, {0, mid}, {w, mid}, cv::Scalar(200, 200, 200), 1);
  cv::putText(img, "tau_r (red), tau_l (blue): +-0.7 N.m; lambda (green): 0..1", {5, top + 12},
              cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  if (samples.size() >= 2) {
    const double t_end = std::max(samples.back().t, 1e-3);
    auto tx = [&](double t) { return static_cast<int>(t / t_end * (w - 1)); };
    auto ty_tau = [&](double tau) {
      return static_cast<int>(mid - std::clamp(tau / kTorqueScale, -1.0, 1.0) * (bottom - top) / 2);
    };
    auto ty_lambda = [&](double l) {
      return static_cast<int>(bottom - std::clamp(l, 0.0, 1.0) * (bottom - top));
    };
    for (std::size_t i = 1; i < samples.size(); ++i) {
      const auto& a = samples[i - 1];
      const auto& b = samples[i];
      cv::line(img, {tx(a.t), ty_tau(a.torque_right)}, {tx(b.t), ty_tau(b.torque_right)},
               cv::Scalar(0, 0, 220), 1);
      cv::line(img, {tx(a.t), ty_tau(a.torque_left)}, {tx(b.t), ty_tau(b.torque_left)},
               cv::Scalar(220, 0, 0), 1);
      cv::line(img, {tx(a.t), ty_lambda(a.lambda)}, {tx(b.t), ty_lambda(b.lambda)},
               cv::Scalar(0, 160, 0), 1);
    }
  }
  if (!cv::imwrite(path, img)) throw IoError("cannot write " + path);
}

}  // namespace harc::walker_arbitration
