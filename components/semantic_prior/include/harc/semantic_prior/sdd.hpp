#pragma once
// The Stanford Drone Dataset's annotation format (Robicquet et al. 2016), read and written:
// `annotations.txt`, one line per track and video frame, 10 space-separated columns
//
//   track_id xmin ymin xmax ymax frame lost occluded generated "label"
//
// (box in video pixels; lost = 1 outside the view; occluded = 1 hidden; generated = 1
// interpolated by the annotation tool; label one of "Pedestrian", "Biker", "Skater", "Cart",
// "Car", "Bus"). SDD gives no metric scale; harc reads it from a small YAML file beside the
// annotations (`scale.yaml`):
//
//   scale: 0.0365   # m per video pixel, > 0
//   fps: 29.97      # video frame rate, > 0; 30 when left out
//
// A position is the box centre times the scale, in the map's image frame (trajectory.hpp):
// the map image covers the video frame from its top-left corner.
//
// Every malformed line is a ConfigError "file:line: why" (wrong column count, a non-number,
// a flag that is not 0/1, xmax < xmin, a label that is not quoted); files and rows are
// bounded (kMaxSddBytes, kMaxSddRows).

#include <cstddef>
#include <set>
#include <string>
#include <vector>

#include "harc/semantic_prior/trajectory.hpp"

namespace harc::semantic_prior {

constexpr std::size_t kMaxSddBytes = std::size_t{512} << 20;
constexpr std::size_t kMaxSddRows = std::size_t{20} << 20;

struct SddRow {
  int track_id = 0;
  double xmin = 0.0;  ///< video px
  double ymin = 0.0;
  double xmax = 0.0;
  double ymax = 0.0;
  int frame = 0;
  bool lost = false;
  bool occluded = false;
  bool generated = false;
  std::string label;  ///< without the quotes
};

struct SddScale {
  double metres_per_pixel = 0.0;
  double fps = 30.0;
};

/// @throws IoError (cannot read), ConfigError "file:line: why" for a malformed line.
std::vector<SddRow> read_sdd_annotations(const std::string& path);
/// The same from text; `source` names it in messages.
std::vector<SddRow> parse_sdd_annotations(const std::string& text, const std::string& source);
/// Writes rows in the SDD layout (coordinates rounded to whole pixels, as SDD's are).
/// @throws IoError.
void write_sdd_annotations(const std::string& path, const std::vector<SddRow>& rows);

/// @throws ConfigError "file:line:col: key: why".
SddScale read_sdd_scale(const std::string& yaml_path);
void write_sdd_scale(const std::string& yaml_path, const SddScale& scale);

struct SddTrackOptions {
  /// Keep rows the annotation tool interpolated (generated = 1). Lost rows are always dropped.
  bool keep_generated = true;
  /// Labels to keep; empty = all.
  std::set<std::string> labels;
  /// A track is split where consecutive kept rows are further apart than this (s), so that a
  /// person lost for a while does not get a straight-line jump.
  double max_gap_s = 2.0;
};

/// Groups rows into trajectories: by track id, ordered by frame, a row per frame (a repeated
/// frame of one track is a ConfigError naming the source), positions = box centres × scale,
/// t = frame / fps. Tracks with fewer than 2 points are dropped.
/// @throws InvalidArgument for a scale or fps that is not > 0.
std::vector<Trajectory> sdd_trajectories(const std::vector<SddRow>& rows, const SddScale& scale,
                                         const SddTrackOptions& options = {},
                                         const std::string& source = "annotations");

}  // namespace harc::semantic_prior
