#pragma once
// harc's one exception hierarchy. Every library, core and tool throws a subclass of
// harc::Error; which subclass says what the caller should do with it:
//
//   Error                 root (catch this to catch anything harc throws)
//   ├─ InvalidArgument    a caller broke a documented contract (NaN, empty, out of range)
//   ├─ ConfigError        a configuration is wrong: parameter, parameter/deployment/device
//   │  │                  file, map, model file. Processes print one line, exit status 2.
//   │  └─ UsageError      a command line is wrong (unknown flag, missing value); exit 2
//   ├─ FormatError        data that cannot be decoded (a bag, a CDR buffer, a packet)
//   ├─ IoError            the operating system refused (open, bind, read), errno text kept
//   └─ DdsError           a DDS entity could not be created or a DDS call failed
//
// Expected outcomes (an SDO abort, a lost frame, no path found) are status values, not
// exceptions. The check macros that throw these live in <harc/base/check.hpp>.

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace harc {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~Error() override;
};

class InvalidArgument : public Error {
 public:
  using Error::Error;
  ~InvalidArgument() override;
};

class ConfigError : public Error {
 public:
  using Error::Error;
  ~ConfigError() override;
};

class UsageError : public ConfigError {
 public:
  using ConfigError::ConfigError;
  ~UsageError() override;
};

class FormatError : public Error {
 public:
  using Error::Error;
  ~FormatError() override;
};

class IoError : public Error {
 public:
  using Error::Error;
  ~IoError() override;
};

class DdsError : public Error {
 public:
  using Error::Error;
  ~DdsError() override;
};

/// Concatenates values with operator<<: harc::str("dt=", dt, " s").
template <class... Args>
std::string str(Args&&... args) {
  std::ostringstream out;
  (out << ... << std::forward<Args>(args));
  return out.str();
}

/// The exit status a process reports for an exception: 2 for ConfigError (and UsageError),
/// 1 for everything else.
int exit_status_for(const std::exception& e);

}  // namespace harc
