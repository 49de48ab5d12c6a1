// harc interface list | show TYPE: the message and service types harc knows (the types of
// idl/, msg::TypeRegistry), with ROS 2's names and output shapes (`ros2 interface ...`).
// `show` prints the schema text that bags and foxglove_bridge carry for the type (a service:
// its request, "---", its response).
#include <harc/cli/command.hpp>
#include <harc/introspection/cli_args.hpp>
#include <harc/introspection/graph.hpp>
#include <harc/introspection/service_call.hpp>
#include <harc/msg/type_registry.hpp>
#include <harc/runtime/names.hpp>

#include <iostream>
#include <set>

namespace harc::cli {
namespace {

using namespace harc::introspection;

constexpr const char* kUsage =
    "usage: harc interface list          every message and service type\n"
    "       harc interface show TYPE     its definition (TYPE: pkg/msg/Name or pkg/srv/Name)\n";

int list(const Args&) {
  std::set<std::string> messages, services;
  for (const auto& [wire, entry] : msg::TypeRegistry::instance().entries()) {
    if (const auto srv = service_type_of_request(wire); !srv.empty()) {
      services.insert(srv);
    } else if (wire.find("::srv::") == std::string::npos) {
      messages.insert(names::type_to_ros(wire));
    }
  }
  std::cout << "Messages:\n";
  for (const auto& m : messages) std::cout << "    " << m << "\n";
  std::cout << "Services:\n";
  for (const auto& s : services) std::cout << "    " << s << "\n";
  return 0;
}

int show(const Args& a) {
  if (a.positionals().size() != 2) throw UsageError("interface show needs exactly one TYPE");
  const std::string& type = a.positionals()[1];
  const auto& registry = msg::TypeRegistry::instance();
  const auto service = service_wire_types(type);
  if (!service.request.empty() && registry.find(service.request)) {
    std::cout << registry.ros2idl_schema(service.request) << "\n---\n"
              << registry.ros2idl_schema(service.response) << "\n";
    return 0;
  }
  const std::string wire = type.find("::") == std::string::npos ? names::type_from_ros(type) : type;
  if (!registry.find(wire)) {
    std::vector<std::string> known;
    for (const auto& [w, e] : registry.entries()) known.push_back(names::type_to_ros(w));
    std::cerr << "harc interface show: unknown type " << type;
    const auto near = closest_names(type, known);
    if (!near.empty()) {
      std::cerr << "; did you mean:";
      for (const auto& n : near) std::cerr << "\n  " << n;
    }
    std::cerr << "\n";
    return 1;
  }
  std::cout << registry.ros2idl_schema(wire) << "\n";
  return 0;
}

int interface_main(const std::vector<std::string>& argv) {
  return run_subcommand("interface", argv, {"-h", "--help"}, {}, kUsage,
                        {{"list", list}, {"show", show}});
}

}  // namespace
}  // namespace harc::cli

HARC_REGISTER_COMMAND("interface", "list and show message and service types",
                      harc::cli::interface_main)
