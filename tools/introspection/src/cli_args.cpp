#include "harc/introspection/cli_args.hpp"

#include <cmath>
#include <iostream>

namespace harc::introspection {

Args::Args(const std::vector<std::string>& argv, const std::set<std::string>& flags,
           const std::set<std::string>& options) {
  bool only_positionals = false;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    std::string a = argv[i];
    if (only_positionals || a.size() < 2 || a[0] != '-' || (a[1] >= '0' && a[1] <= '9') ||
        a[1] == '.') {
      positionals_.push_back(a);  // "-1.5" is a value, not an option
      continue;
    }
    if (a == "--") {
      only_positionals = true;
      continue;
    }
    std::optional<std::string> inline_value;
    if (const auto eq = a.find('='); eq != std::string::npos && a.rfind("--", 0) == 0) {
      inline_value = a.substr(eq + 1);
      a = a.substr(0, eq);
    }
    if (flags.count(a) && !inline_value) {
      flags_.insert(a);
    } else if (options.count(a)) {
      if (inline_value) {
        options_.emplace(a, *inline_value);
      } else {
        if (i + 1 >= argv.size()) throw UsageError(a + " needs a value");
        options_.emplace(a, argv[++i]);
      }
    } else {
      throw UsageError("unknown option '" + a + "'");
    }
  }
}

std::optional<std::string> Args::value(const std::string& name) const {
  std::optional<std::string> last;
  auto range = options_.equal_range(name);
  for (auto it = range.first; it != range.second; ++it) last = it->second;
  return last;
}

std::vector<std::string> Args::values(const std::string& name) const {
  std::vector<std::string> out;
  auto range = options_.equal_range(name);
  for (auto it = range.first; it != range.second; ++it) out.push_back(it->second);
  return out;
}

double Args::number(const std::string& name, double fallback, double min, double max) const {
  const auto v = value(name);
  if (!v) return fallback;
  std::size_t used = 0;
  double d = 0;
  try {
    d = std::stod(*v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != v->size() || !std::isfinite(d)) {
    throw UsageError(name + ": expected a number, got '" + *v + "'");
  }
  if (d < min || d > max) {
    throw UsageError(name + ": " + *v + " is out of range [" + std::to_string(min) + ", " +
                     std::to_string(max) + "]");
  }
  return d;
}

long long Args::integer(const std::string& name, long long fallback, long long min,
                        long long max) const {
  const auto v = value(name);
  if (!v) return fallback;
  std::size_t used = 0;
  long long n = 0;
  try {
    n = std::stoll(*v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != v->size())
    throw UsageError(name + ": expected an integer, got '" + *v + "'");
  if (n < min || n > max) {
    throw UsageError(name + ": " + *v + " is out of range [" + std::to_string(min) + ", " +
                     std::to_string(max) + "]");
  }
  return n;
}

std::optional<int> Args::domain() const {
  if (!value("--domain")) return std::nullopt;
  return static_cast<int>(integer("--domain", 0, 0, 232));
}

int run_subcommand(const std::string& command, const std::vector<std::string>& argv,
                   const std::set<std::string>& flags, const std::set<std::string>& options,
                   const std::string& usage, const std::vector<Subcommand>& subcommands) {
  try {
    Args a(argv, flags, options);
    const bool help = a.flag("-h") || a.flag("--help");
    if (help || a.positionals().empty()) {
      std::cout << usage;
      return help ? 0 : 2;
    }
    const auto& name = a.positionals()[0];
    std::string known;
    for (const auto& sub : subcommands) {
      if (sub.name == name) return sub.run(a);
      known += (known.empty() ? "" : ", ") + sub.name;
    }
    throw UsageError("unknown subcommand '" + name + "' (" + known + ")");
  } catch (const UsageError& e) {
    std::cerr << "harc " << command << ": " << e.what() << "\n" << usage;
    return 2;
  }
}

}  // namespace harc::introspection
