// skeleton_plot: PNG of one forecast against the truth for one held-out window: front (x–z)
// and side (y–z) views; black: the last observed skeleton; red: true 2 s trails of the wrists
// and head; green: the hypotheses (line width ∝ probability); blue: the mean forecast.
//   skeleton_plot --method gmm --model models/gmm_default.bin --out forecast.png [--window N]
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli.hpp"
#include "harc/skeleton/error.hpp"
#include "harc/skeleton/evaluation.hpp"
#include "harc/skeleton/forecaster_factory.hpp"

using namespace harc::skeleton;

static int run(const cli::Args& a) {
  a.only(std::string("method,model,out,window,") + cli::kDataOptions);
  if (!a.has("out") || a.has("help")) {
    std::cout << "usage: skeleton_plot --method gmm|dct_mlp|constant_velocity|zero_velocity "
                 "[--model FILE] --out PNG [--window N]\n";
    return a.has("help") ? 0 : 2;
  }
  const Split split = cli::load_split(a);
  const Dataset test = make_dataset(split.test, 1);
  auto method = make_forecaster(a.str("method", "gmm"), a.str("model", ""));
  std::size_t wi = 0;
  if (a.has("window")) {
    wi = static_cast<std::size_t>(a.integer("window", 0));
    if (wi >= test.windows.size())
      throw SkeletonError("--window beyond the " + std::to_string(test.windows.size()) +
                          " test windows");
  } else {  // the first fully tracked window whose wrist moves 0.3-0.5 m within 1 s: a typical
            // reach
    for (std::size_t i = 0; i < test.windows.size(); i += 5) {
      const Pose* h = test.history(test.windows[i]);
      const double d =
          (h[kObserved + kHorizon / 2].row(kWristR) - h[kObserved - 1].row(kWristR)).norm() +
          (h[kObserved + kHorizon / 2].row(kWristL) - h[kObserved - 1].row(kWristL)).norm();
      bool tracked = true;
      for (int k = 0; k < kHorizon && tracked; ++k)
        for (bool v : test.future_valid(test.windows[i], k)) tracked = tracked && v;
      if (tracked && d > 0.3 && d < 0.5) {
        wi = i;
        break;
      }
    }
  }
  const WindowRef& w = test.windows[wi];
  const Forecast f = method->predict(test.history(w));
  const double err = 1000 * window_mpjpe(f.mean, test, w);

  const int S = 560;
  cv::Mat img(S, 2 * S, CV_8UC3, cv::Scalar(255, 255, 255));
  const Pose& now = test.history(w)[kObserved - 1];
  const Eigen::RowVector3d c = now.row(kSpineShoulder);
  auto px = [&](const Eigen::RowVector3d& p, int view) {
    const double hz = view == 0 ? p.x() - c.x() : p.y() - c.y();
    return cv::Point(static_cast<int>(view * S + S / 2 + hz * 400),
                     static_cast<int>(S / 3 - (p.z() - c.z()) * 400));
  };
  const int trail[] = {kWristL, kWristR, kHead, kElbowL, kElbowR};
  for (int view = 0; view < 2; ++view) {
    for (const auto& [ch, pa] : bones())
      cv::line(img, px(now.row(ch), view), px(now.row(pa), view), cv::Scalar(0, 0, 0), 2,
               cv::LINE_AA);
    for (int j : trail) {
      for (int k = 0; k + 1 < kHorizon; ++k) {
        if (test.future_valid(w, k)[static_cast<std::size_t>(j)] &&
            test.future_valid(w, k + 1)[static_cast<std::size_t>(j)])
          cv::line(img, px(test.future_frame(w, k).position.row(j), view),
                   px(test.future_frame(w, k + 1).position.row(j), view), cv::Scalar(40, 40, 220),
                   2, cv::LINE_AA);
        for (std::size_t hyp = 0; hyp < f.hypotheses.size(); ++hyp)
          cv::line(img, px(f.hypotheses[hyp][static_cast<std::size_t>(k)].row(j), view),
                   px(f.hypotheses[hyp][static_cast<std::size_t>(k + 1)].row(j), view),
                   cv::Scalar(60, 170, 60),
                   std::max(1, static_cast<int>(std::lround(5 * f.probabilities[hyp]))),
                   cv::LINE_AA);
        cv::line(img, px(f.mean[static_cast<std::size_t>(k)].row(j), view),
                 px(f.mean[static_cast<std::size_t>(k + 1)].row(j), view), cv::Scalar(200, 90, 20),
                 1, cv::LINE_AA);
      }
    }
    cv::putText(img, view == 0 ? "front (x-z)" : "side (y-z)", cv::Point(view * S + 10, S - 12),
                cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  char title[256];
  std::snprintf(
      title, sizeof title,
      "%s, subject %s, window %zu: MPJPE %.0f mm; red truth, green K=%zu hypotheses, blue mean",
      method->name().c_str(), test.sequences[static_cast<std::size_t>(w.seq)].subject.c_str(), wi,
      err, f.hypotheses.size());
  cv::putText(img, title, cv::Point(10, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  if (!cv::imwrite(a.str("out", ""), img))
    throw SkeletonError("cannot write '" + a.str("out", "") + "'");
  std::cout << "wrote " << a.str("out", "") << " (window " << wi << ", MPJPE " << err << " mm)\n";
  return 0;
}

int main(int argc, char** argv) { return cli::guarded(run, argc, argv); }
