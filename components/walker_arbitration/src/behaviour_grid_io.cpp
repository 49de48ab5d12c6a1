#include "harc/walker_arbitration/behaviour_grid_io.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "harc/base/check.hpp"
#include "harc/base/error.hpp"
#include "harc/base/file.hpp"
#include "harc/walker_arbitration/path_dataset.hpp"
#include "harc/walker_arbitration/roadmap.hpp"

namespace harc::walker_arbitration {
namespace {

char letter(Maneuver m) {
  switch (m) {
    case Maneuver::kLeft: return 'L';
    case Maneuver::kRight: return 'R';
    case Maneuver::kStraight: return 'S';
  }
  return '?';
}

struct LineError {
  const std::string& name;
  int line;
  [[noreturn]] void operator()(const std::string& why) const {
    throw ConfigError(str(name, ":", line, ": ", why));
  }
};

/// A whole-token number; false for trailing junk, NaN or infinity.
bool parse_double(const std::string& token, double& out) {
  char* end = nullptr;
  errno = 0;
  out = std::strtod(token.c_str(), &end);
  return !token.empty() && end == token.c_str() + token.size() && errno == 0 && std::isfinite(out);
}

bool parse_long(const std::string& token, long long& out) {
  char* end = nullptr;
  errno = 0;
  out = std::strtoll(token.c_str(), &end, 10);
  return !token.empty() && end == token.c_str() + token.size() && errno == 0;
}

}  // namespace

BehaviourGrid make_behaviour_grid(const OccupancyMap& map, double cell_size) {
  HARC_THROW_UNLESS(cell_size > 0.0 && std::isfinite(cell_size), cell_size);
  const MapBox box = map_box(map);
  BehaviourGrid grid;
  grid.origin = {box.x0, box.y0};
  grid.cell_size = cell_size;
  const double w = std::ceil((box.x1 - box.x0) / cell_size - 1e-9);
  const double h = std::ceil((box.y1 - box.y0) / cell_size - 1e-9);
  if (w * h > static_cast<double>(kMaxBehaviourGridCells))
    throw ConfigError(str(map.source(), ": a behaviour grid of ", w, " × ", h,
                          " cells exceeds the bound of ", kMaxBehaviourGridCells));
  grid.width = std::max(1, static_cast<int>(w));
  grid.height = std::max(1, static_cast<int>(h));
  grid.cells.assign(static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height),
                    {});
  return grid;
}

void add_trajectory(BehaviourGrid& grid, const ClothoidSpline& curve, double turn_threshold) {
  if (curve.length() < kSegmentLength) return;
  const std::vector<CurveState> samples = curve.sample(kSegmentStep);
  const auto cell_of = [&](const CurveState& c) -> long {
    const double fx = std::floor((c.x - grid.origin.x) / grid.cell_size);
    const double fy = std::floor((c.y - grid.origin.y) / grid.cell_size);
    if (!(fx >= 0.0 && fy >= 0.0 && fx < grid.width && fy < grid.height)) return -1;
    return static_cast<long>(fy) * grid.width + static_cast<long>(fx);
  };
  std::size_t begin = 0;
  while (begin < samples.size()) {
    const long cell = cell_of(samples[begin]);
    std::size_t end = begin + 1;
    while (end < samples.size() && cell_of(samples[end]) == cell) ++end;
    if (cell >= 0) {
      double sx = 0.0, sy = 0.0;
      for (std::size_t k = begin; k < end; ++k)
        sx += std::cos(samples[k].theta), sy += std::sin(samples[k].theta);
      const double middle = 0.5 * (samples[begin].s + samples[end - 1].s);
      const double s0 =
          std::clamp(middle - 0.5 * kSegmentLength, 0.0, curve.length() - kSegmentLength);
      const auto segment = sample_segment(curve, s0);
      if (segment)
        grid.cells[static_cast<std::size_t>(cell)].push_back(
            {label_segment(*segment, turn_threshold), std::atan2(sy, sx)});
    }
    begin = end;
  }
}

std::string format_behaviour_grid(const BehaviourGrid& grid) {
  std::ostringstream out;
  out.precision(17);
  out << "harc-behaviour-grid " << kBehaviourGridVersion << "\n"
      << "origin " << grid.origin.x << " " << grid.origin.y << "\n"
      << "cell_size " << grid.cell_size << "\n"
      << "size " << grid.width << " " << grid.height << "\n";
  for (int iy = 0; iy < grid.height; ++iy)
    for (int ix = 0; ix < grid.width; ++ix) {
      const auto& entries =
          grid.cells[static_cast<std::size_t>(iy) * static_cast<std::size_t>(grid.width) +
                     static_cast<std::size_t>(ix)];
      if (entries.empty()) continue;
      out << "cell " << ix << " " << iy;
      for (const BehaviourEntry& e : entries) {
        long deg = std::lround(wrap_angle(e.heading) * 180.0 / M_PI);
        if (deg == -180) deg = 180;
        out << " " << letter(e.maneuver) << deg;
      }
      out << "\n";
    }
  return out.str();
}

