#include "harc/introspection/cdr_codec.hpp"

#include <yaml-cpp/yaml.h>
#include <harc/base/yaml.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

namespace harc::introspection {

using Kind = TypeDesc::Kind;

std::size_t primitive_size(Kind k) {
  switch (k) {
    case Kind::kBool:
    case Kind::kByte:
    case Kind::kChar:
    case Kind::kInt8:
    case Kind::kUInt8: return 1;
    case Kind::kInt16:
    case Kind::kUInt16: return 2;
    case Kind::kInt32:
    case Kind::kUInt32:
    case Kind::kFloat32:
    case Kind::kEnum: return 4;
    case Kind::kInt64:
    case Kind::kUInt64:
    case Kind::kFloat64: return 8;
    default: return 0;
  }
}

std::string type_label(const TypeDesc& t) {
  switch (t.kind) {
    case Kind::kBool: return "boolean";
    case Kind::kByte: return "octet";
    case Kind::kChar: return "char";
    case Kind::kInt8: return "int8";
    case Kind::kUInt8: return "uint8";
    case Kind::kInt16: return "int16";
    case Kind::kUInt16: return "uint16";
    case Kind::kInt32: return "int32";
    case Kind::kUInt32: return "uint32";
    case Kind::kInt64: return "int64";
    case Kind::kUInt64: return "uint64";
    case Kind::kFloat32: return "float";
    case Kind::kFloat64: return "double";
    case Kind::kString: return t.bound ? "string<" + std::to_string(t.bound) + ">" : "string";
    case Kind::kEnum:
    case Kind::kStruct: return t.name;
    case Kind::kSequence:
      return "sequence<" + type_label(*t.element) +
             (t.bound ? ", " + std::to_string(t.bound) : "") + ">";
    case Kind::kArray: return type_label(*t.element) + "[" + std::to_string(t.length) + "]";
  }
  return "?";
}

namespace {

// ------------------------------------------------------------------ decoding
class Decoder {
 public:
  Decoder(const uint8_t* data, std::size_t size) : p_(data), size_(size) {}

  Value value(const TypeDesc& t, const std::string& path) {
    switch (t.kind) {
      case Kind::kBool: return Value::boolean(raw<uint8_t>(path) != 0);
      case Kind::kByte:
      case Kind::kUInt8: return Value::unsigned_integer(raw<uint8_t>(path));
      case Kind::kChar: return Value::string(std::string(1, static_cast<char>(raw<uint8_t>(path))));
      case Kind::kInt8: return Value::integer(raw<int8_t>(path));
      case Kind::kInt16: return Value::integer(raw<int16_t>(path));
      case Kind::kUInt16: return Value::unsigned_integer(raw<uint16_t>(path));
      case Kind::kInt32: return Value::integer(raw<int32_t>(path));
      case Kind::kUInt32: return Value::unsigned_integer(raw<uint32_t>(path));
      case Kind::kInt64: return Value::integer(raw<int64_t>(path));
      case Kind::kUInt64: return Value::unsigned_integer(raw<uint64_t>(path));
      case Kind::kFloat32: return Value::real(raw<float>(path));
      case Kind::kFloat64: return Value::real(raw<double>(path));
      case Kind::kEnum: {
        const auto v = raw<uint32_t>(path);
        auto it = t.enumerators.find(v);
        return it != t.enumerators.end() ? Value::string(it->second) : Value::unsigned_integer(v);
      }
      case Kind::kString: {
        const auto n = raw<uint32_t>(path);
        if (n == 0) return Value::string("");
        need(n, path);
        if (p_[pos_ + n - 1] != 0) throw CodecError(path + ": string is not NUL-terminated");
        std::string s(reinterpret_cast<const char*>(p_ + pos_), n - 1);
        pos_ += n;
        if (t.bound && s.size() > t.bound) {
          throw CodecError(path + ": string of " + std::to_string(s.size()) +
                           " characters exceeds its bound " + std::to_string(t.bound));
        }
        return Value::string(std::move(s));
      }
      case Kind::kStruct: {
        Value v;
        v.kind = Value::Kind::kMap;
        for (const auto& [name, mt] : t.members)
          v.fields.emplace_back(name, value(*mt, path + "." + name));
        return v;
      }
      case Kind::kSequence:
      case Kind::kArray: {
        uint32_t n = t.length;
        if (t.kind == Kind::kSequence) {
          n = raw<uint32_t>(path);
          if (t.bound && n > t.bound) {
            throw CodecError(path + ": sequence of " + std::to_string(n) + " exceeds its bound " +
                             std::to_string(t.bound));
          }
          // Every element takes at least one byte: refuse counts the buffer cannot hold
          // before allocating for them.
          if (n > size_ - pos_)
            throw CodecError(path + ": sequence length " + std::to_string(n) +
                             " exceeds the payload");
        }
        Value v;
        v.kind = Value::Kind::kList;
        v.items.reserve(n);
        for (uint32_t i = 0; i < n; ++i)
          v.items.push_back(value(*t.element, path + "." + std::to_string(i)));
        return v;
      }
    }
    throw CodecError(path + ": unsupported type");
  }

