#include "harc/semantic_prior/sdd.hpp"

#include <harc/base/check.hpp>
#include <harc/base/error.hpp>
#include <harc/base/file.hpp>
#include <harc/base/yaml.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "number_text.hpp"

namespace harc::semantic_prior {
namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size()) break;
    std::size_t j = i;
    if (line[i] == '"') {  // a quoted label may hold spaces
      j = line.find('"', i + 1);
      j = j == std::string::npos ? line.size() : j + 1;
    } else {
      while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    }
    out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

}  // namespace

std::vector<SddRow> parse_sdd_annotations(const std::string& text, const std::string& source) {
  static const char* const kColumns[] = {"track_id", "xmin", "ymin",     "xmax",      "ymax",
                                         "frame",    "lost", "occluded", "generated", "label"};
  std::vector<SddRow> rows;
  std::size_t line_no = 0;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(at, end - at);
    at = end + 1;
    ++line_no;
    const std::vector<std::string> f = split_fields(line);
    if (f.empty()) continue;  // blank lines (a trailing newline) carry nothing
    auto fail = [&](const std::string& why) -> void {
      throw ConfigError(str(source, ":", line_no, ": ", why));
    };
    if (f.size() != 10) {
      fail(str(f.size(),
               " columns; an SDD annotation line has 10: track_id xmin ymin xmax ymax "
               "frame lost occluded generated \"label\""));
    }
    auto integer = [&](std::size_t k, long long lo, long long hi) {
      const auto v = yaml::parse_int(f[k]);
      if (!v || *v < lo || *v > hi) {
        fail(str(kColumns[k], " '", f[k], "' is not an integer in ", lo, "..", hi));
      }
      return *v;
    };
    auto number = [&](std::size_t k) {
      const auto v = yaml::parse_double(f[k]);
      if (!v || std::fabs(*v) > 1e7)
        fail(str(kColumns[k], " '", f[k], "' is not a pixel coordinate"));
      return *v;
    };
    SddRow r;
    r.track_id = static_cast<int>(integer(0, 0, 1 << 30));
    r.xmin = number(1);
    r.ymin = number(2);
    r.xmax = number(3);
    r.ymax = number(4);
    r.frame = static_cast<int>(integer(5, 0, 1 << 30));
    r.lost = integer(6, 0, 1) != 0;
    r.occluded = integer(7, 0, 1) != 0;
    r.generated = integer(8, 0, 1) != 0;
    if (r.xmax < r.xmin || r.ymax < r.ymin) {
      fail(str("box (", f[1], ", ", f[2], ") – (", f[3], ", ", f[4], ") has max < min"));
    }
    const std::string& label = f[9];
    if (label.size() < 3 || label.front() != '"' || label.back() != '"') {
      fail(str("label ", label, " is not a non-empty quoted name such as \"Pedestrian\""));
    }
    r.label = label.substr(1, label.size() - 2);
    if (rows.size() >= kMaxSddRows) fail(str("more than ", kMaxSddRows, " rows"));
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<SddRow> read_sdd_annotations(const std::string& path) {
  return parse_sdd_annotations(read_file(path, kMaxSddBytes), path);
}

void write_sdd_annotations(const std::string& path, const std::vector<SddRow>& rows) {
  std::ofstream out(path, std::ios::trunc);
  for (const SddRow& r : rows) {
    out << r.track_id << ' ' << std::lround(r.xmin) << ' ' << std::lround(r.ymin) << ' '
        << std::lround(r.xmax) << ' ' << std::lround(r.ymax) << ' ' << r.frame << ' '
        << (r.lost ? 1 : 0) << ' ' << (r.occluded ? 1 : 0) << ' ' << (r.generated ? 1 : 0) << " \""
        << r.label << "\"\n";
  }
  out.close();
  if (!out) throw IoError(str(path, ": cannot write the annotations"));
}

SddScale read_sdd_scale(const std::string& yaml_path) {
  const yaml::Node root = yaml::load_file(yaml_path);
  root.expect_map("{scale: 0.0365, fps: 29.97}");
  root.allow_keys({"scale", "fps"});
  SddScale s;
  const yaml::Node scale = root.at("scale");
  s.metres_per_pixel = scale.as_double();
  if (!(s.metres_per_pixel > 0.0)) scale.fail("must be > 0 (metres per video pixel)");
  if (const auto fps = root.find("fps")) {
    s.fps = fps->as_double();
    if (!(s.fps > 0.0) || s.fps > 1000.0) fps->fail("must be in (0, 1000] frames per second");
  }
  return s;
}

void write_sdd_scale(const std::string& yaml_path, const SddScale& scale) {
  std::ofstream out(yaml_path, std::ios::trunc);
  out << "scale: " << detail::number_text(scale.metres_per_pixel) << "  # m per video pixel\n"
      << "fps: " << detail::number_text(scale.fps) << "\n";
  out.close();
  if (!out) throw IoError(str(yaml_path, ": cannot write the scale file"));
}

std::vector<Trajectory> sdd_trajectories(const std::vector<SddRow>& rows, const SddScale& scale,
                                         const SddTrackOptions& options,
                                         const std::string& source) {
  HARC_THROW_UNLESS(std::isfinite(scale.metres_per_pixel) && scale.metres_per_pixel > 0.0,
                    scale.metres_per_pixel);
  HARC_THROW_UNLESS(std::isfinite(scale.fps) && scale.fps > 0.0, scale.fps);
  HARC_THROW_UNLESS(options.max_gap_s > 0.0, options.max_gap_s);
  std::map<int, std::vector<const SddRow*>> by_track;
  for (const SddRow& r : rows) {
    if (r.lost) continue;
    if (r.generated && !options.keep_generated) continue;
    if (!options.labels.empty() && options.labels.count(r.label) == 0) continue;
    by_track[r.track_id].push_back(&r);
  }
  std::vector<Trajectory> out;
  for (auto& [id, track] : by_track) {
    std::stable_sort(track.begin(), track.end(),
                     [](const SddRow* a, const SddRow* b) { return a->frame < b->frame; });
    Trajectory current;
    current.track_id = id;
    current.label = track.front()->label;
    for (std::size_t i = 0; i < track.size(); ++i) {
      const SddRow& r = *track[i];
      if (i > 0 && track[i - 1]->frame == r.frame) {
        throw ConfigError(str(source, ": track ", id, " has two rows for frame ", r.frame));
      }
      const TrackPoint p{r.frame / scale.fps, 0.5 * (r.xmin + r.xmax) * scale.metres_per_pixel,
                         0.5 * (r.ymin + r.ymax) * scale.metres_per_pixel};
      if (!current.points.empty() && p.t - current.points.back().t > options.max_gap_s) {
        if (current.points.size() >= 2) out.push_back(current);
        current.points.clear();
      }
      current.points.push_back(p);
    }
    if (current.points.size() >= 2) out.push_back(std::move(current));
  }
  return out;
}

}  // namespace harc::semantic_prior