BehaviourGrid parse_behaviour_grid(const std::string& text, const std::string& name) {
  if (text.size() > kMaxBehaviourGridBytes)
    throw ConfigError(str(name, ": larger than ", kMaxBehaviourGridBytes, " bytes"));
  BehaviourGrid grid;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool have_origin = false, have_cell_size = false, have_size = false;
  std::vector<char> seen;
  while (std::getline(in, line)) {
    ++line_no;
    const LineError fail{name, line_no};
    if (line_no == 1) {
      if (line != "harc-behaviour-grid " + std::to_string(kBehaviourGridVersion))
        fail(str("not a behaviour grid: the first line must be 'harc-behaviour-grid ",
                 kBehaviourGridVersion, "'"));
      continue;
    }
    std::istringstream words(line);
    std::vector<std::string> tokens;
    for (std::string t; words >> t;) tokens.push_back(t);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    const std::string& key = tokens[0];
    if (key == "origin" || key == "cell_size" || key == "size") {
      if (have_size || (key == "origin" && have_origin) || (key == "cell_size" && have_cell_size))
        fail("'" + key + "' repeated or after 'size'");
      const std::size_t want = key == "cell_size" ? 2 : 3;
      if (tokens.size() != want) fail(str("'", key, "' takes ", want - 1, " value(s)"));
      if (key == "origin") {
        if (!parse_double(tokens[1], grid.origin.x) || !parse_double(tokens[2], grid.origin.y))
          fail("origin: not two finite numbers");
        have_origin = true;
      } else if (key == "cell_size") {
        if (!parse_double(tokens[1], grid.cell_size) || !(grid.cell_size > 0.0))
          fail("cell_size: not a positive number");
        have_cell_size = true;
      } else {
        long long w = 0, h = 0;
        if (!parse_long(tokens[1], w) || !parse_long(tokens[2], h) || w < 1 || h < 1)
          fail("size: not two positive integers");
        if (static_cast<double>(w) * static_cast<double>(h) >
            static_cast<double>(kMaxBehaviourGridCells))
          fail(str("size: ", w, " × ", h, " cells exceeds the bound of ", kMaxBehaviourGridCells));
        if (!have_origin || !have_cell_size) fail("'size' before 'origin' and 'cell_size'");
        grid.width = static_cast<int>(w), grid.height = static_cast<int>(h);
        grid.cells.assign(static_cast<std::size_t>(w * h), {});
        seen.assign(static_cast<std::size_t>(w * h), 0);
        have_size = true;
      }
    } else if (key == "cell") {
      if (!have_size) fail("'cell' before the header (origin, cell_size, size)");
      long long ix = 0, iy = 0;
      if (tokens.size() < 3 || !parse_long(tokens[1], ix) || !parse_long(tokens[2], iy))
        fail("cell: expected 'cell IX IY ENTRY...'");
      if (ix < 0 || iy < 0 || ix >= grid.width || iy >= grid.height)
        fail(str("cell ", ix, " ", iy, " outside the grid of ", grid.width, " × ", grid.height));
      const auto index = static_cast<std::size_t>(iy * grid.width + ix);
      if (seen[index]) fail(str("cell ", ix, " ", iy, " listed twice"));
      seen[index] = 1;
      if (tokens.size() - 3 > kMaxBehaviourEntriesPerCell)
        fail(str("more than ", kMaxBehaviourEntriesPerCell, " entries in one cell"));
      auto& entries = grid.cells[index];
      for (std::size_t k = 3; k < tokens.size(); ++k) {
        const std::string& t = tokens[k];
        BehaviourEntry e;
        if (t[0] == 'L') e.maneuver = Maneuver::kLeft;
        else if (t[0] == 'R') e.maneuver = Maneuver::kRight;
        else if (t[0] == 'S') e.maneuver = Maneuver::kStraight;
        else fail(str("entry '", t, "': the class must be L, R or S"));
        long long deg = 0;
        if (!parse_long(t.substr(1), deg) || deg < -180 || deg > 180)
          fail(str("entry '", t, "': the heading must be whole degrees in [-180, 180]"));
        e.heading = static_cast<double>(deg) * M_PI / 180.0;
        entries.push_back(e);
      }
    } else {
      fail("unknown record '" + key + "'");
    }
  }
  if (line_no == 0) throw ConfigError(str(name, ":1: empty file"));
  if (!have_size)
    throw ConfigError(str(name, ":", line_no, ": no 'size' line (header incomplete)"));
  return grid;
}

void write_behaviour_grid(const BehaviourGrid& grid, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  const std::string text = format_behaviour_grid(grid);
  out << text;
  out.flush();
  if (!out) throw IoError(str(path, ": cannot write: ", std::strerror(errno)));
}

BehaviourGrid read_behaviour_grid(const std::string& path) {
  return parse_behaviour_grid(read_file(path, kMaxBehaviourGridBytes), path);
}

}  // namespace harc::walker_arbitration
