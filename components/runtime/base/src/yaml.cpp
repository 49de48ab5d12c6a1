#include <harc/base/error.hpp>
#include <harc/base/file.hpp>
#include <harc/base/yaml.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>
#include <unordered_set>

namespace harc::yaml {
namespace {

std::string format_bound(double v) {
  std::ostringstream out;
  out.precision(15);
  out << v;
  return out.str();
}

bool all_digits(const std::string& s, std::size_t from, int base) {
  if (from >= s.size()) return false;
  for (std::size_t i = from; i < s.size(); ++i) {
    const char c = s[i];
    const bool ok = base == 16  ? std::isxdigit(static_cast<unsigned char>(c)) != 0
                    : base == 8 ? (c >= '0' && c <= '7')
                                : (c >= '0' && c <= '9');
    if (!ok) return false;
  }
  return true;
}

// [+-] then decimal, 0x… hex or 0o… octal digits, read into 64 bits; nullopt when malformed
// or larger than 2^64 - 1.
std::optional<std::pair<bool, unsigned long long>> parse_magnitude(const std::string& text) {
  std::size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) negative = text[i++] == '-';
  int base = 10;
  if (text.size() > i + 1 && text[i] == '0' && (text[i + 1] == 'x' || text[i + 1] == 'X')) {
    base = 16;
    i += 2;
  } else if (text.size() > i + 1 && text[i] == '0' && text[i + 1] == 'o') {
    base = 8;
    i += 2;
  }
  if (!all_digits(text, i, base)) return std::nullopt;
  errno = 0;
  const unsigned long long magnitude = std::strtoull(text.c_str() + i, nullptr, base);
  if (errno == ERANGE) return std::nullopt;
  return std::make_pair(negative, magnitude);
}

int line_of(const YAML::Node& n) { return n.Mark().line < 0 ? 0 : n.Mark().line + 1; }
int column_of(const YAML::Node& n) { return n.Mark().column < 0 ? 0 : n.Mark().column + 1; }

// Every mapping key must be a plain scalar and appear once per mapping: yaml-cpp accepts
// both, then a reader either fails without a position ("bad conversion") or silently takes
// one of two values. Iterative (a deeply nested file must not exhaust the stack), and each
// collection is walked once: aliases share nodes, so "billion laughs" stays linear. A
// collection is known by its start position; yaml-cpp gives no other identity.
void check_keys(const YAML::Node& root, const std::string& source) {
  std::vector<YAML::Node> pending{root};
  std::set<std::pair<int, int>> seen;
  while (!pending.empty()) {
    const YAML::Node n = pending.back();
    pending.pop_back();
    if (!n.IsMap() && !n.IsSequence()) continue;
    if (!seen.insert({n.Mark().line, n.Mark().column}).second) continue;
    if (n.IsSequence()) {
      for (const auto& item : n) pending.push_back(item);
      continue;
    }
    std::unordered_set<std::string> keys;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) {
        throw Error(source, line_of(kv.first), column_of(kv.first),
                    std::string("a mapping key must be a plain value, got ") +
                        (kv.first.IsSequence() ? "a list"
                         : kv.first.IsMap()    ? "a map"
                                               : "nothing"));
      }
      if (!keys.insert(kv.first.Scalar()).second) {
        throw Error(source, line_of(kv.first), column_of(kv.first),
                    "duplicate key '" + kv.first.Scalar() + "' in this mapping");
      }
      pending.push_back(kv.second);
    }
  }
}

}  // namespace

std::optional<bool> parse_bool(const std::string& s) {
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  return std::nullopt;
}

std::optional<int64_t> parse_int(const std::string& text) {
  const auto m = parse_magnitude(text);
  if (!m) return std::nullopt;
  const auto [negative, magnitude] = *m;
  constexpr auto kMax = static_cast<unsigned long long>(std::numeric_limits<int64_t>::max());
  if (negative) {
    if (magnitude > kMax + 1) return std::nullopt;
    return magnitude == kMax + 1 ? std::numeric_limits<int64_t>::min()
                                 : -static_cast<int64_t>(magnitude);
  }
  if (magnitude > kMax) return std::nullopt;
  return static_cast<int64_t>(magnitude);
}

