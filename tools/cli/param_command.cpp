// harc param list|get|set|dump|load NODE [NAME] [VALUE] [FILE]: a component's parameters
// through its ~/list_parameters, ~/get_parameters and ~/set_parameters services; the
// component validates a new value and a rejection says why. `dump` prints a parameter file
// (`NODE: {ros__parameters: {...}}`, what `harc run --params` reads), `load` sets a file's
// values for NODE one by one, skipping those it already has.
#include <harc/cli/command.hpp>
#include <harc/introspection/cli_args.hpp>
#include <harc/msg/system.hpp>
#include <harc/msg/type_registry.hpp>
#include <harc/runtime/container.hpp>
#include <harc/runtime/testing.hpp>

#include <iostream>
#include <map>

namespace harc::cli {
namespace {

using harc::introspection::Args;

constexpr const char* kUsage =
    "usage: harc param list NODE\n"
    "       harc param get NODE NAME\n"
    "       harc param set NODE NAME VALUE      (VALUE is YAML: 2.5, true, [1, 2], text)\n"
    "       harc param dump NODE                a parameter file of NODE's values\n"
    "       harc param load NODE FILE           set the values FILE gives NODE\n"
    "options: --domain N, --timeout S (default 3 s)\n";

std::string type_name(uint8_t t) { return to_string(static_cast<ParameterType>(t)); }

int param_main(const std::vector<std::string>& argv) {
  try {
    Args a(argv, {"-h", "--help"}, {"--domain", "--timeout"});
    const auto& p = a.positionals();
    if (a.flag("-h") || a.flag("--help") || p.empty()) {
      std::cout << kUsage;
      return p.empty() && !a.flag("-h") && !a.flag("--help") ? 2 : 0;
    }
    const std::string& sub = p[0];
    const std::size_t want = sub == "list" || sub == "dump"  ? 2
                             : sub == "get" || sub == "load" ? 3
                             : sub == "set"                  ? 4
                                                             : 0;
    if (!want) throw UsageError("unknown subcommand '" + sub + "' (list, get, set, dump, load)");
    if (p.size() != want) throw UsageError("param " + sub + ": wrong number of arguments");
    std::string node = p[1];
    if (!node.empty() && node[0] == '/') node = node.substr(1);
    const auto timeout = from_seconds(a.number("--timeout", 3.0, 0.1, 600.0));
    // Fast DDS 2.9 builds DynamicTypes from discovered TypeObjects on its own threads and
    // crashes when that races with local TypeObject registration: bind them all first.
    msg::TypeRegistry::instance().register_all_type_objects();
    ContextOptions co;
    co.domain_id = a.domain();
    co.process_name = "harc param";
    Context context(co);
    Container container(context);
    auto& probe = container.add_as<testing::Probe>("harc_param_client");
    container.start();
    const auto no_server = [&]() {
      std::cerr << "harc param: no component /" << node << " answers on /" << node << "/" << sub
                << "_parameters (is it running on this domain?)\n";
      return 1;
    };
    // The server's reply writer may match our reply reader a moment after our request
    // writer matched its request reader, so a first request can go unanswered: retry.
    const auto call = [&](const auto& client, const auto& request) {
      decltype(client.call(request, timeout)) reply;
      for (int attempt = 0; attempt < 3 && !reply; ++attempt)
        reply = client.call(request, timeout / 3);
      return reply;
    };
    // The file first: a bad file is a usage error before anything is asked of the node.
    ParameterOverrides file;
    if (sub == "load") {
      file = load_parameter_file(p[2]);
      if (!file.count(node)) {
        std::cerr << "harc param load: " << p[2] << " has no parameters for " << node << "\n";
        return 1;
      }
    }
    if (sub == "dump" || sub == "load") {
      auto client =
          probe.create_client<harc_msgs::srv::ListParameters>("/" + node + "/list_parameters");
      if (!client.wait_for_service(timeout)) return no_server();
      auto r = call(client, harc_msgs::srv::ListParameters::Request{});
      if (!r) return no_server();
      if (sub == "dump") {
        std::cout << node << ":\n  ros__parameters:\n";
        for (const auto& d : r->parameters())
          std::cout << "    " << d.name() << ": " << d.value() << "\n";
        return 0;
      }
      std::map<std::string, ParameterValue> current;
      std::map<std::string, ParameterType> types;
      for (const auto& d : r->parameters()) {
        const auto t = static_cast<ParameterType>(d.type());
        types[d.name()] = t;
        current.emplace(d.name(), parse_parameter(d.value(), t, {}, "/" + node));
      }
      auto setter =
          probe.create_client<harc_msgs::srv::SetParameters>("/" + node + "/set_parameters");
      if (!setter.wait_for_service(timeout)) return no_server();
      int failed = 0;
      for (const auto& [name, value] : file.at(node)) {
        const auto type = types.find(name);
        if (type == types.end()) {
          std::cout << "Set parameter " << name << " failed: /" << node
                    << " has no such parameter (" << value.source << ")\n";
          ++failed;
          continue;
        }
        try {
          if (parse_parameter(value.yaml, type->second, {}, value.source) == current.at(name)) {
            std::cout << "Set parameter " << name << " unchanged\n";
            continue;
          }
        } catch (const ConfigError&) {
          // not of the parameter's type: the component says why below
        }
        harc_msgs::srv::SetParameters::Request req;
        harc_msgs::msg::ParameterAssignment as;
        as.name(name);
        as.value(value.yaml);
        req.assignments().push_back(as);
        auto s = call(setter, req);
        if (!s) return no_server();
        if (s->success()) {
          std::cout << "Set parameter " << name << " successful\n";
        } else {
          std::cout << "Set parameter " << name << " failed: " << s->message() << "\n";
          ++failed;
        }
      }
      return failed ? 1 : 0;
    }
    if (sub == "list") {
      auto client =
          probe.create_client<harc_msgs::srv::ListParameters>("/" + node + "/list_parameters");
      if (!client.wait_for_service(timeout)) return no_server();
      auto r = call(client, harc_msgs::srv::ListParameters::Request{});
      if (!r) return no_server();
      for (const auto& d : r->parameters()) {
        std::cout << d.name() << " (" << type_name(d.type()) << ") = " << d.value();
        if (d.has_range())
          std::cout << "  range [" << d.min_value() << ", " << d.max_value() << "]";
        if (d.read_only()) std::cout << "  read-only";
        std::cout << "\n    " << d.description() << "\n";
      }
      return 0;
    }
    if (sub == "get") {
      auto client =
          probe.create_client<harc_msgs::srv::GetParameters>("/" + node + "/get_parameters");
      if (!client.wait_for_service(timeout)) return no_server();
      harc_msgs::srv::GetParameters::Request req;
      req.names().push_back(p[2]);
      auto r = call(client, req);
      if (!r) return no_server();
      if (!r->success()) {
        std::cerr << "harc param get: " << r->message() << "\n";
        return 1;
      }
      for (const auto& d : r->parameters()) std::cout << d.value() << "\n";
      return 0;
    }
    auto client =
        probe.create_client<harc_msgs::srv::SetParameters>("/" + node + "/set_parameters");
    if (!client.wait_for_service(timeout)) return no_server();
    harc_msgs::srv::SetParameters::Request req;
    harc_msgs::msg::ParameterAssignment as;
    as.name(p[2]);
    as.value(p[3]);
    req.assignments().push_back(as);
    auto r = call(client, req);
    if (!r) return no_server();
    if (!r->success()) {
      std::cerr << "harc param set: rejected by /" << node << ": " << r->message() << "\n";
      return 1;
    }
    std::cout << "set " << p[2] << " = " << p[3] << " on /" << node << "\n";
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "harc param: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const ConfigError& e) {  // a parameter file that does not load
    std::cerr << "harc param: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace
}  // namespace harc::cli

HARC_REGISTER_COMMAND("param", "list, get and set parameters of running components",
                      harc::cli::param_main)
