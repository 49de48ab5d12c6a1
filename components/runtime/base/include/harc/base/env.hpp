#pragma once
// Settings read from the environment: one parser, so that every $HARC_* integer is refused
// the same way (a whole decimal number or a ConfigError that names the variable).

#include <optional>
#include <string_view>

namespace harc {

/// The integer in environment variable `name`: nullopt when it is unset or empty.
/// `expected` says what it holds, for the error ("microseconds", "a size in KiB").
/// @throws ConfigError "NAME: expected <expected>, got '<text>'" for anything but an optional
///         sign and decimal digits, or a number outside long long's range.
std::optional<long long> env_integer(const char* name, std::string_view expected);

}  // namespace harc
