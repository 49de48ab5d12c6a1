#include <harc/base/check.hpp>
#include <harc/base/error.hpp>

namespace harc {

// Out-of-line destructors give each class one vtable and one typeinfo in libharc_base, so
// an exception thrown in a component plugin (loaded RTLD_LOCAL) is caught by its base class
// in the process.
Error::~Error() = default;
InvalidArgument::~InvalidArgument() = default;
ConfigError::~ConfigError() = default;
UsageError::~UsageError() = default;
FormatError::~FormatError() = default;
IoError::~IoError() = default;
DdsError::~DdsError() = default;

int exit_status_for(const std::exception& e) {
  return dynamic_cast<const ConfigError*>(&e) != nullptr ? 2 : 1;
}

namespace detail {

std::vector<std::string> split_argument_names(const char* names) {
  std::vector<std::string> out;
  std::string current;
  int depth = 0;
  for (const char* p = names; *p != '\0'; ++p) {
    const char c = *p;
    if (c == '(' || c == '[' || c == '{' || c == '<') ++depth;
    if (c == ')' || c == ']' || c == '}' || c == '>') --depth;
    if (c == ',' && depth <= 0) {
      out.push_back(current);
      current.clear();
      continue;
    }
    if (!(current.empty() && c == ' ')) current += c;
  }
  if (!current.empty()) out.push_back(current);
  return out;
}

void abort_invariant(const char* cond, const char* file, int line) {
  std::fprintf(stderr, "harc: internal invariant '%s' broken at %s:%d\n", cond, file, line);
  std::abort();
}

}  // namespace detail
}  // namespace harc
