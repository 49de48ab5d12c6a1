#pragma once
// The QoS a bag says its topic was published with, for `harc bag play`: from harc's own
// channel metadata ("qos": "reliable|best_effort,volatile|transient_local") or from rosbag2's
// ("offered_qos_profiles": a YAML list of the recorded publishers' profiles, with enum numbers
// as Humble writes them — reliability 1 reliable, 2 best effort; durability 1 transient local,
// 2 volatile — or names as Jazzy writes them). As rosbag2 play does, a topic is played best
// effort only when every recorded publisher was, transient local only when every one was.
#include <map>
#include <string>

namespace harc::bag {

struct RecordedQos {
  bool reliable = true;          ///< the safe default: reaches any reader
  bool transient_local = false;  ///< late joiners get the last samples
  std::string problem;           ///< why the metadata was not understood ("" when it was)
};

/// Never throws: metadata that cannot be read gives the defaults and says why in `problem`.
RecordedQos recorded_qos(const std::map<std::string, std::string>& channel_metadata);

/// The "offered_qos_profiles" value `harc bag record` writes so that `ros2 bag play` recreates
/// the publisher: one profile in the numeric form Humble's rosbag2 writes into MCAP (not
/// checked against a real rosbag2 here), other policies at ROS 2's defaults.
std::string rosbag2_qos_profiles(const RecordedQos& qos);

}  // namespace harc::bag
