#include "harc/introspection/cli_support.hpp"

#include <harc/runtime/names.hpp>

#include <set>

#include "harc/introspection/cdr_codec.hpp"
#include "harc/introspection/dds_types.hpp"
#include "harc/introspection/session.hpp"

namespace harc::introspection {

std::string to_dds_topic(const std::string& t) {
  const bool dds = t.rfind("rt/", 0) == 0 || t.rfind("rq/", 0) == 0 || t.rfind("rr/", 0) == 0;
  // The runtime's own validator: a tool must not reach names `harc run` would refuse.
  std::string name;
  try {
    name = names::resolve(dds ? t.substr(2) : t, "");
  } catch (const InvalidArgument& e) {
    throw UsageError(std::string("topic: ") + e.what());
  }
  return dds ? t : names::topic_to_dds(name);
}

std::string display_topic(const std::string& dds_topic) {
  return names::topic_from_dds(dds_topic).value_or(dds_topic);
}

std::string display_type(const std::string& wire_type) { return names::type_to_ros(wire_type); }

std::chrono::milliseconds wait_option(const Args& args, double default_s) {
  return std::chrono::milliseconds(
      static_cast<long long>(args.number("--wait", default_s, 0.0, 3600.0) * 1000.0));
}

int unknown_topic(std::ostream& err, const Graph& graph, const std::string& dds_topic) {
  std::vector<std::string> names;
  for (const auto& t : graph.topics(true)) names.push_back(display_topic(t.topic));
  err << "unknown topic " << display_topic(dds_topic) << " (no publisher or subscriber discovered";
  const auto near = closest_names(display_topic(dds_topic), names);
  if (near.empty()) {
    err << ")\n";
  } else {
    err << "); did you mean:\n";
    for (const auto& n : near) err << "  " << n << "\n";
  }
  return 1;
}

std::string writer_type(const Graph& graph, const std::string& dds_topic, bool* conflict) {
  std::set<std::string> types;
  std::string first;
  for (const auto& e : graph.endpoints(dds_topic)) {
    if (!e.is_writer) continue;
    if (first.empty()) first = e.type_name;
    types.insert(e.type_name);
  }
  if (first.empty()) {
    // No writer yet: a reader still tells the type.
    for (const auto& e : graph.endpoints(dds_topic)) {
      if (first.empty()) first = e.type_name;
    }
  }
  if (conflict) *conflict = types.size() > 1;
  return first;
}

TypeDescPtr resolve_type(const std::string& wire_type, std::string* why, Session* session) {
  auto dyn = linked_dynamic_type(wire_type);
  if (!dyn && session) {
    std::string lookup_why;
    dyn = session->resolve_remote_type(wire_type, std::chrono::seconds(3), &lookup_why);
    if (!dyn) {
      if (why)
        *why = "type information for " + display_type(wire_type) +
               " is not available: not one of harc's IDL types, and " + lookup_why;
      return nullptr;
    }
  }
  if (!dyn) {
    if (why)
      *why = "type information for " + display_type(wire_type) +
             " is not available: not one of harc's IDL types";
    return nullptr;
  }
  try {
    return describe(dyn);
  } catch (const CodecError& e) {
    if (why) *why = e.what();
    return nullptr;
  }
}

void print_endpoints(std::ostream& out, const Graph& graph, const std::string& dds_topic) {
  const auto eps = graph.endpoints(dds_topic);
  int pubs = 0, subs = 0;
  for (const auto& e : eps) (e.is_writer ? pubs : subs)++;
  out << "Publisher count: " << pubs << "\nSubscription count: " << subs << "\n";
  for (const auto& e : eps) {
    const auto* p = graph.participant(e.participant_guid);
    out << "\n"
        << (e.is_writer ? "Publisher" : "Subscription") << ":\n"
        << "  type: " << display_type(e.type_name)
        << (graph.type_known(e) ? "" : " (no type information)") << "\n"
        << "  process: " << (p && !p->process.empty() ? p->process : (p ? p->name : "?"));
    if (p && p->pid) out << " (pid " << p->pid << ")";
    out << "\n  host: " << graph.host_of(e) << "\n";
    if (p && !p->components.empty()) {
      out << "  components:";
      for (const auto& c : p->components) out << " " << c;
      out << "\n";
    }
    out << "  guid: " << e.guid << "\n  qos: " << e.qos.describe() << "\n";
  }
}

}  // namespace harc::introspection
