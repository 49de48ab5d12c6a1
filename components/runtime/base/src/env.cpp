#include <harc/base/env.hpp>
#include <harc/base/error.hpp>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <string>

namespace harc {

std::optional<long long> env_integer(const char* name, std::string_view expected) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(text, &end, 10);
  // strtoll skips leading blanks and accepts "12k" up to the k: neither is a number here.
  const bool blank_first = std::isspace(static_cast<unsigned char>(*text)) != 0;
  if (*end != '\0' || errno == ERANGE || blank_first) {
    throw ConfigError(std::string(name) + ": expected " + std::string(expected) + ", got '" + text +
                      "'");
  }
  return value;
}

}  // namespace harc
