#include "harc/manipulator_planner/roadmap_cache.hpp"

#include <harc/base/error.hpp>
#include <harc/base/file.hpp>
#include <harc/base/yaml.hpp>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace harc::manipulator_planner {
namespace {

constexpr char kMagic[8] = {'H', 'A', 'R', 'C', 'R', 'M', 'A', 'P'};
constexpr std::size_t kMaxCacheBytes = std::size_t{256} << 20;
constexpr std::uint32_t kMaxNodes = 1'000'000, kMaxEdges = 50'000'000, kMaxNameBytes = 4096;

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 14695981039346656037ULL) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ULL;
  }
  return h;
}

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_f64(std::string& out, double d) {
  std::uint64_t v = 0;
  std::memcpy(&v, &d, sizeof v);
  put_u64(out, v);
}

class Reader {
 public:
  explicit Reader(const std::string& b) : bytes_(b) {}
  std::uint64_t uint(int width, const char* what) {
    if (pos_ + static_cast<std::size_t>(width) > bytes_.size())
      throw FormatError(str("roadmap file truncated in ", what, " at byte ", pos_));
    std::uint64_t v = 0;
    for (int i = 0; i < width; ++i)
      v |= std::uint64_t{static_cast<unsigned char>(bytes_[pos_ + static_cast<std::size_t>(i)])}
           << (8 * i);
    pos_ += static_cast<std::size_t>(width);
    return v;
  }
  double f64(const char* what) {
    const std::uint64_t v = uint(8, what);
    double d = 0;
    std::memcpy(&d, &v, sizeof d);
    if (!std::isfinite(d)) throw FormatError(str("roadmap file has a non-finite ", what));
    return d;
  }
  std::string text(std::size_t n, const char* what) {
    if (pos_ + n > bytes_.size()) throw FormatError(str("roadmap file truncated in ", what));
    std::string s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::size_t pos() const { return pos_; }

 private:
  const std::string& bytes_;
  std::size_t pos_ = 0;
};

}  // namespace

std::uint64_t roadmap_key(const std::string& cell_file_content, const RoadmapOptions& o) {
  const std::string options =
      str("v", kRoadmapFormatVersion, " nodes=", o.nodes, " k=", o.neighbours, " star=", o.prm_star,
          " seed=", o.seed, " span=", o.sampling_margin_rad, " margin=", o.static_margin_m,
          " progress=", o.min_progress_m, " self_collision=1");
  std::uint64_t h = fnv1a(options.data(), options.size());
  return fnv1a(cell_file_content.data(), cell_file_content.size(), h);
}

std::string encode_roadmap(const Roadmap& r, std::uint64_t key) {
  std::string out(kMagic, sizeof kMagic);
  put_u32(out, kRoadmapFormatVersion);
  put_u64(out, key);
  put_u32(out, static_cast<std::uint32_t>(r.nodes.size()));
  put_u32(out, static_cast<std::uint32_t>(r.edges.size()));
  put_u32(out, static_cast<std::uint32_t>(r.named.size()));
  for (const Joints& q : r.nodes)
    for (double v : q) put_f64(out, v);
  for (const auto& [a, b] : r.edges) {
    put_u32(out, a);
    put_u32(out, b);
  }
  for (const auto& [name, node] : r.named) {
    put_u32(out, node);
    put_u32(out, static_cast<std::uint32_t>(name.size()));
    out += name;
  }
  put_u64(out, fnv1a(out.data(), out.size()));
  return out;
}

