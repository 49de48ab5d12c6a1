#pragma once
// Incremental encoder accumulation: raw 32-bit counts wrap; the accumulated tick count and
// the speed over the last sample interval do not.
#include <cstdint>

#include "harc/can/canopen.hpp"

namespace harc::can {

class IncrementalEncoder {
 public:
  /// @param counts_per_rev counts per revolution (> 0); @param direction +1 / -1.
  IncrementalEncoder(double counts_per_rev, int direction);
  /// Feeds one raw reading taken at `sample_time`. The first reading sets the origin.
  void update(uint32_t raw, Duration sample_time);
  void reset();
  int64_t ticks() const { return ticks_; }       ///< accumulated, direction applied
  double angle_rad() const;                      ///< ticks as wheel angle
  double speed_rad_s() const { return speed_; }  ///< over the last interval
  bool valid() const { return have_; }

 private:
  double counts_per_rev_;
  int direction_;
  bool have_ = false;
  uint32_t last_raw_ = 0;
  Duration last_time_{0};
  int64_t ticks_ = 0;
  double speed_ = 0.0;
};

}  // namespace harc::can