std::optional<uint64_t> parse_uint(const std::string& text) {
  const auto m = parse_magnitude(text);
  if (!m || m->first) return std::nullopt;
  return static_cast<uint64_t>(m->second);
}

std::optional<double> parse_double(const std::string& s, bool allow_non_finite) {
  if (s == ".nan" || s == ".NaN" || s == ".NAN" || s == "nan" || s == "NaN") {
    if (!allow_non_finite) return std::nullopt;
    return std::nan("");
  }
  for (const char* inf : {".inf", ".Inf", ".INF", "inf", "+.inf", "+inf"}) {
    if (s == inf) {
      if (!allow_non_finite) return std::nullopt;
      return std::numeric_limits<double>::infinity();
    }
  }
  for (const char* inf : {"-.inf", "-.Inf", "-.INF", "-inf"}) {
    if (s == inf) {
      if (!allow_non_finite) return std::nullopt;
      return -std::numeric_limits<double>::infinity();
    }
  }
  if (s.empty() || std::isspace(static_cast<unsigned char>(s[0]))) return std::nullopt;
  if (const auto i = parse_int(s)) return static_cast<double>(*i);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return std::nullopt;
  if (!std::isfinite(v)) return std::nullopt;  // "1e999", "infinity": not a YAML float
  return v;
}

Error::Error(std::string file, int line, int column, std::string message)
    : ConfigError(file +
                  (line > 0 ? ":" + std::to_string(line) + ":" + std::to_string(column) : "") +
                  ": " + message),
      file_(std::move(file)),
      line_(line),
      column_(line > 0 ? column : 0),
      message_(std::move(message)) {}
Error::~Error() = default;

Node::Node(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

int Node::line() const {
  if (!node_.IsDefined()) return 0;
  const auto m = node_.Mark();
  return m.line < 0 ? 0 : m.line + 1;
}

int Node::column() const {
  if (!node_.IsDefined()) return 0;
  const auto m = node_.Mark();
  return m.column < 0 ? 0 : m.column + 1;
}

std::string Node::where() const {
  const int l = line();
  if (l == 0) return file_;
  return file_ + ":" + std::to_string(l) + ":" + std::to_string(column());
}

std::string Node::describe() const {
  if (!node_.IsDefined() || node_.IsNull()) return "nothing";
  if (node_.IsScalar()) return "'" + node_.Scalar() + "'";
  if (node_.IsSequence()) return "a list";
  return "a map";
}

void Node::fail(const std::string& why) const {
  throw Error(file_, line(), column(), (path_.empty() ? std::string() : path_ + ": ") + why);
}

Node Node::child(const YAML::Node& n, const std::string& path) const {
  return Node(n, file_, path);
}

void Node::expect_map(const std::string& example) const {
  if (!node_.IsMap()) {
    fail("expected a mapping" + (example.empty() ? std::string() : ", e.g. " + example) + ", got " +
         describe());
  }
}

bool Node::has(const std::string& key) const { return find(key).has_value(); }

std::optional<Node> Node::find(const std::string& key) const {
  expect_map();
  const YAML::Node n = node_[key];
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  return child(n, path_.empty() ? key : path_ + "." + key);
}

Node Node::at(const std::string& key) const {
  auto n = find(key);
  if (!n) {
    // Point at the mapping that lacks the key.
    throw Error(file_, line(), column(), (path_.empty() ? key : path_ + "." + key) + ": missing");
  }
  return *n;
}

void Node::allow_keys(std::initializer_list<const char*> allowed) const {
  allow_keys(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void Node::allow_keys(const std::vector<std::string>& allowed) const {
  const auto all = entries();
  for (std::size_t i = 0; i < all.size(); ++i) {
    bool known = false;
    for (const auto& a : allowed) known = known || all[i].first == a;
    if (!known) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      key_node(i).fail("unknown key '" + all[i].first + "' (expected one of: " + list + ")");
    }
  }
}

std::vector<std::pair<std::string, Node>> Node::entries() const {
  expect_map();
  std::vector<std::pair<std::string, Node>> out;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      child(kv.first, path_)
          .fail("keys must be plain names, got " + Node(kv.first, file_, "").describe());
    }
    const std::string key = kv.first.Scalar();
    out.emplace_back(key, child(kv.second, path_.empty() ? key : path_ + "." + key));
  }
  return out;
}

