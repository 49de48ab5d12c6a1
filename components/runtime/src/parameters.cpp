#include <harc/runtime/names.hpp>
#include <harc/runtime/parameters.hpp>

#include <harc/base/data_path.hpp>

#include <harc/base/yaml.hpp>

#include <yaml-cpp/yaml.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

namespace harc {
namespace {

std::string format_number(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  std::string s = out.str();
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep it a double in YAML
  return s;
}

std::string quote(const std::string& s) {
  YAML::Emitter e;
  e << YAML::DoubleQuoted << s;
  return e.c_str();
}

// Scalars with exact type checks (yaml-cpp's as<> is too forgiving: it reads "1" as a bool
// and "1e3" as an int); the rules are harc::yaml's, quoted scalars are strings.
bool scalar_bool(const YAML::Node& n, bool& out) {
  const auto v = yaml::parse_bool(n.Scalar());
  if (!v || n.Tag() == "!") return false;
  out = *v;
  return true;
}

bool scalar_int(const YAML::Node& n, int64_t& out) {
  const auto v = yaml::parse_int(n.Scalar());
  if (!v || n.Tag() == "!") return false;
  out = *v;
  return true;
}

bool scalar_double(const YAML::Node& n, double& out) {
  const auto v = yaml::parse_double(n.Scalar(), /*allow_non_finite=*/true);
  if (!v || n.Tag() == "!") return false;
  out = *v;
  return true;
}

std::string describe_node(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

[[noreturn]] void fail(const std::string& context, const std::string& what) {
  throw ConfigError(context + ": " + what);
}

// A relative file parameter missing under the current directory resolves under the data
// root (harc::resolve_data_file), so an installed deployment's relative paths work anywhere.
ParameterValue resolve_file(ParameterValue value) {
  if (auto* path = std::get_if<std::string>(&value)) *path = resolve_data_file(*path);
  return value;
}

// A file parameter names a readable regular file (or is empty: "none").
void check_file(const ParameterValue& value, const std::string& context) {
  const auto* path = std::get_if<std::string>(&value);
  if (path == nullptr || path->empty()) return;
  struct stat st {};
  if (::stat(path->c_str(), &st) != 0)
    fail(context, "file '" + *path + "': " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) fail(context, "'" + *path + "' is not a regular file");
  if (::access(path->c_str(), R_OK) != 0) fail(context, "file '" + *path + "' is not readable");
}

void check_range(double v, const ParameterOptions& o, const std::string& context) {
  if (std::isnan(v)) fail(context, "NaN is not a valid value");
  if ((o.min && v < *o.min) || (o.max && v > *o.max)) {
    std::ostringstream out;
    out << "value " << format_number(v) << " out of range ["
        << (o.min ? format_number(*o.min) : "-inf") << ", "
        << (o.max ? format_number(*o.max) : "inf") << "]";
    fail(context, out.str());
  }
}

template <class T, class Parse>
std::vector<T> parse_list(const YAML::Node& n, const char* element, const std::string& context,
                          Parse parse) {
  if (!n.IsSequence())
    fail(context, std::string("expected a list of ") + element + ", got " + describe_node(n));
  std::vector<T> out;
  for (size_t i = 0; i < n.size(); ++i) {
    T v{};
    if (!n[i].IsScalar() || !parse(n[i], v)) {
      fail(context, "element " + std::to_string(i) + ": expected " + element + ", got " +
                        describe_node(n[i]));
    }
    out.push_back(v);
  }
  return out;
}

// Component and parameter names are bounded as topic names are (they end up in topic and
// service names and in every message about them).
void check_name_length(const std::string& name, const std::string& where) {
  if (name.size() > names::kMaxNameLength) {
    throw ConfigError(where + ": name '" + name.substr(0, 64) + "...' has " +
                      std::to_string(name.size()) + " characters, more than the limit of " +
                      std::to_string(names::kMaxNameLength));
  }
}

}  // namespace

const char* to_string(ParameterType type) {
  switch (type) {
    case ParameterType::kBool: return "bool";
    case ParameterType::kInteger: return "integer";
    case ParameterType::kDouble: return "double";
    case ParameterType::kString: return "string";
    case ParameterType::kDoubleArray: return "double[]";
    case ParameterType::kIntegerArray: return "integer[]";
    case ParameterType::kStringArray: return "string[]";
  }
  return "?";
}

ParameterType type_of(const ParameterValue& value) {
  return static_cast<ParameterType>(value.index() + 1);
}

template <class V, class F>
std::string yaml_list(const V& v, F f) {
  std::string out = "[";
  for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + f(v[i]);
  return out + "]";
}

std::string to_yaml(const ParameterValue& value) {
  struct Visitor {
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(int64_t v) const { return std::to_string(v); }
    std::string operator()(double v) const { return format_number(v); }
    std::string operator()(const std::string& v) const { return quote(v); }
    std::string operator()(const std::vector<double>& v) const {
      return yaml_list(v, [](double x) { return format_number(x); });
    }
    std::string operator()(const std::vector<int64_t>& v) const {
      return yaml_list(v, [](int64_t x) { return std::to_string(x); });
    }
    std::string operator()(const std::vector<std::string>& v) const { return yaml_list(v, quote); }
  };
  return std::visit(Visitor{}, value);
}

ParameterValue parse_parameter(const std::string& yaml, ParameterType type,
                               const ParameterOptions& options, const std::string& context) {
  YAML::Node n;
  try {
    n = yaml::load_string(yaml, "value").raw();
  } catch (const ConfigError&) {
    fail(context, "malformed YAML value '" + yaml + "'");
  }
  const std::string expected = std::string("expected ") + to_string(type) + ", got ";
  switch (type) {
    case ParameterType::kBool: {
      bool v = false;
      if (!n.IsScalar() || !scalar_bool(n, v)) fail(context, expected + describe_node(n));
      return v;
    }
    case ParameterType::kInteger: {
      int64_t v = 0;
      if (!n.IsScalar() || !scalar_int(n, v)) fail(context, expected + describe_node(n));
      check_range(static_cast<double>(v), options, context);
      return v;
    }
    case ParameterType::kDouble: {
      double v = 0;
      if (!n.IsScalar() || !scalar_double(n, v)) fail(context, expected + describe_node(n));
      check_range(v, options, context);
      return v;
    }
    case ParameterType::kString: {
      if (!n.IsScalar()) fail(context, expected + describe_node(n));
      const std::string& v = n.Scalar();
      if (!options.choices.empty() &&
          std::find(options.choices.begin(), options.choices.end(), v) == options.choices.end()) {
        std::string list;
        for (const auto& c : options.choices) list += (list.empty() ? "" : ", ") + c;
        fail(context, "'" + v + "' is not one of: " + list);
      }
      return v;
    }
    case ParameterType::kDoubleArray: {
      auto v = parse_list<double>(n, "numbers", context, scalar_double);
      for (double x : v) check_range(x, options, context);
      return v;
    }
    case ParameterType::kIntegerArray: {
      auto v = parse_list<int64_t>(n, "integers", context, scalar_int);
      for (int64_t x : v) check_range(static_cast<double>(x), options, context);
      return v;
    }
    case ParameterType::kStringArray:
      return parse_list<std::string>(n, "strings", context,
                                     [](const YAML::Node& e, std::string& out) {
                                       out = e.Scalar();
                                       return true;
                                     });
  }
  fail(context, "unknown parameter type");
}

ParameterOverrides load_parameter_file(const std::string& path) {
  const yaml::Node root = yaml::load_file(path);
  auto where = [&](const yaml::Node& n) { return path + ":" + std::to_string(n.line()); };
  ParameterOverrides out;
  if (root.is_null()) return out;
  if (!root.is_map())
    throw ConfigError(where(root) + ": expected a map of component instances to parameter maps");
  for (const auto& [instance, component] : root.entries()) {
    yaml::Node params = component;
    if (params.is_map() && params.has("ros__parameters")) params = params.at("ros__parameters");
    if (params.is_null()) continue;
    if (!params.is_map()) {
      throw ConfigError(where(component) + ": component '" + instance +
                        "': expected a map of parameter names to values, got " + params.describe());
    }
    check_name_length(instance, where(component));
    const auto entries = params.entries();
    for (std::size_t i = 0; i < entries.size(); ++i) {
      check_name_length(entries[i].first, where(params.key_node(i)));
      out[instance][entries[i].first] =
          ParameterOverride{entries[i].second.to_flow_text(), where(params.key_node(i))};
    }
  }
  return out;
}

void add_parameter_override(const std::string& assignment, ParameterOverrides& into) {
  const auto eq = assignment.find(":=");
  const auto dot = assignment.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 >= eq) {
    throw ConfigError("-p " + assignment + ": expected component.parameter:=value");
  }
  const std::string where = "-p " + assignment.substr(0, std::min<std::size_t>(eq, 64));
  check_name_length(assignment.substr(0, dot), where);
  check_name_length(assignment.substr(dot + 1, eq - dot - 1), where);
  into[assignment.substr(0, dot)][assignment.substr(dot + 1, eq - dot - 1)] =
      ParameterOverride{assignment.substr(eq + 2), "-p " + assignment};
}

ParameterStore::ParameterStore(std::string component,
                               std::map<std::string, ParameterOverride> overrides,
                               bool listing_only)
    : component_(std::move(component)),
      overrides_(std::move(overrides)),
      listing_only_(listing_only) {}

std::string ParameterStore::context(const std::string& name, const std::string& source) const {
  return (source.empty() ? std::string() : source + ": ") + "component '" + component_ +
         "': parameter '" + name + "'";
}

ParameterValue ParameterStore::declare(const ParameterDescriptor& d,
                                       const ParameterValue& default_value) {
  std::lock_guard<std::mutex> lock(mutex_);
  HARC_THROW_UNLESS(entries_.count(d.name) == 0, "parameter declared twice", d.name);
  HARC_THROW_UNLESS(type_of(default_value) == d.type, d.name);
  ParameterValue value = default_value;
  auto it = overrides_.find(d.name);
  if (it != overrides_.end()) {
    value = parse_parameter(it->second.yaml, d.type, d.options, context(d.name, it->second.source));
  } else {
    // The default must satisfy the declared range too: a component bug, reported as such.
    parse_parameter(to_yaml(default_value), d.type, d.options, context(d.name, "default value"));
  }
  if (d.options.file && !listing_only_) {
    value = resolve_file(std::move(value));
    check_file(value, context(d.name, it != overrides_.end() ? it->second.source : std::string()));
  }
  entries_[d.name] = Entry{d, value, nullptr, nullptr};
  order_.push_back(d.name);
  return value;
}

std::optional<std::string> ParameterStore::set(const std::string& name, const std::string& yaml) {
  Validator validator;
  std::function<void(const ParameterValue&)> on_change;
  ParameterValue value;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = entries_.find(name);
    if (it == entries_.end())
      return "component '" + component_ + "' has no parameter '" + name + "'";
    const Entry& e = it->second;
    if (e.descriptor.options.read_only)
      return context(name, "") + " is read-only (it takes effect at start-up)";
    try {
      value = parse_parameter(yaml, e.descriptor.type, e.descriptor.options, context(name, ""));
      if (e.descriptor.options.file) {
        value = resolve_file(std::move(value));
        check_file(value, context(name, ""));
      }
    } catch (const ConfigError& err) {
      return std::string(err.what());
    }
    validator = e.validator;
    on_change = e.on_change;
  }
  if (validator) {
    if (auto refusal = validator(value)) return context(name, "") + ": " + *refusal;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    entries_[name].value = value;
  }
  if (on_change) on_change(value);
  return std::nullopt;
}