  std::size_t pos() const { return pos_; }
  void skip_header() {
    pos_ = 4;
    base_ = 4;
  }
  void set_swap(bool swap) { swap_ = swap; }

 private:
  void need(std::size_t n, const std::string& path) {
    if (n > size_ - pos_) {
      throw CodecError(path + ": payload ends at byte " + std::to_string(size_) + ", needs " +
                       std::to_string(pos_ + n));
    }
  }
  template <class T>
  T raw(const std::string& path) {
    const std::size_t align = sizeof(T);
    const std::size_t rel = pos_ - base_;
    if (rel % align) {
      const std::size_t pad = align - rel % align;
      need(pad, path);
      pos_ += pad;
    }
    need(sizeof(T), path);
    uint8_t b[sizeof(T)];
    std::memcpy(b, p_ + pos_, sizeof(T));
    if (swap_) {
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    }
    pos_ += sizeof(T);
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }

  const uint8_t* p_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::size_t base_ = 0;
  bool swap_ = false;
};

// ------------------------------------------------------------------ encoding
class Encoder {
 public:
  Encoder() : out_{0x00, 0x01, 0x00, 0x00} {}  // CDR_LE encapsulation, no options

  void value(const TypeDesc& t, const YAML::Node& n, const std::string& path) {
    const bool present = n.IsDefined() && !n.IsNull();
    switch (t.kind) {
      case Kind::kBool: {
        bool v = false;
        if (present) {
          const auto b = n.IsScalar() ? yaml::parse_bool(n.Scalar()) : std::nullopt;
          if (!b) fail(n, path, "expected true or false");
          v = *b;
        }
        put<uint8_t>(v ? 1 : 0);
        return;
      }
      case Kind::kChar: {
        std::string s = present ? scalar(n, path) : std::string(1, '\0');
        if (s.size() != 1) fail(n, path, "expected a single character");
        put<uint8_t>(static_cast<uint8_t>(s[0]));
        return;
      }
      case Kind::kByte:
      case Kind::kUInt8: put(uint_in<uint8_t>(n, path, present)); return;
      case Kind::kUInt16: put(uint_in<uint16_t>(n, path, present)); return;
      case Kind::kUInt32: put(uint_in<uint32_t>(n, path, present)); return;
      case Kind::kUInt64: put(uint_in<uint64_t>(n, path, present)); return;
      case Kind::kInt8: put(int_in<int8_t>(n, path, present)); return;
      case Kind::kInt16: put(int_in<int16_t>(n, path, present)); return;
      case Kind::kInt32: put(int_in<int32_t>(n, path, present)); return;
      case Kind::kInt64: put(int_in<int64_t>(n, path, present)); return;
      case Kind::kFloat32: {
        const double v = present ? real(n, path) : 0.0;
        if (std::abs(v) > std::numeric_limits<float>::max())
          fail(n, path, "out of range for float");
        put<float>(static_cast<float>(v));
        return;
      }
      case Kind::kFloat64: put<double>(present ? real(n, path) : 0.0); return;
      case Kind::kEnum: {
        uint32_t v = t.enumerators.empty() ? 0 : t.enumerators.begin()->first;
        if (present) {
          const auto s = scalar(n, path);
          bool found = false;
          for (const auto& [val, label] : t.enumerators) {
            if (label == s || std::to_string(val) == s) {
              v = val;
              found = true;
            }
          }
          if (!found) {
            std::string labels;
            for (const auto& [val, label] : t.enumerators)
              labels += (labels.empty() ? "" : ", ") + label;
            fail(n, path, "'" + s + "' is not one of " + labels);
          }
        }
        put<uint32_t>(v);
        return;
      }
      case Kind::kString: {
        const std::string s = present ? scalar(n, path) : "";
        if (t.bound && s.size() > t.bound)
          fail(n, path, "longer than its bound " + std::to_string(t.bound));
        put<uint32_t>(static_cast<uint32_t>(s.size() + 1));
        out_.insert(out_.end(), s.begin(), s.end());
        out_.push_back(0);
        return;
      }
      case Kind::kStruct: {
        if (present && !n.IsMap()) fail(n, path, "expected a mapping with keys " + member_list(t));
        if (present) {
          for (const auto& kv : n) {
            const auto key = kv.first.as<std::string>();
            bool known = false;
            for (const auto& m : t.members) known = known || m.first == key;
            if (!known)
              fail(kv.first, join(path, key),
                   "unknown field (expected one of " + member_list(t) + ")");
          }
        }
        for (const auto& [name, mt] : t.members) {
          value(*mt, present ? n[name] : YAML::Node(), join(path, name));
        }
        return;
      }
      case Kind::kSequence:
      case Kind::kArray: {
        if (present && !n.IsSequence()) fail(n, path, "expected a list [a, b, ...]");
        const std::size_t count = present ? n.size() : 0;
        if (t.kind == Kind::kArray) {
          if (present && count != t.length) {
            fail(n, path,
                 "expected exactly " + std::to_string(t.length) + " elements, got " +
                     std::to_string(count));
          }
          for (uint32_t i = 0; i < t.length; ++i) {
            value(*t.element, present ? n[i] : YAML::Node(), path + "." + std::to_string(i));
          }
          return;
        }
        if (t.bound && count > t.bound)
          fail(n, path, "more than its bound " + std::to_string(t.bound) + " elements");
        put<uint32_t>(static_cast<uint32_t>(count));
        for (std::size_t i = 0; i < count; ++i)
          value(*t.element, n[i], path + "." + std::to_string(i));
        return;
      }
    }
  }

