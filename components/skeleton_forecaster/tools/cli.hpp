#pragma once
// Shared command-line plumbing of the skeleton tools: `--key value` options and the data
// source (synthetic generator, a folder of .hsk files or of HA4M-style exports), split by
// subject.
#include <map>
#include <string>

#include "harc/skeleton/synthetic.hpp"

namespace harc::skeleton::cli {

class Args {
 public:
  /// @throws SkeletonError for a positional argument or a missing value.
  Args(int argc, char** argv);
  bool has(const std::string& k) const { return kv_.count(k) != 0; }
  std::string str(const std::string& k, const std::string& def) const;
  double num(const std::string& k, double def) const;
  int integer(const std::string& k, int def) const;
  /// @throws SkeletonError naming unknown options (anything not in `known`, comma-separated).
  void only(const std::string& known) const;

 private:
  std::map<std::string, std::string> kv_;
};

/// Data options: --data DIR (*.hsk) | --ha4m DIR (*.txt/*.csv; subject from the file name by
/// --subject-regex, default "^([A-Za-z]+[0-9]+)": IDU001V001 → IDU001; depth camera → z-up with
/// --camera-pitch DEG (0) --camera-yaw DEG (180) --camera-height M (0)) | synthetic: --preset
/// thesis|workcell --seed --subjects --sessions --seconds (defaults thesis, 7, 32, 2, 90).
inline constexpr const char* kDataOptions =
    "data,ha4m,subject-regex,camera-pitch,camera-yaw,camera-height,preset,seed,subjects,sessions,"
    "seconds";
/// The synthetic generator's configuration from the data options.
GeneratorConfig generator_config(const Args& a);
Split load_split(const Args& a);

/// Runs `body`, printing a SkeletonError or other exception as "error: …" and returning 1.
int guarded(int (*body)(const Args&), int argc, char** argv);

}  // namespace harc::skeleton::cli
