#pragma once
// What every introspection subcommand does the same way: name mapping between the user's
// ROS-style names and DDS names, the "unknown topic" answer with suggestions, type
// resolution with a reason when it fails, and the discovery wait option.
#include <chrono>
#include <ostream>
#include <string>

#include "harc/introspection/cli_args.hpp"
#include "harc/introspection/graph.hpp"
#include "harc/introspection/type_desc.hpp"

namespace harc::introspection {

/// "/walker/odom" or "walker/odom" -> "rt/walker/odom"; an explicit DDS name ("rt/..",
/// "rq/..", "rr/..") is kept. @throws UsageError for a name names::resolve() refuses
/// (empty, "/a b", "//", longer than names::kMaxNameLength, ...).
std::string to_dds_topic(const std::string& user_topic);
/// "rt/walker/odom" -> "/walker/odom"; other DDS names unchanged.
std::string display_topic(const std::string& dds_topic);
/// "std_msgs::msg::dds_::String_" -> "std_msgs/msg/String"; foreign names unchanged.
std::string display_type(const std::string& wire_type);

/// --wait S (discovery settle time), default 2 s.
std::chrono::milliseconds wait_option(const Args& args, double default_s = 2.0);

/// Prints "unknown topic X" and the closest known topics to `err`. @return 1.
int unknown_topic(std::ostream& err, const Graph& graph, const std::string& dds_topic);

/// The type name writers on `dds_topic` publish ("" if none discovered); when they differ,
/// the first, and `conflict` set.
std::string writer_type(const Graph& graph, const std::string& dds_topic, bool* conflict = nullptr);

class Session;

/// Resolves a wire type name to a codec description: from the TypeObjects this binary links
/// first, else (with a session) over TypeLookup from the writers' TypeInformation. On
/// failure returns nullptr and sets `why` to a sentence for the user.
TypeDescPtr resolve_type(const std::string& wire_type, std::string* why,
                         Session* session = nullptr);

/// Prints the endpoints of a topic (used by `topic info` and when a type is unknown).
void print_endpoints(std::ostream& out, const Graph& graph, const std::string& dds_topic);

}  // namespace harc::introspection
