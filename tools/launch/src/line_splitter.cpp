#include "harc/launch/line_splitter.hpp"

#include <harc/base/check.hpp>

#include <cstring>

namespace harc::launch {

LineSplitter::LineSplitter(std::size_t max_line_bytes) : max_(max_line_bytes) {
  HARC_THROW_UNLESS(max_line_bytes >= 1, max_line_bytes);
}

void LineSplitter::feed(const char* data, std::size_t size, const OnLine& on_line) {
  const char* p = data;
  const char* const end = data + size;
  while (p < end) {
    const auto* nl =
        static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    const char* const stop = nl ? nl : end;
    if (dropping_) {
      if (!nl) return;
      dropping_ = false;
      p = nl + 1;
      continue;
    }
    const auto seg = static_cast<std::size_t>(stop - p);
    if (buf_.size() + seg > max_) {
      buf_.append(p, max_ - buf_.size());
      on_line(buf_, true);
      buf_.clear();
      if (!nl) {
        dropping_ = true;
        return;
      }
    } else if (nl) {
      if (buf_.empty()) {
        on_line(std::string_view(p, seg), false);
      } else {
        buf_.append(p, seg);
        on_line(buf_, false);
        buf_.clear();
      }
    } else {
      buf_.append(p, seg);
      return;
    }
    p = nl + 1;
  }
}

void LineSplitter::finish(const OnLine& on_line) {
  if (!buf_.empty()) on_line(buf_, false);
  buf_.clear();
  dropping_ = false;
}

}  // namespace harc::launch
