#pragma once
// The one strict YAML reader behind every file harc reads: deployment files, CAN device
// files, parameter files, maps, cell files.
//
// A yaml::Node is a yaml-cpp node that remembers the file it came from and its path inside
// the document ("drives[1].node_id"). Every mistake throws harc::ConfigError with one line
//
//     file:line:col: path: what is wrong
//
// (line and column 1-based, left out when yaml-cpp knows no position). Readers are strict:
// a key nobody reads is an error (`allow_keys`), a quoted scalar is a string and never a
// number, integers are decimal (or 0x… hex, 0o… octal: "010" is ten, as in YAML 1.2),
// booleans are true/false, numbers must be finite unless asked otherwise. Loading already
// refuses what no reader could mean: a mapping key that is not a plain value ("? [a, b]")
// and a key given twice in one mapping.

#include <yaml-cpp/yaml.h>
#include <harc/base/error.hpp>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace harc::yaml {

/// What every reader error is: a ConfigError whose what() is "file[:line:col]: message", with
/// the parts kept apart so that a caller can re-label the error without parsing its text.
class Error : public ConfigError {
 public:
  Error(std::string file, int line, int column, std::string message);
  ~Error() override;
  const std::string& file() const { return file_; }
  int line() const { return line_; }      ///< 1-based; 0 when not tied to a position
  int column() const { return column_; }  ///< 1-based; 0 when unknown
  /// The text after "file:line:col: ".
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string message_;
};

/// Files larger than this are refused before parsing (a config file is kilobytes).
constexpr std::size_t kDefaultMaxFileBytes = 16u << 20;

class Node {
 public:
  Node(YAML::Node node, std::string file, std::string path);

  const std::string& file() const { return file_; }
  /// Path inside the document: "" (root), "hosts", "processes[2].name".
  const std::string& path() const { return path_; }
  /// 1-based line and column; 0 when unknown.
  int line() const;
  int column() const;
  /// "file:line:col" (or "file" when the position is unknown).
  std::string where() const;

  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }
  /// An explicit `~`/`null`, or nothing at all.
  bool is_null() const { return !node_.IsDefined() || node_.IsNull(); }
  /// "a map", "a list", "'text'", "nothing": for messages.
  std::string describe() const;

  // --- maps ---------------------------------------------------------------------------
  /// Throws unless this is a map. `example` is appended to the message, e.g. "{a: 1}".
  void expect_map(const std::string& example = "") const;
  bool has(const std::string& key) const;
  /// The value under `key`; throws "missing" when absent or null.
  Node at(const std::string& key) const;
  /// The value under `key`, or nullopt when absent or null.
  std::optional<Node> find(const std::string& key) const;
  /// Throws on the first key not in `allowed`, naming it and listing the allowed ones.
  void allow_keys(std::initializer_list<const char*> allowed) const;
  void allow_keys(const std::vector<std::string>& allowed) const;
  /// (key, value) in document order; keys must be plain scalars.
  std::vector<std::pair<std::string, Node>> entries() const;
  /// The key itself as a node (for messages that point at a key); index into entries().
  Node key_node(std::size_t index) const;

  // --- sequences ----------------------------------------------------------------------
  void expect_sequence(const std::string& example = "") const;
  std::size_t size() const;
  Node operator[](std::size_t index) const;
  std::vector<Node> items() const;

  // --- scalars ------------------------------------------------------------------------
  std::string as_string() const;
  bool as_bool() const;
  int64_t as_int(int64_t lo = std::numeric_limits<int64_t>::min(),
                 int64_t hi = std::numeric_limits<int64_t>::max()) const;
  /// Finite unless allow_non_finite (then .nan/.inf/-.inf are read too); inclusive range.
  double as_double(double lo = -std::numeric_limits<double>::infinity(),
                   double hi = std::numeric_limits<double>::infinity(),
                   bool allow_non_finite = false) const;
  /// A list of strings; a plain scalar is a list of one when `scalar_is_list`.
  std::vector<std::string> as_string_list(bool scalar_is_list = false) const;
  /// The scalar without conversion (what the file says).
  const std::string& scalar() const;
  /// True for a scalar written in quotes (a string, whatever it looks like).
  bool is_quoted() const;

  // --- optional values with defaults ---------------------------------------------------
  std::string get_string(const std::string& key, const std::string& fallback) const;
  bool get_bool(const std::string& key, bool fallback) const;
  int64_t get_int(const std::string& key, int64_t fallback,
                  int64_t lo = std::numeric_limits<int64_t>::min(),
                  int64_t hi = std::numeric_limits<int64_t>::max()) const;
  double get_double(const std::string& key, double fallback,
                    double lo = -std::numeric_limits<double>::infinity(),
                    double hi = std::numeric_limits<double>::infinity()) const;

  /// Throws yaml::Error "where: path: why".
  [[noreturn]] void fail(const std::string& why) const;

  /// The node as flow-style YAML text (`[1, 2]`, `{a: b}`, `"q"`), e.g. to store a value.
  std::string to_flow_text() const;
  const YAML::Node& raw() const { return node_; }

 private:
  Node child(const YAML::Node& n, const std::string& path) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
};

/// Reads and parses a YAML file: must be a regular file of at most `max_bytes`.
/// Throws ConfigError naming the file (unreadable, too large, not a file, syntax error at
/// line:col).
Node load_file(const std::string& path, std::size_t max_bytes = kDefaultMaxFileBytes);
/// Parses YAML text (rejecting complex and duplicate keys, at their line:col); `source` names it in
/// messages (a file name, "-p x.y:=…").
Node load_string(const std::string& text, const std::string& source);

/// Strict scalar conversions without a Node (for values given on a command line).
/// Return nullopt when `text` is not of that type.
std::optional<bool> parse_bool(const std::string& text);
std::optional<int64_t> parse_int(const std::string& text);
/// As parse_int, over [0, 2^64 - 1] (a uint64 field); no sign but '+'.
std::optional<uint64_t> parse_uint(const std::string& text);
std::optional<double> parse_double(const std::string& text, bool allow_non_finite = false);

}  // namespace harc::yaml
