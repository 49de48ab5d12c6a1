#include "harc/semantic_prior/heatmap.hpp"

#include <harc/base/check.hpp>
#include <harc/base/error.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace harc::semantic_prior {
namespace {

cv::Mat map_colours(const SemanticMap& map) {
  cv::Mat img(map.height, map.width, CV_8UC3);
  const auto& colours = class_colours();
  for (int r = 0; r < map.height; ++r) {
    auto* px = img.ptr<cv::Vec3b>(r);
    for (int c = 0; c < map.width; ++c) {
      const Colour& k = colours[std::min<int>(map.at(r, c), kNumClasses - 1)];
      px[c] = cv::Vec3b(k.b, k.g, k.r);
    }
  }
  return img;
}

void write_png(const std::string& path, const cv::Mat& img, int scale) {
  cv::Mat out;
  cv::resize(img, out, cv::Size(), scale, scale, cv::INTER_NEAREST);
  bool ok = false;
  try {
    ok = cv::imwrite(path, out);
  } catch (const cv::Exception& e) {
    throw IoError(str(path, ": cannot write the PNG: ", e.what()));
  }
  if (!ok) throw IoError(str(path, ": cannot write the PNG"));
}

}  // namespace

void write_heatmap_png(const std::string& path, const FloatGrid& layer, const SemanticMap& map,
                       const std::vector<std::uint8_t>& mask, const HeatmapOptions& options) {
  HARC_THROW_UNLESS(layer.height == map.height && layer.width == map.width, layer.height,
                    layer.width, map.height, map.width);
  HARC_THROW_UNLESS(mask.empty() || mask.size() == layer.size(), mask.size(), layer.size());
  HARC_THROW_UNLESS(options.opacity >= 0.0 && options.opacity <= 1.0, options.opacity);
  HARC_THROW_UNLESS(options.scale >= 1 && options.scale <= 8, options.scale);
  float top = 0.0F;
  if (options.max_value) {
    top = *options.max_value;
  } else {  // the 99th percentile of the positive values: a few hot cells would darken the rest
    std::vector<float> positive;
    for (std::size_t i = 0; i < layer.size(); ++i) {
      if ((mask.empty() || mask[i] != 0) && std::isfinite(layer.values[i]) && layer.values[i] > 0) {
        positive.push_back(layer.values[i]);
      }
    }
    if (!positive.empty()) {
      const std::size_t k = positive.size() * 99 / 100;
      std::nth_element(positive.begin(), positive.begin() + static_cast<std::ptrdiff_t>(k),
                       positive.end());
      top = positive[k];
    }
  }
  cv::Mat scaled(layer.height, layer.width, CV_8U);
  for (int r = 0; r < layer.height; ++r) {
    auto* px = scaled.ptr<std::uint8_t>(r);
    for (int c = 0; c < layer.width; ++c) {
      const float v = layer.at(r, c);
      const float u = top > 0.0F && std::isfinite(v) ? std::clamp(v / top, 0.0F, 1.0F) : 0.0F;
      px[c] = static_cast<std::uint8_t>(std::lround(u * 255.0F));
    }
  }
  cv::Mat colour;
  cv::applyColorMap(scaled, colour, cv::COLORMAP_INFERNO);
  cv::Mat base = map_colours(map);
  cv::Mat blended;
  cv::addWeighted(colour, options.opacity, base, 1.0 - options.opacity, 0.0, blended);
  if (!mask.empty()) {
    for (int r = 0; r < layer.height; ++r) {
      for (int c = 0; c < layer.width; ++c) {
        if (mask[static_cast<std::size_t>(r) * layer.width + c] == 0) {
          blended.at<cv::Vec3b>(r, c) = base.at<cv::Vec3b>(r, c);
        }
      }
    }
  }
  write_png(path, blended, options.scale);
}

void write_map_preview_png(const std::string& path, const SemanticMap& map, int scale) {
  HARC_THROW_UNLESS(scale >= 1 && scale <= 8, scale);
  validate(map);
  write_png(path, map_colours(map), scale);
}

}  // namespace harc::semantic_prior
