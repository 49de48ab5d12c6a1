#pragma once
// The CAN library's exceptions, on harc's one hierarchy (harc/base/error.hpp): unusable
// configuration and transports throw these; expected runtime outcomes (SDO abort, lost
// frame) are values.
#include <harc/base/error.hpp>

namespace harc::can {

/// A device file that cannot be used; what() names the file, line and field.
class DeviceFileError : public ConfigError {
 public:
  using ConfigError::ConfigError;
};

/// A transport that cannot be opened (socket, bind, bad URI); what() carries errno text.
class TransportError : public IoError {
 public:
  using IoError::IoError;
};

}  // namespace harc::can
