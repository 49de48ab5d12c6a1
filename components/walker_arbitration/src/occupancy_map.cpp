#include "harc/walker_arbitration/occupancy_map.hpp"

#include <harc/base/check.hpp>
#include <harc/base/error.hpp>
#include <harc/base/yaml.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

#include "map_image.hpp"

namespace harc::walker_arbitration {
namespace {

struct Thresholds {
  double occupied = 0.65;
  double free = 0.196;
  bool negate = false;
  bool scale = false;  ///< mode: scale (else trinary)
};

/// map_server's reading of one pixel into (state, OccupancyGrid value).
template <class T>
void classify_pixels(const cv::Mat& img, double max_value, const Thresholds& t,
                     std::vector<CellState>& cells, std::vector<std::int8_t>& occupancy) {
  const int channels = img.channels();
  const int colours = channels >= 3 ? 3 : 1;
  const bool has_alpha = channels == 2 || channels == 4;
  const int width = img.cols;
  for (int row = 0; row < img.rows; ++row) {
    const T* px = img.ptr<T>(row);
    const std::size_t base = static_cast<std::size_t>(img.rows - 1 - row) * width;
    for (int x = 0; x < width; ++x, px += channels) {
      double sum = 0.0;
      for (int c = 0; c < colours; ++c) sum += px[c];
      int count = colours;
      bool opaque = true;
      if (has_alpha) {
        const double alpha = px[channels - 1];
        opaque = alpha >= max_value;
        if (!t.scale) {  // trinary averages the alpha channel in, as map_server does
          sum += alpha;
          ++count;
        }
      }
      const double shade = std::clamp(sum / count / max_value, 0.0, 1.0);
      const double p = t.negate ? shade : 1.0 - shade;
      CellState state = CellState::kUnknown;
      std::int8_t value = -1;
      if (t.scale && !opaque) {
        // unknown
      } else if (p > t.occupied) {
        state = CellState::kOccupied;
        value = 100;
      } else if (p < t.free) {
        state = CellState::kFree;
        value = 0;
      } else if (t.scale) {
        value = static_cast<std::int8_t>(std::rint((p - t.free) / (t.occupied - t.free) * 100.0));
      }
      cells[base + x] = state;
      occupancy[base + x] = value;
    }
  }
}

/// Non-black pixels (any colour channel non-zero; alpha ignored) are dangerous.
template <class T>
void mark_dangerous(const cv::Mat& img, std::vector<std::uint8_t>& dangerous) {
  const int channels = img.channels();
  const int colours = channels >= 3 ? 3 : 1;
  for (int row = 0; row < img.rows; ++row) {
    const T* px = img.ptr<T>(row);
    const std::size_t base = static_cast<std::size_t>(img.rows - 1 - row) * img.cols;
    for (int x = 0; x < img.cols; ++x, px += channels) {
      bool any = false;
      for (int c = 0; c < colours; ++c) any = any || px[c] != 0;
      dangerous[base + x] = any ? 1 : 0;
    }
  }
}

std::string resolve(const std::string& yaml_path, const std::string& image) {
  const std::filesystem::path p(image);
  if (p.is_absolute()) return image;
  return (std::filesystem::path(yaml_path).parent_path() / p).string();
}

/// Reads an image named by `node`; any failure becomes a ConfigError at that node.
detail::MapImage read_image(const yaml::Node& node, const std::string& path) {
  try {
    return detail::read_map_image(path);
  } catch (const Error& e) {
    node.fail(e.what());
  }
}

}  // namespace

OccupancyMap::OccupancyMap(MapGeometry geometry, std::vector<CellState> cells,
                           std::vector<std::uint8_t> dangerous)
    : geometry_(geometry), cells_(std::move(cells)), dangerous_(std::move(dangerous)) {
  const MapGeometry& g = geometry_;
  HARC_THROW_UNLESS(
      g.width >= 1 && g.width <= kMaxMapSide && g.height >= 1 && g.height <= kMaxMapSide, g.width,
      g.height, kMaxMapSide);
  const std::size_t n = static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height);
  HARC_THROW_UNLESS(n <= kMaxMapCells, n, kMaxMapCells);
  HARC_THROW_UNLESS(std::isfinite(g.resolution) && g.resolution > 0.0, g.resolution);
  HARC_THROW_UNLESS(
      std::isfinite(g.origin.x) && std::isfinite(g.origin.y) && std::isfinite(g.origin.theta),
      g.origin.x, g.origin.y, g.origin.theta);
  HARC_THROW_UNLESS(cells_.size() == n, cells_.size(), n);
  HARC_THROW_UNLESS(dangerous_.empty() || dangerous_.size() == n, dangerous_.size(), n);
  for (CellState s : cells_) {
    HARC_THROW_UNLESS(
        s == CellState::kFree || s == CellState::kOccupied || s == CellState::kUnknown,
        static_cast<int>(s));
  }
  cos_yaw_ = std::cos(g.origin.theta);
  sin_yaw_ = std::sin(g.origin.theta);
  occupancy_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    occupancy_[i] = cells_[i] == CellState::kFree       ? 0
                    : cells_[i] == CellState::kOccupied ? 100
                                                        : -1;
  }
  for (std::uint8_t& d : dangerous_) d = d != 0 ? 1 : 0;
  compute_clearance();
}

