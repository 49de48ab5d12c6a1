// harc service list [-t] | type NAME | call NAME TYPE ['YAML']: services from a terminal, with
// ROS 2's names and output shapes (`ros2 service ...`). `call` encodes the YAML request with
// the request type's description, sends it through a runtime service client built from the
// generated types (introspection/service_call.hpp, as foxglove_bridge's callService) and
// prints the reply as YAML.
#include <harc/cli/command.hpp>
#include <harc/introspection/cdr_codec.hpp>
#include <harc/introspection/cli_support.hpp>
#include <harc/introspection/service_call.hpp>
#include <harc/introspection/session.hpp>
#include <harc/introspection/value.hpp>
#include <harc/msg/type_registry.hpp>
#include <harc/runtime/container.hpp>
#include <harc/runtime/names.hpp>

#include <iostream>

namespace harc::cli {
namespace {

using namespace harc::introspection;

constexpr const char* kUsage =
    "usage: harc service list [-t]                 services (-t: with their types)\n"
    "       harc service type NAME                 a service's type\n"
    "       harc service call NAME TYPE ['YAML']   call it (YAML: the request, default {})\n"
    "common options: --domain N, --wait S (discovery time, default 2 s), --timeout S (call, "
    "default 5 s)\n"
    "NAME is a ROS-style name (/can_bridge/enable); TYPE is pkg/srv/Name.\n";

SessionOptions session_options(const Args& a, const std::string& what) {
  SessionOptions o;
  o.domain_id = a.domain();
  o.tool_name = "harc service " + what;
  return o;
}

std::string service_name(const std::string& given) {
  // The runtime's validator, through the topic form ("rt" + name).
  return display_topic(to_dds_topic(given));
}

std::vector<ServiceSummary> discover(const Args& a, const std::string& what,
                                     const std::string& wanted = "") {
  Session s(session_options(a, what));
  s.settle(wait_option(a), [&](const Graph& g) {
    if (wanted.empty()) return false;
    for (const auto& sv : g.services())
      if (sv.name == wanted && sv.servers > 0) return true;
    return false;
  });
  return s.graph().services();
}

std::string types_of(const ServiceSummary& s) {
  std::string out;
  for (const auto& t : s.request_types) {
    const auto type = service_type_of_request(t);
    out += (out.empty() ? "" : ", ") + (type.empty() ? t : type);
  }
  return out;
}

int list(const Args& a) {
  for (const auto& s : discover(a, "list")) {
    std::cout << s.name;
    if (a.flag("-t")) std::cout << " [" << types_of(s) << "]";
    std::cout << "\n";
  }
  return 0;
}

int unknown_service(const std::string& name, const std::vector<ServiceSummary>& all) {
  std::vector<std::string> names;
  for (const auto& s : all) names.push_back(s.name);
  std::cerr << "unknown service " << name << " (no server or client discovered)";
  const auto near = closest_names(name, names);
  if (!near.empty()) {
    std::cerr << "; did you mean:";
    for (const auto& n : near) std::cerr << "\n  " << n;
  }
  std::cerr << "\n";
  return 1;
}

int type(const Args& a) {
  if (a.positionals().size() != 2) throw UsageError("service type needs exactly one NAME");
  const auto name = service_name(a.positionals()[1]);
  const auto all = discover(a, "type", name);
  for (const auto& s : all) {
    if (s.name != name) continue;
    for (const auto& t : s.request_types) {
      const auto ros = service_type_of_request(t);
      std::cout << (ros.empty() ? t : ros) << "\n";
    }
    return 0;
  }
  return unknown_service(name, all);
}

/// A component with the runtime's generic service client, for this one call.
class ServiceCaller final : public Component {
 public:
  explicit ServiceCaller(ComponentContext& ctx) : Component(ctx) {}
  using Component::create_generic_client;
};

int call(const Args& a) {
  const auto& p = a.positionals();
  if (p.size() < 3 || p.size() > 4) throw UsageError("service call needs NAME TYPE ['YAML']");
  const auto name = service_name(p[1]);
  const auto wires = service_wire_types(p[2]);
  if (wires.request.empty())
    throw UsageError("'" + p[2] + "' is not a service type (pkg/srv/Name)");
  std::string why;
  const auto request_desc = resolve_type(wires.request, &why);
  const auto response_desc = request_desc ? resolve_type(wires.response, &why) : nullptr;
  if (!request_desc || !response_desc) {
    std::cerr << "harc service call: unknown service type " << p[2] << " (" << why << ")\n";
    return 1;
  }
  std::vector<uint8_t> request;
  try {
    request = encode_cdr_yaml(*request_desc, p.size() == 4 ? p[3] : "{}", "<command line>");
  } catch (const CodecError& e) {
    throw UsageError(e.what());
  }
  const auto timeout = from_seconds(a.number("--timeout", 5.0, 0.1, 600.0));
  msg::TypeRegistry::instance().register_all_type_objects();
  ContextOptions co;
  co.domain_id = a.domain();
  co.process_name = "harc service call";
  Context context(co);
  Container container(context);
  auto& caller = container.add_as<ServiceCaller>("harc_service_caller");
  container.start();
  CdrServiceCall codec(wires.request, wires.response);
  auto client =
      caller.create_generic_client(name, codec.make_request_type(), codec.make_response_type());
  std::cout << "requester: making request: " << names::type_to_ros(wires.request) << "("
            << to_json(decode_cdr(*request_desc, request.data(), request.size())) << ")\n\n";
  const auto reply = codec.call(*client, request, timeout, &why);
  if (!reply) {
    std::cerr << "harc service call: " << name << ": " << why
              << " (is a server running on this domain?)\n";
    return 1;
  }
  std::cout << "response:\n"
            << to_yaml(decode_cdr(*response_desc, reply->data(), reply->size())) << "\n";
  return 0;
}

int service_main(const std::vector<std::string>& argv) {
  return run_subcommand("service", argv, {"-t", "-h", "--help"},
                        {"--domain", "--wait", "--timeout"}, kUsage,
                        {{"list", list}, {"type", type}, {"call", call}});
}

}  // namespace
}  // namespace harc::cli

HARC_REGISTER_COMMAND("service", "list, inspect and call services", harc::cli::service_main)
