#include <harc/runtime/dds_time.hpp>

namespace harc {

eprosima::fastrtps::Duration_t to_dds(Duration d) {
  const SecNanosec s = split_seconds(Time(d.count()));
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(s.sec), s.nanosec);
}

Duration from_dds(const eprosima::fastrtps::Duration_t& d) {
  return join_seconds(d.seconds, d.nanosec).since_epoch();
}

Time from_dds(const eprosima::fastrtps::rtps::Time_t& t) {
  return join_seconds(t.seconds(), t.nanosec());
}

}  // namespace harc
