#include "harc/introspection/value.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace harc::introspection {

namespace {
/// A scalar of kind `k` whose value sits in `field`.
template <class T>
Value scalar(Value::Kind k, T Value::*field, T v) {
  Value x;
  x.kind = k;
  x.*field = std::move(v);
  return x;
}
}  // namespace

Value Value::boolean(bool v) { return scalar(Kind::kBool, &Value::b, v); }
Value Value::integer(int64_t v) { return scalar(Kind::kInt, &Value::i, v); }
Value Value::unsigned_integer(uint64_t v) { return scalar(Kind::kUInt, &Value::u, v); }
Value Value::real(double v) { return scalar(Kind::kFloat, &Value::f, v); }
Value Value::string(std::string v) { return scalar(Kind::kString, &Value::s, std::move(v)); }

namespace {

// Shortest text that reads back as the same double, always with a '.' or exponent so that
// YAML and JSON readers keep it a float.
std::string format_double(double v, bool json) {
  if (std::isnan(v)) return json ? "null" : ".nan";
  if (std::isinf(v)) return json ? "null" : (v > 0 ? ".inf" : "-.inf");
  char buf[40];
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s = buf;
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

bool plain_yaml_ok(const std::string& s) {
  if (s.empty() || s != s.substr(0, s.find_last_not_of(' ') + 1) || s[0] == ' ') return false;
  static const char* const kReserved[] = {"true", "false", "True", "False", "TRUE", "FALSE", "yes",
                                          "no",   "Yes",   "No",   "on",    "off",  "On",    "Off",
                                          "null", "Null",  "NULL", "~",     "y",    "n"};
  for (const char* r : kReserved) {
    if (s == r) return false;
  }
  if (std::string("-?:,[]{}#&*!|>'\"%@`").find(s[0]) != std::string::npos) return false;
  if (s.find(": ") != std::string::npos || s.find(" #") != std::string::npos || s.back() == ':')
    return false;
  for (unsigned char c : s) {
    if (c < 0x20 || c == 0x7f) return false;
  }
  // Looks like a number: quote so it stays a string.
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  if (end && *end == '\0') return false;
  return true;
}

std::string escaped(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          out += b;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

std::string yaml_string(const std::string& s) {
  if (plain_yaml_ok(s)) return s;
  bool control = false;
  for (unsigned char c : s) control = control || c < 0x20 || c == 0x7f;
  if (control) return escaped(s);
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string scalar(const Value& v, bool json) {
  switch (v.kind) {
    case Value::Kind::kBool: return v.b ? "true" : "false";
    case Value::Kind::kInt: return std::to_string(v.i);
    case Value::Kind::kUInt: return std::to_string(v.u);
    case Value::Kind::kFloat: return format_double(v.f, json);
    case Value::Kind::kString: return json ? escaped(v.s) : yaml_string(v.s);
    default: return "";
  }
}

bool is_container(const Value& v) {
  return v.kind == Value::Kind::kList || v.kind == Value::Kind::kMap;
}

void yaml(const Value& v, int indent, const PrintOptions& o, std::ostringstream& os);

// A container value after "key:" or "-": on the following lines, or inline when empty.
void yaml_child(const Value& v, int indent, const PrintOptions& o, std::ostringstream& os) {
  if (v.kind == Value::Kind::kList && v.items.empty()) {
    os << " []\n";
  } else if (v.kind == Value::Kind::kMap && v.fields.empty()) {
    os << " {}\n";
  } else if (is_container(v)) {
    os << "\n";
    yaml(v, indent, o, os);
  } else {
    os << " " << scalar(v, false) << "\n";
  }
}

void yaml(const Value& v, int indent, const PrintOptions& o, std::ostringstream& os) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  if (v.kind == Value::Kind::kMap) {
    for (const auto& [k, f] : v.fields) {
      os << pad << k << ":";
      // Lists under a key sit at the key's own indentation, as ros2 topic echo prints them.
      yaml_child(f, f.kind == Value::Kind::kList ? indent : indent + 2, o, os);
    }
    return;
  }
  if (v.kind == Value::Kind::kList) {
    const std::size_t n =
        o.max_elements ? std::min(o.max_elements, v.items.size()) : v.items.size();
    for (std::size_t i = 0; i < n; ++i) {
      const auto& item = v.items[i];
      if (item.kind == Value::Kind::kMap && !item.fields.empty()) {
        // "- first: 1\n  second: 2"
        std::ostringstream inner;
        yaml(item, indent + 2, o, inner);
        std::string text = inner.str();
        os << pad << "- " << text.substr(static_cast<std::size_t>(indent) + 2);
      } else {
        os << pad << "-";
        yaml_child(item, indent + 2, o, os);
      }
    }
    if (n < v.items.size()) os << pad << "- '... (" << v.items.size() - n << " more)'\n";
    return;
  }
  os << pad << scalar(v, false) << "\n";
}

void json(const Value& v, const PrintOptions& o, std::ostringstream& os) {
  if (v.kind == Value::Kind::kMap) {
    os << "{";
    for (std::size_t i = 0; i < v.fields.size(); ++i) {
      os << (i ? "," : "") << escaped(v.fields[i].first) << ":";
      json(v.fields[i].second, o, os);
    }
    os << "}";
  } else if (v.kind == Value::Kind::kList) {
    const std::size_t n =
        o.max_elements ? std::min(o.max_elements, v.items.size()) : v.items.size();
    os << "[";
    for (std::size_t i = 0; i < n; ++i) {
      os << (i ? "," : "");
      json(v.items[i], o, os);
    }
    if (n < v.items.size()) os << (n ? "," : "") << "\"... (" << v.items.size() - n << " more)\"";
    os << "]";
  } else {
    os << scalar(v, true);
  }
}

}  // namespace

std::string to_yaml(const Value& v, const PrintOptions& options) {
  std::ostringstream os;
  if (is_container(v) && !(v.kind == Value::Kind::kMap && v.fields.empty()) &&
      !(v.kind == Value::Kind::kList && v.items.empty())) {
    yaml(v, 0, options, os);
  } else if (v.kind == Value::Kind::kMap) {
    os << "{}\n";
  } else if (v.kind == Value::Kind::kList) {
    os << "[]\n";
  } else {
    os << scalar(v, false) << "\n";
  }
  return os.str();
}

std::string to_json(const Value& v, const PrintOptions& options) {
  std::ostringstream os;
  json(v, options, os);
  return os.str();
}

std::optional<Value> select(const Value& v, const std::string& path) {
  const Value* cur = &v;
  std::size_t start = 0;
  while (start <= path.size() && !path.empty()) {
    const auto dot = path.find('.', start);
    const std::string step =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (cur->kind == Value::Kind::kMap) {
      const Value* next = nullptr;
      for (const auto& [k, f] : cur->fields) {
        if (k == step) next = &f;
      }
      if (!next) return std::nullopt;
      cur = next;
    } else if (cur->kind == Value::Kind::kList) {
      char* end = nullptr;
      const unsigned long idx = std::strtoul(step.c_str(), &end, 10);
      if (step.empty() || *end != '\0' || idx >= cur->items.size()) return std::nullopt;
      cur = &cur->items[idx];
    } else {
      return std::nullopt;
    }
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return *cur;
}

}  // namespace harc::introspection
