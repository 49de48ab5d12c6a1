#pragma once
// The one conversion between harc::Time / harc::Duration and Fast DDS's own time types
// (QoS durations, sample timestamps). Messages use msg_time.hpp instead.

#include <harc/base/time.hpp>

#include <fastdds/rtps/common/Time_t.h>

namespace harc {

eprosima::fastrtps::Duration_t to_dds(Duration d);
Duration from_dds(const eprosima::fastrtps::Duration_t& d);
/// A sample's source or reception timestamp.
Time from_dds(const eprosima::fastrtps::rtps::Time_t& t);

}  // namespace harc
