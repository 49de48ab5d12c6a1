#include <harc/runtime/msg_time.hpp>

#include <cstdint>
#include <limits>

namespace harc {
namespace {

SecNanosec saturated(Time t) {
  constexpr int64_t kMaxNs =
      int64_t{std::numeric_limits<int32_t>::max()} * 1'000'000'000 + 999'999'999;
  constexpr int64_t kMinNs = int64_t{std::numeric_limits<int32_t>::min()} * 1'000'000'000;
  const int64_t ns = t.nanoseconds();
  return split_seconds(Time(ns > kMaxNs ? kMaxNs : ns < kMinNs ? kMinNs : ns));
}

}  // namespace

builtin_interfaces::msg::Time to_msg(Time t) {
  const SecNanosec s = saturated(t);
  builtin_interfaces::msg::Time m;
  m.sec(static_cast<int32_t>(s.sec));
  m.nanosec(s.nanosec);
  return m;
}

Time from_msg(const builtin_interfaces::msg::Time& t) { return join_seconds(t.sec(), t.nanosec()); }

builtin_interfaces::msg::Duration to_msg(Duration d) {
  const SecNanosec s = saturated(Time(d.count()));
  builtin_interfaces::msg::Duration m;
  m.sec(static_cast<int32_t>(s.sec));
  m.nanosec(s.nanosec);
  return m;
}

Duration from_msg(const builtin_interfaces::msg::Duration& d) {
  return join_seconds(d.sec(), d.nanosec()).since_epoch();
}

}  // namespace harc