OccupancyMap OccupancyMap::load(const std::string& yaml_path) {
  const yaml::Node root = yaml::load_file(yaml_path);
  root.expect_map(
      "{image: map.pgm, resolution: 0.05, origin: [0, 0, 0], negate: 0, occupied_thresh: 0.65, "
      "free_thresh: 0.196}");
  root.allow_keys({"image", "resolution", "origin", "occupied_thresh", "free_thresh", "negate",
                   "mode", "dangerous"});

  const yaml::Node image_node = root.at("image");
  const std::string image = image_node.as_string();
  if (image.empty()) image_node.fail("must name an image file");

  const yaml::Node res_node = root.at("resolution");
  MapGeometry g;
  g.resolution = res_node.as_double();
  if (!(g.resolution > 0.0)) res_node.fail("must be > 0 (metres per cell)");

  const yaml::Node origin_node = root.at("origin");
  origin_node.expect_sequence("[x, y, yaw]");
  if (origin_node.size() != 3) origin_node.fail("must be [x, y, yaw]");
  g.origin =
      Pose2{origin_node[0].as_double(), origin_node[1].as_double(), origin_node[2].as_double()};

  Thresholds t;
  const yaml::Node occ_node = root.at("occupied_thresh");
  const yaml::Node free_node = root.at("free_thresh");
  t.occupied = occ_node.as_double(0.0, 1.0);
  t.free = free_node.as_double(0.0, 1.0);
  if (!(t.free < t.occupied)) {
    free_node.fail(str("must be below occupied_thresh (", t.occupied, ")"));
  }
  const yaml::Node negate_node = root.at("negate");
  if (!negate_node.is_quoted() && negate_node.is_scalar() &&
      yaml::parse_bool(negate_node.scalar())) {
    t.negate = negate_node.as_bool();
  } else {
    t.negate = negate_node.as_int(0, 1) != 0;
  }
  if (const auto mode = root.find("mode")) {
    const std::string m = mode->as_string();
    if (m == "scale") {
      t.scale = true;
    } else if (m == "raw") {
      mode->fail("'raw' is not supported (trinary, scale)");
    } else if (m != "trinary") {
      mode->fail(str("unknown mode '", m, "' (trinary, scale)"));
    }
  }

  const detail::MapImage img = read_image(image_node, resolve(yaml_path, image));
  g.width = img.pixels.cols;
  g.height = img.pixels.rows;
  const std::size_t n = static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height);
  std::vector<CellState> cells(n);
  std::vector<std::int8_t> occupancy(n);
  if (img.pixels.depth() == CV_16U) {
    classify_pixels<std::uint16_t>(img.pixels, img.max_value, t, cells, occupancy);
  } else {
    classify_pixels<std::uint8_t>(img.pixels, img.max_value, t, cells, occupancy);
  }

  std::vector<std::uint8_t> dangerous;
  if (const auto node = root.find("dangerous")) {
    const std::string name = node->as_string();
    if (name.empty()) node->fail("must name an image file");
    const detail::MapImage layer = read_image(*node, resolve(yaml_path, name));
    if (layer.pixels.cols != g.width || layer.pixels.rows != g.height) {
      node->fail(str("is ", layer.pixels.cols, "x", layer.pixels.rows, " pixels, the map ", g.width,
                     "x", g.height));
    }
    dangerous.resize(n);
    if (layer.pixels.depth() == CV_16U) {
      mark_dangerous<std::uint16_t>(layer.pixels, dangerous);
    } else {
      mark_dangerous<std::uint8_t>(layer.pixels, dangerous);
    }
  }

  OccupancyMap map(g, std::move(cells), std::move(dangerous));
  map.occupancy_ = std::move(occupancy);  // keeps scale mode's values between the thresholds
  map.source_ = yaml_path;
  return map;
}

