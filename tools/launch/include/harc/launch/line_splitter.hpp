#pragma once
// Splits a child's output stream into lines with a bounded buffer: each byte is looked at
// once (no rescans, however the stream is cut into reads), and a line longer than the limit
// is delivered cut to its first max_line_bytes with cut = true; the rest of it, up to its
// newline, is dropped. Memory stays at most max_line_bytes whatever the child writes.
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

namespace harc::launch {

class LineSplitter {
 public:
  using OnLine = std::function<void(std::string_view line, bool cut)>;
  /// @throws InvalidArgument unless max_line_bytes >= 1.
  explicit LineSplitter(std::size_t max_line_bytes);

  /// Feeds bytes; on_line gets every line completed by them (without its '\n').
  void feed(const char* data, std::size_t size, const OnLine& on_line);
  /// Delivers a last partial line (if any) and resets.
  void finish(const OnLine& on_line);
  std::size_t buffered() const { return buf_.size(); }

 private:
  std::size_t max_;
  std::string buf_;
  bool dropping_ = false;  // inside a line already delivered cut: skip to its newline
};

}  // namespace harc::launch
