#pragma once
// Small argument parser shared by the `harc topic|node|param|bag|launch` subcommands:
// flags (-v, --json), options with values (--rate 10, -n 5, --rate=10), positionals.
// Misuse throws harc::UsageError, which commands turn into exit status 2 with one line on stderr.
#include <harc/base/error.hpp>

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace harc::introspection {

class Args {
 public:
  /// @param flags names without a value ("-v", "--json"); @param options names taking one
  /// ("--rate", "-n"); repeated options keep every value (values()).
  Args(const std::vector<std::string>& argv, const std::set<std::string>& flags,
       const std::set<std::string>& options);

  bool flag(const std::string& name) const { return flags_.count(name) > 0; }
  std::optional<std::string> value(const std::string& name) const;
  std::vector<std::string> values(const std::string& name) const;
  const std::vector<std::string>& positionals() const { return positionals_; }

  /// Typed getters with a default; @throws UsageError naming the option and the bad value.
  double number(const std::string& name, double fallback, double min, double max) const;
  long long integer(const std::string& name, long long fallback, long long min,
                    long long max) const;
  std::optional<int> domain() const;  ///< --domain N

 private:
  std::set<std::string> flags_;
  std::multimap<std::string, std::string> options_;
  std::vector<std::string> positionals_;
};

/// One subcommand of `harc <command>` (`list` of `harc topic`) and what runs it.
struct Subcommand {
  std::string name;
  std::function<int(const Args&)> run;
};

/// `harc <command> SUB ...`: parses `argv` (what follows the command's name) and runs the
/// subcommand named by the first positional. -h/--help prints `usage` (status 0), no
/// subcommand prints it (status 2); a UsageError, from parsing or from the subcommand,
/// prints "harc <command>: <why>" and the usage (status 2). Other exceptions propagate.
int run_subcommand(const std::string& command, const std::vector<std::string>& argv,
                   const std::set<std::string>& flags, const std::set<std::string>& options,
                   const std::string& usage, const std::vector<Subcommand>& subcommands);

}  // namespace harc::introspection
