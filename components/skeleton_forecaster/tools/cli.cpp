#include "cli.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "harc/skeleton/error.hpp"
#include "harc/skeleton/sequence_io.hpp"

namespace harc::skeleton::cli {

Args::Args(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::string k = argv[i];
    if (k.rfind("--", 0) != 0)
      throw SkeletonError("unexpected argument '" + k + "' (options are --key value)");
    k = k.substr(2);
    if (k == "help") {
      kv_["help"] = "1";
      continue;
    }
    if (i + 1 >= argc) throw SkeletonError("option --" + k + " needs a value");
    kv_[k] = argv[++i];
  }
}

std::string Args::str(const std::string& k, const std::string& def) const {
  auto it = kv_.find(k);
  return it == kv_.end() ? def : it->second;
}

double Args::num(const std::string& k, double def) const {
  auto it = kv_.find(k);
  if (it == kv_.end()) return def;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end)
    throw SkeletonError("--" + k + ": '" + it->second + "' is not a number");
  return v;
}

int Args::integer(const std::string& k, int def) const {
  const double v = num(k, def);
  if (v != static_cast<int>(v)) throw SkeletonError("--" + k + " must be an integer");
  return static_cast<int>(v);
}

void Args::only(const std::string& known) const {
  std::vector<std::string> ok;
  std::stringstream ss(known);
  for (std::string s; std::getline(ss, s, ',');) ok.push_back(s);
  ok.push_back("help");
  for (const auto& [k, v] : kv_)
    if (std::find(ok.begin(), ok.end(), k) == ok.end())
      throw SkeletonError("unknown option --" + k + " (known: " + known + ")");
}

GeneratorConfig generator_config(const Args& a) {
  GeneratorConfig g;
  g.preset = parse_preset(a.str("preset", "thesis"));
  g.seed = static_cast<std::uint64_t>(a.integer("seed", 7));
  g.subjects = a.integer("subjects", 32);
  g.sessions = a.integer("sessions", 2);
  g.seconds_per_session = a.num("seconds", 90);
  return g;
}

Split load_split(const Args& a) {
  std::vector<Sequence> all;
  if (a.has("ha4m")) {
    CameraMount mount;
    mount.pitch_deg = a.num("camera-pitch", mount.pitch_deg);
    mount.yaw_deg = a.num("camera-yaw", mount.yaw_deg);
    mount.height_m = a.num("camera-height", mount.height_m);
    all = load_ha4m_folder(a.str("ha4m", ""), a.str("subject-regex", kHa4mSubjectPattern), mount);
  } else if (a.has("data")) {
    namespace fs = std::filesystem;
    const fs::path dir = a.str("data", "");
    if (!fs::is_directory(dir))
      throw SkeletonError("data folder '" + dir.string() + "' does not exist");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".hsk") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) all.push_back(read_hsk_file(f.string()));
    if (all.empty()) throw SkeletonError("no *.hsk files in '" + dir.string() + "'");
  } else {
    all = generate_dataset(generator_config(a));
  }
  Split s = split_by_subject(all);
  if (s.train.empty() || s.test.empty())
    throw SkeletonError("subject split left an empty training or test set (" +
                        std::to_string(all.size()) + " sequences): at least 4 subjects are needed");
  return s;
}

int guarded(int (*body)(const Args&), int argc, char** argv) {
  try {
    return body(Args(argc, argv));
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace harc::skeleton::cli
