#include "harc/bag/recorded_qos.hpp"

#include <harc/base/yaml.hpp>

#include <exception>

namespace harc::bag {
namespace {

// One profile's policy: rosbag2 writes the rmw enum (Humble) or its name (Jazzy and later).
bool policy_is(const yaml::Node& profile, const char* key, int number, const char* name) {
  const auto value = profile.find(key);
  if (!value || !value->is_scalar()) return false;
  const std::string& text = value->scalar();
  return text == std::to_string(number) || text == name;
}

}  // namespace

RecordedQos recorded_qos(const std::map<std::string, std::string>& channel_metadata) {
  RecordedQos q;
  if (auto it = channel_metadata.find("qos"); it != channel_metadata.end()) {
    q.reliable = it->second.rfind("best_effort", 0) != 0;
    q.transient_local = it->second.find("transient_local") != std::string::npos;
    return q;
  }
  const auto it = channel_metadata.find("offered_qos_profiles");
  if (it == channel_metadata.end() || it->second.empty()) return q;
  try {
    const auto profiles = yaml::load_string(it->second, "offered_qos_profiles");
    if (!profiles.is_sequence() || profiles.size() == 0) {
      q.problem = "offered_qos_profiles is not a list of profiles";
      return q;
    }
    bool all_best_effort = true, all_transient_local = true;
    for (const auto& p : profiles.items()) {
      if (!p.is_map()) {
        q.problem = "an offered QoS profile is not a map";
        return RecordedQos{true, false, q.problem};
      }
      all_best_effort = all_best_effort && policy_is(p, "reliability", 2, "best_effort");
      all_transient_local = all_transient_local && policy_is(p, "durability", 1, "transient_local");
    }
    q.reliable = !all_best_effort;
    q.transient_local = all_transient_local;
  } catch (const std::exception& e) {  // yaml::Error, or anything yaml-cpp lets through
    q.problem = std::string("offered_qos_profiles: ") + e.what();
  }
  return q;
}

std::string rosbag2_qos_profiles(const RecordedQos& qos) {
  // rmw enums: history 3 unknown (as rosbag2 records it), reliability 1 reliable / 2 best
  // effort, durability 1 transient local / 2 volatile, liveliness 1 automatic; durations
  // "infinite" as rmw writes them.
  const char* const infinite = "\n    sec: 9223372036\n    nsec: 854775807";
  return std::string("- history: 3\n  depth: 0\n  reliability: ") + (qos.reliable ? "1" : "2") +
         "\n  durability: " + (qos.transient_local ? "1" : "2") + "\n  deadline:" + infinite +
         "\n  lifespan:" + infinite + "\n  liveliness: 1\n  liveliness_lease_duration:" + infinite +
         "\n  avoid_ros_namespace_conventions: false";
}

}  // namespace harc::bag
