#pragma once
// Three kinds of checks (Drake's DRAKE_THROW_UNLESS / DRAKE_DEMAND / DRAKE_ASSERT):
//
//   HARC_THROW_UNLESS(cond, values...)  caller input: throws harc::InvalidArgument naming the
//                                       condition, where it failed and each value by name:
//                                       "requirement 'dt > 0' failed at x.cpp:12 (dt = -1)";
//   HARC_ASSERT(cond)                   broken internal invariant: aborts with file:line;
//   HARC_DEBUG_ASSERT(cond)             as HARC_ASSERT, compiled out with NDEBUG.

#include <harc/base/error.hpp>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace harc::detail {

/// Splits the stringified argument list "a, f(b, c), d" at top-level commas.
std::vector<std::string> split_argument_names(const char* names);

/// `names` is the macro's stringified argument list "cond, a, b"; the first value is the
/// (false) condition itself and is not printed.
template <class Cond, class... Args>
[[noreturn]] void throw_invalid(const char* file, int line, const char* names, const Cond& /*cond*/,
                                const Args&... values) {
  const std::vector<std::string> name_list = split_argument_names(names);
  std::ostringstream out;
  out << "requirement '" << (name_list.empty() ? "?" : name_list[0]) << "' failed at " << file
      << ":" << line;
  if constexpr (sizeof...(Args) > 0) {
    out << " (";
    std::size_t i = 1;
    ((out << (i > 1 ? ", " : "") << (i < name_list.size() ? name_list[i] : "?") << " = " << values,
      ++i),
     ...);
    out << ")";
  }
  throw InvalidArgument(out.str());
}

[[noreturn]] void abort_invariant(const char* cond, const char* file, int line);

}  // namespace harc::detail

// The condition is the first argument; HARC_DETAIL_FIRST picks it without a GNU extension.
#define HARC_DETAIL_FIRST(first, ...) first
#define HARC_THROW_UNLESS(...)                                                      \
  do {                                                                              \
    if (!(HARC_DETAIL_FIRST(__VA_ARGS__, 0))) {                                     \
      ::harc::detail::throw_invalid(__FILE__, __LINE__, #__VA_ARGS__, __VA_ARGS__); \
    }                                                                               \
  } while (false)
#define HARC_ASSERT(cond)                                                    \
  do {                                                                       \
    if (!(cond)) ::harc::detail::abort_invariant(#cond, __FILE__, __LINE__); \
  } while (false)
#ifdef NDEBUG
#define HARC_DEBUG_ASSERT(cond) ((void)0)
#else
#define HARC_DEBUG_ASSERT(cond) HARC_ASSERT(cond)
#endif