void ParameterStore::set_validator(const std::string& name, Validator validator) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = entries_.find(name);
  HARC_THROW_UNLESS(it != entries_.end(), "undeclared parameter", name);
  it->second.validator = std::move(validator);
}

void ParameterStore::on_change(const std::string& name,
                               std::function<void(const ParameterValue&)> callback) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = entries_.find(name);
  HARC_THROW_UNLESS(it != entries_.end(), "undeclared parameter", name);
  it->second.on_change = std::move(callback);
}

std::optional<ParameterValue> ParameterStore::get(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = entries_.find(name);
  if (it == entries_.end()) return std::nullopt;
  return it->second.value;
}

std::vector<ParameterDescriptor> ParameterStore::descriptors() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<ParameterDescriptor> out;
  for (const auto& name : order_) out.push_back(entries_.at(name).descriptor);
  return out;
}

void ParameterStore::check_all_overrides_used() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string unknown;
  for (const auto& [name, o] : overrides_) {
    if (entries_.count(name) != 0) continue;
    std::string declared;
    for (const auto& n : order_) declared += (declared.empty() ? "" : ", ") + n;
    unknown += (unknown.empty() ? "" : "; ") + o.source + ": component '" + component_ +
               "': unknown parameter '" + name +
               "' (declared: " + (declared.empty() ? "none" : declared) + ")";
  }
  if (!unknown.empty()) throw ConfigError(unknown);
}

}  // namespace harc