void OccupancyMap::compute_clearance() {
  // OpenCV's exact Euclidean distance transform (Felzenszwalb & Huttenlocher) to the nearest
  // zero pixel; a border of zeros makes the outside of the grid an obstacle.
  const int w = geometry_.width;
  const int h = geometry_.height;
  cv::Mat free_space(h + 2, w + 2, CV_8U, cv::Scalar(0));
  for (int y = 0; y < h; ++y) {
    std::uint8_t* row = free_space.ptr<std::uint8_t>(y + 1);
    for (int x = 0; x < w; ++x) {
      row[x + 1] = cells_[static_cast<std::size_t>(y) * w + x] == CellState::kFree ? 255 : 0;
    }
  }
  cv::Mat distance;
  cv::distanceTransform(free_space, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  clearance_.resize(cells_.size());
  const float res = static_cast<float>(geometry_.resolution);
  for (int y = 0; y < h; ++y) {
    const float* row = distance.ptr<float>(y + 1);
    for (int x = 0; x < w; ++x) clearance_[static_cast<std::size_t>(y) * w + x] = row[x + 1] * res;
  }
}

bool OccupancyMap::contains(CellIndex c) const {
  return c.x >= 0 && c.y >= 0 && c.x < geometry_.width && c.y < geometry_.height;
}

std::size_t OccupancyMap::index(CellIndex c) const {
  HARC_THROW_UNLESS(contains(c), c.x, c.y, geometry_.width, geometry_.height);
  return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(geometry_.width) +
         static_cast<std::size_t>(c.x);
}

std::optional<CellIndex> OccupancyMap::cell_at(Point2 p) const {
  HARC_THROW_UNLESS(std::isfinite(p.x) && std::isfinite(p.y), p.x, p.y);
  const double dx = p.x - geometry_.origin.x;
  const double dy = p.y - geometry_.origin.y;
  const double u = (cos_yaw_ * dx + sin_yaw_ * dy) / geometry_.resolution;
  const double v = (-sin_yaw_ * dx + cos_yaw_ * dy) / geometry_.resolution;
  if (!(u >= 0.0 && v >= 0.0 && u < geometry_.width && v < geometry_.height)) return std::nullopt;
  return CellIndex{static_cast<int>(u), static_cast<int>(v)};
}

Point2 OccupancyMap::center(CellIndex c) const {
  HARC_THROW_UNLESS(contains(c), c.x, c.y, geometry_.width, geometry_.height);
  const double u = (c.x + 0.5) * geometry_.resolution;
  const double v = (c.y + 0.5) * geometry_.resolution;
  return {geometry_.origin.x + cos_yaw_ * u - sin_yaw_ * v,
          geometry_.origin.y + sin_yaw_ * u + cos_yaw_ * v};
}

CellState OccupancyMap::state(CellIndex c) const { return cells_[index(c)]; }

bool OccupancyMap::is_dangerous(CellIndex c) const {
  const std::size_t i = index(c);
  return !dangerous_.empty() && dangerous_[i] != 0;
}

double OccupancyMap::clearance(CellIndex c) const { return clearance_[index(c)]; }

CellState OccupancyMap::state_at(Point2 p) const {
  const auto c = cell_at(p);
  return c ? state(*c) : CellState::kUnknown;
}

bool OccupancyMap::dangerous_at(Point2 p) const {
  const auto c = cell_at(p);
  return c && is_dangerous(*c);
}

double OccupancyMap::clearance_at(Point2 p) const {
  const auto c = cell_at(p);
  return c ? clearance(*c) : 0.0;
}

}  // namespace harc::walker_arbitration