  std::vector<uint8_t> take() { return std::move(out_); }

 private:
  static std::string join(const std::string& path, const std::string& name) {
    return path.empty() ? name : path + "." + name;
  }
  static std::string member_list(const TypeDesc& t) {
    std::string s;
    for (const auto& m : t.members) s += (s.empty() ? "" : ", ") + m.first;
    return s;
  }
  [[noreturn]] static void fail(const YAML::Node& n, const std::string& path,
                                const std::string& why) {
    const int line = n.IsDefined() ? n.Mark().line + 1 : 0;
    throw CodecError((line > 0 ? "line " + std::to_string(line) + ": " : std::string()) +
                     (path.empty() ? "message" : path) + ": " + why);
  }
  static std::string scalar(const YAML::Node& n, const std::string& path) {
    if (!n.IsScalar()) fail(n, path, "expected a plain value");
    return n.Scalar();
  }
  // Scalars read as harc::yaml reads them (parameters, deployment and device files): integers
  // decimal, 0x… hex or 0o… octal ("010" is ten), booleans true/false.
  static double real(const YAML::Node& n, const std::string& path) {
    const auto s = scalar(n, path);
    const auto v = yaml::parse_double(s, true);
    if (!v) fail(n, path, "expected a number, got '" + s + "'");
    if (!std::isfinite(*v)) fail(n, path, "non-finite value '" + s + "' rejected");
    return *v;
  }
  template <class T>
  static T int_in(const YAML::Node& n, const std::string& path, bool present) {
    if (!present) return 0;
    const auto s = scalar(n, path);
    const auto v = yaml::parse_int(s);
    if (!v) fail(n, path, "expected an integer, got '" + s + "'");
    if (*v < std::numeric_limits<T>::min() || *v > std::numeric_limits<T>::max()) {
      fail(n, path,
           s + " is out of range [" + std::to_string(std::numeric_limits<T>::min()) + ", " +
               std::to_string(std::numeric_limits<T>::max()) + "]");
    }
    return static_cast<T>(*v);
  }
  template <class T>
  static T uint_in(const YAML::Node& n, const std::string& path, bool present) {
    if (!present) return 0;
    const auto s = scalar(n, path);
    const auto v = yaml::parse_uint(s);
    const auto out_of_range = [&] {
      fail(n, path,
           s + " is out of range [0, " + std::to_string(std::numeric_limits<T>::max()) + "]");
    };
    if (!v) {
      if (const auto negative = yaml::parse_int(s); negative && *negative < 0) out_of_range();
      fail(n, path, "expected an unsigned integer, got '" + s + "'");
    }
    if (*v > std::numeric_limits<T>::max()) out_of_range();
    return static_cast<T>(*v);
  }
  template <class T>
  void put(T v) {
    const std::size_t rel = out_.size() - 4;
    if (rel % sizeof(T)) out_.resize(out_.size() + sizeof(T) - rel % sizeof(T), 0);
    uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));  // little-endian host (x86-64, armhf)
    out_.insert(out_.end(), b, b + sizeof(T));
  }

