#include "harc/skeleton/sequence_io.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <regex>
#include <sstream>
#include <vector>

#include "harc/skeleton/error.hpp"

namespace harc::skeleton {
namespace {

[[noreturn]] void fail(const std::string& src, std::size_t line, const std::string& what) {
  throw SkeletonError(src + ":" + std::to_string(line) + ": " + what);
}

bool next_content_line(std::istream& in, std::string& line, std::size_t& line_no) {
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    return true;
  }
  return false;
}

std::string expect_key(std::istream& in, const std::string& src, std::size_t& line_no,
                       const std::string& key) {
  std::string line;
  if (!next_content_line(in, line, line_no))
    fail(src, line_no, "missing header line '" + key + "'");
  std::istringstream ls(line);
  std::string k, v;
  ls >> k >> v;
  if (k != key || v.empty())
    fail(src, line_no, "expected '" + key + " <value>', got '" + line + "'");
  return v;
}

double parse_double(const std::string& s, const std::string& src, std::size_t line_no) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0') fail(src, line_no, "'" + s + "' is not a number");
  if (!std::isfinite(v)) fail(src, line_no, "non-finite value '" + s + "'");
  return v;
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ' ' || c == '\t' || c == ',' || c == ';') {
      if (!cur.empty()) out.push_back(cur), cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

}  // namespace

Sequence read_hsk(std::istream& in, const std::string& src) {
  std::size_t line_no = 0;
  std::string line;
  if (!next_content_line(in, line, line_no))
    fail(src, line_no, "empty file, expected 'harc-skeleton 1'");
  {
    std::istringstream ls(line);
    std::string magic;
    int version = 0;
    ls >> magic >> version;
    if (magic != "harc-skeleton")
      fail(src, line_no, "not a harc skeleton file (first line '" + line + "')");
    if (version != 1)
      fail(src, line_no,
           "harc skeleton file version " + std::to_string(version) +
               ", this reader reads version 1");
  }
  const std::string layout = expect_key(in, src, line_no, "layout");
  if (layout != "kinect_v2_25")
    fail(src, line_no,
         "layout '" + layout +
             "', expected 'kinect_v2_25' (convert Azure Kinect data with read_ha4m_export)");
  Sequence seq;
  seq.subject = expect_key(in, src, line_no, "subject");
  {  // optional "workcell <id>" (the layout of the recording), then frame_id
    std::string k, v;
    if (!next_content_line(in, line, line_no)) fail(src, line_no, "missing header line 'frame_id'");
    std::istringstream ls(line);
    ls >> k >> v;
    if (k == "workcell" && !v.empty()) {
      seq.workcell = v;
      seq.frame_id = expect_key(in, src, line_no, "frame_id");
    } else if (k == "frame_id" && !v.empty()) {
      seq.frame_id = v;
    } else {
      fail(src, line_no, "expected 'frame_id <value>' (or 'workcell <id>'), got '" + line + "'");
    }
  }
  seq.fps = parse_double(expect_key(in, src, line_no, "fps"), src, line_no);
  if (seq.fps <= 0.0) fail(src, line_no, "fps must be > 0");
  const double frames_d = parse_double(expect_key(in, src, line_no, "frames"), src, line_no);
  if (frames_d < 0 || frames_d != std::floor(frames_d))
    fail(src, line_no, "frames must be a count");
  const auto frames = static_cast<std::size_t>(frames_d);
  seq.frames.reserve(frames);
  while (next_content_line(in, line, line_no)) {
    const auto f = split_fields(line);
    if (f.size() != 2 + 3 * kJoints)
      fail(src, line_no,
           "frame line has " + std::to_string(f.size()) + " fields, expected " +
               std::to_string(2 + 3 * kJoints) + " (t, tracking digits, 75 coordinates)");
    Frame fr;
    fr.t = parse_double(f[0], src, line_no);
    if (f[1].size() != kJoints)
      fail(src, line_no, "tracking field must have 25 digits, got '" + f[1] + "'");
    for (int j = 0; j < kJoints; ++j) {
      const char c = f[1][static_cast<std::size_t>(j)];
      if (c < '0' || c > '2')
        fail(src, line_no, "tracking digit '" + std::string(1, c) + "' outside 0..2");
      fr.tracking[static_cast<std::size_t>(j)] = static_cast<Tracking>(c - '0');
    }
    for (int j = 0; j < kJoints; ++j)
      for (int k = 0; k < 3; ++k)
        fr.position(j, k) = parse_double(f[static_cast<std::size_t>(2 + 3 * j + k)], src, line_no);
    seq.frames.push_back(fr);
  }
  if (seq.frames.size() != frames)
    fail(src, line_no,
         "header says " + std::to_string(frames) + " frames, file has " +
             std::to_string(seq.frames.size()));
  return seq;
}

Sequence read_hsk_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SkeletonError("cannot open skeleton file '" + path + "'");
  return read_hsk(in, path);
}

void write_hsk(std::ostream& out, const Sequence& seq) {
  out << "harc-skeleton 1\nlayout kinect_v2_25\nsubject " << seq.subject << "\n";
  if (!seq.workcell.empty()) out << "workcell " << seq.workcell << "\n";
  out << "frame_id " << seq.frame_id << "\nfps " << seq.fps << "\nframes " << seq.frames.size()
      << "\n";
  out << "# t tracking x0 y0 z0 ... x24 y24 z24 (Kinect v2 order, metres)\n";
  out << std::fixed;
  for (const auto& fr : seq.frames) {
    out << std::setprecision(5) << fr.t << ' ';
    for (auto s : fr.tracking) out << static_cast<char>('0' + static_cast<int>(s));
    out << std::setprecision(5);
    for (int j = 0; j < kJoints; ++j)
      for (int k = 0; k < 3; ++k) out << ' ' << fr.position(j, k);
    out << '\n';
  }
}