Roadmap decode_roadmap(const std::string& bytes, std::uint64_t* key) {
  Reader in(bytes);
  if (in.text(sizeof kMagic, "magic") != std::string(kMagic, sizeof kMagic))
    throw FormatError("not a harc roadmap file (magic)");
  const auto version = in.uint(4, "version");
  if (version != kRoadmapFormatVersion)
    throw FormatError(
        str("roadmap format version ", version, ", expected ", kRoadmapFormatVersion));
  *key = in.uint(8, "key");
  const auto n_nodes = in.uint(4, "node count"), n_edges = in.uint(4, "edge count"),
             n_named = in.uint(4, "name count");
  if (n_nodes > kMaxNodes || n_edges > kMaxEdges || n_named > n_nodes)
    throw FormatError(str("roadmap counts out of range (", n_nodes, " nodes, ", n_edges, " edges, ",
                          n_named, " names)"));
  // The checksum first: nothing of a damaged file is used.
  const std::size_t payload = 8 + 4 + 8 + 12 + n_nodes * 48 + n_edges * 8;
  if (bytes.size() < payload + 8) throw FormatError("roadmap file truncated");
  std::uint64_t stored = 0;
  for (int i = 0; i < 8; ++i)
    stored |= std::uint64_t{static_cast<unsigned char>(
                  bytes[bytes.size() - 8 + static_cast<std::size_t>(i)])}
              << (8 * i);
  if (stored != fnv1a(bytes.data(), bytes.size() - 8))
    throw FormatError("roadmap file checksum mismatch");
  Roadmap r;
  r.nodes.resize(n_nodes);
  for (Joints& q : r.nodes)
    for (double& v : q) v = in.f64("joint angle");
  r.edges.resize(n_edges);
  for (auto& [a, b] : r.edges) {
    a = static_cast<std::uint32_t>(in.uint(4, "edge"));
    b = static_cast<std::uint32_t>(in.uint(4, "edge"));
    if (a >= n_nodes || b >= n_nodes || a == b)
      throw FormatError(str("roadmap edge ", a, "-", b, " out of range"));
  }
  for (std::uint64_t i = 0; i < n_named; ++i) {
    const auto node = static_cast<std::uint32_t>(in.uint(4, "named node"));
    const auto len = in.uint(4, "name length");
    if (node >= n_nodes || len > kMaxNameBytes)
      throw FormatError("roadmap name entry out of range");
    r.named.emplace_back(in.text(len, "name"), node);
  }
  if (in.pos() + 8 != bytes.size()) throw FormatError("roadmap file has trailing bytes");
  return r;
}

const char* to_string(CacheOutcome o) {
  switch (o) {
    case CacheOutcome::kLoaded: return "loaded";
    case CacheOutcome::kBuilt: return "built";
    case CacheOutcome::kRebuiltStale: return "rebuilt_stale";
    case CacheOutcome::kRebuiltDamaged: return "rebuilt_damaged";
  }
  return "?";
}

CachedRoadmap load_or_build_roadmap(const std::string& cell_path, const std::string& cache_dir,
                                    const RoadmapOptions& options, Diagnostics& diagnostics) {
  const std::string content = read_file(cell_path, yaml::kDefaultMaxFileBytes);
  const Cell cell = parse_cell(yaml::load_string(content, cell_path));
  const std::uint64_t key = roadmap_key(content, options);
  CachedRoadmap out;
  out.cache_file = (std::filesystem::path(cache_dir) / (cell.name + ".roadmap")).string();
  out.outcome = CacheOutcome::kBuilt;
  std::error_code ec;
  if (std::filesystem::exists(out.cache_file, ec)) {
    try {
      std::uint64_t stored_key = 0;
      Roadmap r = decode_roadmap(read_file(out.cache_file, kMaxCacheBytes), &stored_key);
      if (stored_key == key) {
        out.roadmap = std::move(r);
        out.outcome = CacheOutcome::kLoaded;
        return out;
      }
      out.outcome = CacheOutcome::kRebuiltStale;
      diagnostics.info(
          str(out.cache_file, ": built from another cell file or options; rebuilding"));
    } catch (const Error& e) {
      out.outcome = CacheOutcome::kRebuiltDamaged;
      diagnostics.warn(str(out.cache_file, ": damaged roadmap cache (", e.what(), "); rebuilding"));
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  out.roadmap = build_roadmap(cell, options);
  out.build_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  try {
    std::filesystem::create_directories(cache_dir);
    const std::string tmp = out.cache_file + ".tmp";
    {
      std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
      const std::string bytes = encode_roadmap(out.roadmap, key);
      f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      if (!f) throw IoError(str(tmp, ": cannot write"));
    }
    std::filesystem::rename(tmp, out.cache_file);
  } catch (const std::exception& e) {
    diagnostics.warn(str("roadmap cache not written: ", e.what()));
  }
  return out;
}

}  // namespace harc::manipulator_planner
