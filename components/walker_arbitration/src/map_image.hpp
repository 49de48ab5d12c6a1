#pragma once
// Reading one map image: PGM (P5, P2) or PNG, bounded. The header is read by hand and checked
// against the map bounds before OpenCV decodes anything: a PNG of a few bytes may announce a
// gigapixel image, and OpenCV's own limit (2^30 pixels) is far above what a map may cost.

#include <opencv2/core.hpp>

#include <string>

namespace harc::walker_arbitration::detail {

struct MapImage {
  cv::Mat pixels;          ///< as decoded: 8 or 16 bit, 1–4 channels (B, G, R, A order)
  double max_value = 0.0;  ///< the PGM maxval; 255 or 65535 for PNG
};

/// @throws harc::IoError (cannot read), harc::FormatError (not PGM/PNG, malformed, larger
///         than the bounds of occupancy_map.hpp, undecodable); messages name the file.
MapImage read_map_image(const std::string& path);

}  // namespace harc::walker_arbitration::detail