  std::vector<uint8_t> out_;
};

void template_of(const TypeDesc& t, YAML::Emitter& e) {
  switch (t.kind) {
    case Kind::kStruct:
      e << YAML::BeginMap;
      for (const auto& [name, mt] : t.members) {
        e << YAML::Key << name << YAML::Value;
        template_of(*mt, e);
      }
      e << YAML::EndMap;
      return;
    case Kind::kSequence: e << YAML::Flow << YAML::BeginSeq << YAML::EndSeq; return;
    case Kind::kArray:
      e << YAML::Flow << YAML::BeginSeq;
      for (uint32_t i = 0; i < t.length; ++i) template_of(*t.element, e);
      e << YAML::EndSeq;
      return;
    case Kind::kString: e << YAML::DoubleQuoted << ""; return;
    case Kind::kBool: e << false; return;
    case Kind::kFloat32:
    case Kind::kFloat64: e << 0.0; return;
    case Kind::kEnum:
      e << (t.enumerators.empty() ? std::string("0") : t.enumerators.begin()->second);
      return;
    case Kind::kChar: e << YAML::DoubleQuoted << " "; return;
    default: e << 0; return;
  }
}

}  // namespace

Value decode_cdr(const TypeDesc& type, const uint8_t* data, std::size_t size) {
  if (size < 4)
    throw CodecError("payload of " + std::to_string(size) + " bytes has no encapsulation header");
  const uint8_t scheme = data[1];
  if (data[0] != 0 || (scheme != 0x00 && scheme != 0x01)) {
    std::ostringstream os;
    os << "encapsulation 0x" << std::hex << (data[0] << 8 | data[1])
       << " is not plain CDR (XCDR1 big/little endian)";
    throw CodecError(os.str());
  }
  Decoder d(data, size);
  d.skip_header();
  d.set_swap(scheme == 0x00);  // CDR_BE on a little-endian host
  return d.value(type, type.name.empty() ? "message" : "message");
}

std::vector<uint8_t> encode_cdr(const TypeDesc& type, const YAML::Node& yaml) {
  Encoder e;
  e.value(type, yaml, "");
  return e.take();
}

std::vector<uint8_t> encode_cdr_yaml(const TypeDesc& type, const std::string& text,
                                     const std::string& source) {
  YAML::Node n;
  try {
    n = yaml::load_string(text, source).raw();
  } catch (const ConfigError& e) {  // "source:line:col: malformed YAML (YAML syntax error: …)"
    throw CodecError(e.what());
  }
  try {
    return encode_cdr(type, n);
  } catch (const CodecError& e) {
    throw CodecError(source + ": " + e.what() + " (the shape is: " + yaml_template(type) + ")");
  }
}

std::string yaml_template(const TypeDesc& type) {
  YAML::Emitter e;
  e << YAML::Flow;
  template_of(type, e);
  return e.c_str();
}

}  // namespace harc::introspection