void write_hsk_file(const std::string& path, const Sequence& seq) {
  std::ofstream out(path);
  if (!out) throw SkeletonError("cannot write skeleton file '" + path + "'");
  write_hsk(out, seq);
  if (!out) throw SkeletonError("write to '" + path + "' failed");
}

Sequence read_ha4m_export(std::istream& in, const std::string& subject, const std::string& src) {
  Sequence seq;
  seq.subject = subject;
  seq.frame_id = "azure_depth_camera";
  std::size_t line_no = 0;
  std::string line;
  bool first = true;
  double t0 = 0.0;
  while (next_content_line(in, line, line_no)) {
    const auto f = split_fields(line);
    if (first && !f.empty()) {
      char* end = nullptr;
      std::strtod(f[0].c_str(), &end);
      if (end == f[0].c_str()) {  // column header
        first = false;
        continue;
      }
    }
    const std::size_t body = f.size() >= 2 ? f.size() - 2 : 0;
    int group = 0;
    if (body == 3 * kAzureJoints) group = 3;
    else if (body == 4 * kAzureJoints) group = 4;
    else if (body == 8 * kAzureJoints) group = 8;
    else
      fail(src, line_no,
           "HA4M-style line has " + std::to_string(f.size()) +
               " fields; expected frame, timestamp_us and 32 joints of 3, 4 or 8 values (98, 130 "
               "or 258 fields)");
    Eigen::Matrix<double, kAzureJoints, 3, Eigen::RowMajor> p;
    std::array<int, kAzureJoints> conf{};
    for (int j = 0; j < kAzureJoints; ++j) {
      const std::size_t base = 2 + static_cast<std::size_t>(group * j);
      for (int k = 0; k < 3; ++k)
        p(j, k) = parse_double(f[base + static_cast<std::size_t>(k)], src, line_no) / 1000.0;
      if (group == 3) {
        conf[static_cast<std::size_t>(j)] = 2;
      } else {
        const double c = parse_double(f[base + static_cast<std::size_t>(group - 1)], src, line_no);
        if (c < 0 || c > 3 || c != std::floor(c))
          fail(src, line_no, "confidence level must be 0..3");
        conf[static_cast<std::size_t>(j)] = static_cast<int>(c);
      }
    }
    Frame fr = azure_to_kinect_v2(p, conf);
    const double ts = parse_double(f[1], src, line_no) * 1e-6;
    if (seq.frames.empty()) t0 = ts;
    first = false;
    fr.t = ts - t0;
    seq.frames.push_back(fr);
  }
  if (seq.frames.empty()) throw SkeletonError(src + ": no frames in HA4M-style export");
  if (seq.frames.size() > 1) {
    const double span = seq.frames.back().t - seq.frames.front().t;
    if (span > 0) seq.fps = static_cast<double>(seq.frames.size() - 1) / span;
  }
  return seq;
}

Sequence read_ha4m_export_file(const std::string& path, const std::string& subject) {
  std::ifstream in(path);
  if (!in) throw SkeletonError("cannot open HA4M export '" + path + "'");
  return read_ha4m_export(in, subject, path);
}

std::string subject_from_recording(const std::string& name, const std::string& pattern) {
  std::regex re;
  try {
    re = std::regex(pattern, std::regex::ECMAScript);
  } catch (const std::regex_error& e) {
    throw SkeletonError("subject pattern '" + pattern +
                        "' is not a regular expression: " + e.what());
  }
  std::smatch m;
  if (!std::regex_search(name, m, re))
    throw SkeletonError("recording name '" + name + "' does not match the subject pattern '" +
                        pattern + "' (HA4M names look like IDU001V001)");
  const std::string subject = m.size() > 1 ? m[1].str() : m[0].str();
  if (subject.empty())
    throw SkeletonError("subject pattern '" + pattern + "' gives an empty subject for '" + name +
                        "'");
  return subject;
}

Pose depth_camera_to_z_up(const Pose& cam, const CameraMount& mount) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const double s = std::sin(mount.pitch_deg * kDeg), c = std::cos(mount.pitch_deg * kDeg);
  Eigen::Matrix3d level;  // rows: world x, y, z in camera coordinates
  level << 1, 0, 0, 0, -s, c, 0, -c, -s;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(mount.yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) * level;
  Pose out = cam * R.transpose();
  out.col(2).array() += mount.height_m;
  return out;
}

void depth_camera_to_z_up(Sequence& seq, const CameraMount& mount) {
  if (seq.frame_id != "azure_depth_camera")
    throw SkeletonError("depth_camera_to_z_up: sequence of " + seq.subject + " is in frame '" +
                        seq.frame_id + "', expected 'azure_depth_camera'");
  for (auto& f : seq.frames) f.position = depth_camera_to_z_up(f.position, mount);
  seq.frame_id = "z_up";
}

std::vector<Sequence> load_ha4m_folder(const std::string& dir, const std::string& pattern,
                                       const CameraMount& mount) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw SkeletonError("HA4M folder '" + dir + "' does not exist");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const auto ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".txt" || ext == ".csv")) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw SkeletonError("no *.txt / *.csv HA4M exports in '" + dir + "'");
  std::vector<Sequence> out;
  for (const auto& f : files) {
    Sequence seq =
        read_ha4m_export_file(f.string(), subject_from_recording(f.stem().string(), pattern));
    depth_camera_to_z_up(seq, mount);
    out.push_back(std::move(seq));
  }
  return out;
}

}  // namespace harc::skeleton
