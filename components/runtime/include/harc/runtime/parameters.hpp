#pragma once
// Declared, typed, ranged, documented parameters.
//
// A component declares each parameter (name, default, description, optional range) in its
// constructor. Values come from the process's parameter file (YAML, one map per component
// instance, an optional ROS-style `ros__parameters` level) and `-p component.name:=value`
// overrides. Every mistake is a ConfigError naming the source (file:line), the component and
// the parameter: a wrong type, a value out of range, a parameter the component never declared
// — never a silent default.

#include <harc/base/check.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace YAML {
class Node;
}

namespace harc {

enum class ParameterType : uint8_t {
  kBool = 1,
  kInteger = 2,
  kDouble = 3,
  kString = 4,
  kDoubleArray = 5,
  kIntegerArray = 6,
  kStringArray = 7,
};
const char* to_string(ParameterType type);

using ParameterValue = std::variant<bool, int64_t, double, std::string, std::vector<double>,
                                    std::vector<int64_t>, std::vector<std::string>>;

ParameterType type_of(const ParameterValue& value);
/// The value as one line of YAML (flow style for arrays), e.g. `[0.1, 0.2]`.
std::string to_yaml(const ParameterValue& value);

struct ParameterOptions {
  std::optional<double> min;         ///< inclusive; numbers and every element of number arrays
  std::optional<double> max;         ///< inclusive
  bool read_only = true;             ///< false: `harc param set` may change it at run time
  std::vector<std::string> choices;  ///< strings: the value must be one of these
  /// Strings: a path that must name a readable regular file when not empty (checked when the
  /// parameter is declared or set, not in listing mode).
  bool file = false;

  /// Marks the parameter as changeable at run time: range(0, 1).dynamic().
  ParameterOptions dynamic() const {
    ParameterOptions o = *this;
    o.read_only = false;
    return o;
  }
};

/// An inclusive range: declare_parameter("watchdog_ms", 50.0, "...", harc::range(5, 1000)).
inline ParameterOptions range(double min, double max) {
  return ParameterOptions{min, max, true, {}, false};
}
inline ParameterOptions at_least(double min) {
  return ParameterOptions{min, std::nullopt, true, {}, false};
}
/// A string from a fixed set: declare_parameter("method", "gmm", "...", harc::one_of({"gmm",
/// "knn"})).
inline ParameterOptions one_of(std::vector<std::string> choices) {
  return ParameterOptions{std::nullopt, std::nullopt, true, std::move(choices), false};
}
/// A path to an existing file (or empty): declare_parameter("model_file", "", "...",
/// harc::file_path()).
inline ParameterOptions file_path() {
  return ParameterOptions{std::nullopt, std::nullopt, true, {}, true};
}

struct ParameterDescriptor {
  std::string name;
  ParameterType type = ParameterType::kString;
  std::string description;
  ParameterOptions options;
};

/// A value given for a parameter before it is declared: YAML text and where it came from.
struct ParameterOverride {
  std::string yaml;    ///< the value as YAML text
  std::string source;  ///< "params.yaml:12" or "-p can_bridge.watchdog_ms:=20"
};

/// Overrides for every component instance of a process: instance -> parameter -> override.
using ParameterOverrides = std::map<std::string, std::map<std::string, ParameterOverride>>;

/// Reads a parameter file. Throws ConfigError on unreadable or malformed YAML (file:line) or a
/// shape other than `instance: {name: value, ...}`.
ParameterOverrides load_parameter_file(const std::string& path);
/// Parses "instance.name:=value" (as given after -p) into `into`. Throws ConfigError.
void add_parameter_override(const std::string& assignment, ParameterOverrides& into);

/// Converts YAML text to a value of `type`, checking the range. Throws ConfigError whose
/// message starts with `context` ("file:line: component 'x': parameter 'y'").
ParameterValue parse_parameter(const std::string& yaml, ParameterType type,
                               const ParameterOptions& options, const std::string& context);

/// The parameters of one component instance. Thread-safe.
class ParameterStore {
 public:
  using Validator = std::function<std::optional<std::string>(const ParameterValue&)>;

  /// `listing_only`: the component is only being listed (`harc run --list`); file
  /// parameters are not checked for existence.
  ParameterStore(std::string component, std::map<std::string, ParameterOverride> overrides,
                 bool listing_only = false);

  /// Declares a parameter; returns the override if one was given, else the default.
  /// Throws ConfigError (bad override, out-of-range default) or InvalidArgument (declared twice).
  ParameterValue declare(const ParameterDescriptor& descriptor,
                         const ParameterValue& default_value);

  /// Run-time change (parameter services). Returns an error text, or nullopt when applied.
  /// Rejects unknown names, read-only parameters, wrong types, out-of-range values, and
  /// whatever the component's validator refuses.
  std::optional<std::string> set(const std::string& name, const std::string& yaml);
  /// Called before a run-time change is applied; returns an error text to refuse it.
  void set_validator(const std::string& name, Validator validator);
  /// Called after a run-time change was applied.
  void on_change(const std::string& name, std::function<void(const ParameterValue&)> callback);

  std::optional<ParameterValue> get(const std::string& name) const;
  std::vector<ParameterDescriptor> descriptors() const;
  const std::string& component() const { return component_; }

  /// Throws ConfigError naming every override that was never declared (call after the
  /// component's constructor).
  void check_all_overrides_used() const;

 private:
  struct Entry {
    ParameterDescriptor descriptor;
    ParameterValue value;
    Validator validator;
    std::function<void(const ParameterValue&)> on_change;
  };
  std::string context(const std::string& name, const std::string& source) const;

  std::string component_;
  std::map<std::string, ParameterOverride> overrides_;
  bool listing_only_ = false;
  mutable std::mutex mutex_;
  std::map<std::string, Entry> entries_;
  std::vector<std::string> order_;
};

namespace detail {
/// The ParameterType of ParameterValue's alternative T: its index + 1 (ParameterType lists the
/// alternatives in order, as parameters.cpp's type_of() also reads them).
template <class T, std::size_t I = 0>
constexpr ParameterType parameter_type_of() {
  static_assert(I < std::variant_size_v<ParameterValue>, "not a parameter value type");
  if constexpr (std::is_same_v<T, std::variant_alternative_t<I, ParameterValue>>) {
    return static_cast<ParameterType>(I + 1);
  } else {
    return parameter_type_of<T, I + 1>();
  }
}
}  // namespace detail

/// Maps C++ types onto parameter values (bool, int, int64_t, double, std::string, and vectors
/// of double, int64_t, std::string): `Stored` is the ParameterValue alternative a T is kept as
/// (an int as int64_t), `kType` its ParameterType.
template <class T>
struct ParameterTraits {
  using Stored = std::conditional_t<std::is_same_v<T, int>, int64_t, T>;
  static constexpr ParameterType kType = detail::parameter_type_of<Stored>();
};

}  // namespace harc