Node Node::key_node(std::size_t index) const {
  expect_map();
  std::size_t i = 0;
  for (const auto& kv : node_) {
    if (i++ == index) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      return child(kv.first, path_.empty() ? key : path_ + "." + key);
    }
  }
  fail("no key " + std::to_string(index));
}

void Node::expect_sequence(const std::string& example) const {
  if (!node_.IsSequence()) {
    fail("expected a list" + (example.empty() ? std::string() : ", e.g. " + example) + ", got " +
         describe());
  }
}

std::size_t Node::size() const {
  expect_sequence();
  return node_.size();
}

Node Node::operator[](std::size_t index) const {
  expect_sequence();
  if (index >= node_.size()) fail("no element " + std::to_string(index));
  return child(node_[index], path_ + "[" + std::to_string(index) + "]");
}

std::vector<Node> Node::items() const {
  expect_sequence();
  std::vector<Node> out;
  for (std::size_t i = 0; i < node_.size(); ++i) {
    out.push_back(child(node_[i], path_ + "[" + std::to_string(i) + "]"));
  }
  return out;
}

const std::string& Node::scalar() const {
  if (!node_.IsScalar()) fail("expected a plain value, got " + describe());
  return node_.Scalar();
}

bool Node::is_quoted() const { return node_.IsScalar() && node_.Tag() == "!"; }

std::string Node::as_string() const { return scalar(); }

bool Node::as_bool() const {
  const auto v = parse_bool(scalar());
  if (!v || is_quoted()) fail("expected true or false, got " + describe());
  return *v;
}

int64_t Node::as_int(int64_t lo, int64_t hi) const {
  const auto v = parse_int(scalar());
  if (!v || is_quoted()) fail("expected an integer, got " + describe());
  if (*v < lo || *v > hi) {
    fail(scalar() + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return *v;
}

double Node::as_double(double lo, double hi, bool allow_non_finite) const {
  const auto v = parse_double(scalar(), allow_non_finite);
  if (!v || is_quoted()) {
    fail(std::string(allow_non_finite ? "expected a number" : "expected a finite number") +
         ", got " + describe());
  }
  if (!std::isnan(*v) && (*v < lo || *v > hi)) {
    fail(scalar() + " is out of range [" + format_bound(lo) + ", " + format_bound(hi) + "]");
  }
  return *v;
}

std::vector<std::string> Node::as_string_list(bool scalar_is_list) const {
  if (scalar_is_list && node_.IsScalar()) return {node_.Scalar()};
  std::vector<std::string> out;
  for (const auto& item : items()) out.push_back(item.as_string());
  return out;
}

std::string Node::get_string(const std::string& key, const std::string& fallback) const {
  const auto n = find(key);
  return n ? n->as_string() : fallback;
}

bool Node::get_bool(const std::string& key, bool fallback) const {
  const auto n = find(key);
  return n ? n->as_bool() : fallback;
}

int64_t Node::get_int(const std::string& key, int64_t fallback, int64_t lo, int64_t hi) const {
  const auto n = find(key);
  return n ? n->as_int(lo, hi) : fallback;
}

double Node::get_double(const std::string& key, double fallback, double lo, double hi) const {
  const auto n = find(key);
  return n ? n->as_double(lo, hi) : fallback;
}

std::string Node::to_flow_text() const {
  YAML::Emitter e;
  e << YAML::Flow << node_;
  return e.c_str();
}

Node load_string(const std::string& text, const std::string& source) {
  try {
    YAML::Node root = YAML::Load(text);
    check_keys(root, source);
    return Node(std::move(root), source, "");
  } catch (const YAML::Exception& e) {
    throw Error(source, e.mark.line < 0 ? 0 : e.mark.line + 1, e.mark.column + 1,
                "malformed YAML (YAML syntax error: " + e.msg + ")");
  }
}

Node load_file(const std::string& path, std::size_t max_bytes) {
  std::string text;
  try {
    text = read_file(path, max_bytes);
  } catch (const harc::Error& e) {
    // read_file's messages start with the path; keep the rest as the message.
    const std::string what = e.what();
    const std::string prefix = path + ": ";
    throw Error(path, 0, 0,
                what.compare(0, prefix.size(), prefix) == 0 ? what.substr(prefix.size()) : what);
  }
  return load_string(text, path);
}

}  // namespace harc::yaml
