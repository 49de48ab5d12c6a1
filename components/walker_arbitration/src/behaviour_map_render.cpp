#include "harc/walker_arbitration/behaviour_map_render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "harc/base/check.hpp"
#include "harc/base/error.hpp"

namespace harc::walker_arbitration {

void render_behaviour_map(const OccupancyMap& map, const Roadmap& roadmap,
                          const BehaviourGrid& grid, const std::string& path,
                          const RenderOptions& options) {
  HARC_THROW_UNLESS(options.pixels_per_metre > 0.0 && options.pixels_per_metre <= 200.0,
                    options.pixels_per_metre);
  const MapBox box = map_box(map);
  const double ppm = options.pixels_per_metre;
  const double width = std::ceil((box.x1 - box.x0) * ppm);
  const double height = std::ceil((box.y1 - box.y0) * ppm);
  HARC_THROW_UNLESS(width * height <= static_cast<double>(1 << 26), width, height);
  cv::Mat image(static_cast<int>(height), static_cast<int>(width), CV_8UC3);
  // Map frame → pixel (image rows grow downwards).
  const auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround((x - box.x0) * ppm)),
                     static_cast<int>(std::lround((box.y1 - y) * ppm)));
  };
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      const Point2 p{box.x0 + (c + 0.5) / ppm, box.y1 - (r + 0.5) / ppm};
      cv::Vec3b colour;
      switch (map.state_at(p)) {
        case CellState::kFree: colour = {255, 255, 255}; break;
        case CellState::kOccupied: colour = {0, 0, 0}; break;
        case CellState::kUnknown: colour = {160, 160, 160}; break;
      }
      if (map.dangerous_at(p)) colour = {80, 160, 255};  // BGR: orange
      image.at<cv::Vec3b>(r, c) = colour;
    }

  // Cells tinted by their majority class (BGR: Left blue, Right red, Straight green).
  const std::array<cv::Scalar, kManeuverCount> colours = {
      cv::Scalar(220, 80, 0), cv::Scalar(0, 0, 220), cv::Scalar(0, 160, 0)};
  std::size_t most = 1;
  for (const auto& cell : grid.cells) most = std::max(most, cell.size());
  const cv::Rect frame(0, 0, image.cols, image.rows);
  for (int iy = 0; iy < grid.height; ++iy)
    for (int ix = 0; ix < grid.width; ++ix) {
      const auto& entries = grid.cells[static_cast<std::size_t>(iy * grid.width + ix)];
      if (entries.empty()) continue;
      std::array<int, kManeuverCount> count{};
      for (const BehaviourEntry& e : entries) ++count[static_cast<std::size_t>(e.maneuver)];
      const auto top =
          static_cast<std::size_t>(std::max_element(count.begin(), count.end()) - count.begin());
      const double x0 = grid.origin.x + ix * grid.cell_size,
                   y0 = grid.origin.y + iy * grid.cell_size;
      const double strength = 0.15 + 0.35 * std::sqrt(static_cast<double>(entries.size()) / most);
      const cv::Rect cell =
          cv::Rect(px(x0, y0 + grid.cell_size), px(x0 + grid.cell_size, y0)) & frame;
      if (cell.empty()) continue;
      cv::Mat roi = image(cell);
      const cv::Mat fill(roi.size(), roi.type(), colours[top]);
      cv::addWeighted(fill, strength, roi, 1.0 - strength, 0.0, roi);
    }

  if (options.draw_roadmap) {
    for (const RoadmapEdge& e : roadmap.edges) {
      const Point2 a = roadmap.nodes[static_cast<std::size_t>(e.a)];
      const Point2 b = roadmap.nodes[static_cast<std::size_t>(e.b)];
      cv::line(image, px(a.x, a.y), px(b.x, b.y), cv::Scalar(185, 185, 185), 1, cv::LINE_AA);
    }
    for (const Point2& n : roadmap.nodes)
      cv::circle(image, px(n.x, n.y), 1, cv::Scalar(90, 90, 90), cv::FILLED);
  }

  // Per class in a cell: an arrow along its mean heading, as long as its share.
  for (int iy = 0; iy < grid.height; ++iy)
    for (int ix = 0; ix < grid.width; ++ix) {
      const auto& entries = grid.cells[static_cast<std::size_t>(iy * grid.width + ix)];
      if (entries.empty()) continue;
      const Point2 centre{grid.origin.x + (ix + 0.5) * grid.cell_size,
                          grid.origin.y + (iy + 0.5) * grid.cell_size};
      for (int c = 0; c < kManeuverCount; ++c) {
        double sx = 0.0, sy = 0.0;
        int n = 0;
        for (const BehaviourEntry& e : entries)
          if (static_cast<int>(e.maneuver) == c)
            sx += std::cos(e.heading), sy += std::sin(e.heading), ++n;
        if (n == 0) continue;
        const double heading = std::atan2(sy, sx);
        const double len =
            0.45 * grid.cell_size * (0.4 + 0.6 * n / static_cast<double>(entries.size()));
        cv::arrowedLine(image, px(centre.x, centre.y),
                        px(centre.x + len * std::cos(heading), centre.y + len * std::sin(heading)),
                        colours[static_cast<std::size_t>(c)], 1, cv::LINE_AA, 0, 0.3);
      }
    }
  bool written = false;
  try {
    written = cv::imwrite(path, image, {cv::IMWRITE_PNG_COMPRESSION, 9});
  } catch (const cv::Exception& e) {
    throw IoError(str(path, ": cannot write the PNG: ", e.what()));
  }
  if (!written) throw IoError(str(path, ": cannot write the PNG"));
}

}  // namespace harc::walker_arbitration
