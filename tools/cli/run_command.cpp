// harc run NAME[:INSTANCE]... [options]: runs registered components in one process.
#include <harc/base/realtime.hpp>
#include <harc/base/yaml.hpp>
#include <harc/cli/command.hpp>
#include <harc/cli/stop_deadline.hpp>
#include <harc/runtime/container.hpp>
#include <harc/runtime/names.hpp>
#include <harc/runtime/signals.hpp>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>

namespace harc::cli {
namespace {

/// While the process joins DDS and constructs its components (maps, models: seconds under
/// load) no executor runs, so nothing has been published or commanded yet; a SIGINT then
/// ends the process at once instead of after the construction, so that every process stops
/// within 1 s of SIGINT. done() hands shutdown back to the normal, orderly path.
class StartupGuard {
 public:
  StartupGuard() : thread_([this] { watch(); }) {}
  ~StartupGuard() { done(); }
  StartupGuard(const StartupGuard&) = delete;
  StartupGuard& operator=(const StartupGuard&) = delete;
  void done() {
    {
      std::lock_guard<std::mutex> lock(mutex_);  // not while watch() decides to exit
      finished_ = true;
    }
    if (thread_.joinable()) thread_.join();
  }

 private:
  void watch() {
    while (!finished_) {
      if (!wait_for_shutdown(std::chrono::milliseconds(20))) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      if (finished_) return;
      std::fputs("harc run: stopped during start-up\n", stderr);
      std::_Exit(0);
    }
  }

  std::mutex mutex_;
  std::atomic<bool> finished_{false};
  std::thread thread_;
};

/// The orderly stop's share of the 1 s SIGINT standard (stop_deadline.hpp); the rest is
/// for the signal to arrive (through an agent) and the exit itself.
constexpr std::chrono::milliseconds kStopBudget{600};

constexpr const char* kUsage =
    "usage: harc run NAME[:INSTANCE]... [options]\n"
    "       harc run --list\n"
    "Runs the named components in one process (one DDS participant, one executor thread each).\n"
    "options:\n"
    "  --params FILE        parameter file (YAML: instance: {param: value}); repeatable\n"
    "  -p INST.PARAM:=VAL   parameter override; repeatable\n"
    "  --domain N           DDS domain id (default $HARC_DOMAIN_ID or 0)\n"
    "  --clock KIND         steady | system (default) | sim (follow /clock)\n"
    "  --profile FILE       Fast DDS XML profile file\n"
    "  --profile-name NAME  participant profile in that file\n"
    "  --process NAME       process name shown by `harc node list`\n"
    "  --duration S         stop after S seconds (default: until SIGINT/SIGTERM)\n"
    "  --log-level L        debug | info | warn | error\n"
    "  --keystore DIR       DDS-Security keystore (default $HARC_SECURITY_KEYSTORE)\n"
    "  --enclave /NAME      enclave in it (default $HARC_SECURITY_ENCLAVE); both or neither\n"
    "  --realtime N         every thread SCHED_FIFO at priority N, 1-99; 0 = normal\n"
    "                       (default $HARC_REALTIME_PRIORITY; needs CAP_SYS_NICE)\n"
    "  --list               print every registered component and its parameters\n";

struct RunArgs {
  std::vector<std::pair<std::string, std::string>> components;  // type, instance
  ParameterOverrides overrides;
  ContextOptions context;
  std::optional<double> duration;
  std::optional<int> realtime_priority;
  bool list = false;
};

RunArgs parse(const std::vector<std::string>& args) {
  RunArgs r;
  auto value = [&](size_t& i) -> const std::string& {
    if (i + 1 >= args.size()) throw ConfigError(args[i] + " needs a value");
    return args[++i];
  };
  std::vector<std::string> param_files;
  std::vector<std::string> assignments;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--params") param_files.push_back(value(i));
    else if (a == "-p") assignments.push_back(value(i));
    else if (a == "--domain") {
      const std::string& v = value(i);
      const auto id = yaml::parse_int(v);
      if (!id || *id < 0 || *id > 232) {
        throw UsageError("--domain: expected an integer in [0, 232], got '" + v + "'");
      }
      r.context.domain_id = static_cast<int>(*id);
    } else if (a == "--clock") r.context.clock = parse_clock_type(value(i));
    else if (a == "--profile") r.context.profile_file = value(i);
    else if (a == "--profile-name") r.context.participant_profile = value(i);
    else if (a == "--process") r.context.process_name = value(i);
    else if (a == "--log-level") Logger::set_threshold(parse_log_level(value(i)));
    else if (a == "--keystore") r.context.security.keystore = value(i);
    else if (a == "--enclave") r.context.security.enclave = value(i);
    else if (a == "--realtime") r.realtime_priority = parse_realtime_priority(value(i), a);
    else if (a == "--duration") {
      const std::string& v = value(i);
      const auto s = yaml::parse_double(v);  // finite only: "nan" would never stop
      if (!s || !(*s > 0) || *s > 1e9) {
        throw UsageError("--duration: expected seconds, a finite number in (0, 1e9], got '" + v +
                         "'");
      }
      r.duration = *s;
    } else if (a == "--list") r.list = true;
    else if (!a.empty() && a[0] == '-') throw ConfigError("unknown option '" + a + "'");
    else {
      const auto colon = a.find(':');
      const std::string type = a.substr(0, colon);
      const std::string instance = colon == std::string::npos ? type : a.substr(colon + 1);
      if (std::max(type.size(), instance.size()) > names::kMaxNameLength) {
        throw UsageError("component '" + a.substr(0, 64) + "...': a name longer than " +
                         std::to_string(names::kMaxNameLength) + " characters");
      }
      r.components.emplace_back(type, instance);
    }
  }
  // Files first, in order, then -p: a later source wins.
  for (const auto& f : param_files) {
    for (auto& [instance, params] : load_parameter_file(f)) {
      for (auto& [name, o] : params) r.overrides[instance][name] = o;
    }
  }
  for (const auto& a : assignments) add_parameter_override(a, r.overrides);
  // A parameter file may hold other processes' components, but a name that is neither run
  // here nor registered at all is a typo.
  for (const auto& [instance, params] : r.overrides) {
    bool here = false;
    for (const auto& [type, inst] : r.components) here = here || inst == instance;
    if (!here && !ComponentRegistry::instance().known(instance)) {
      throw ConfigError(params.begin()->second.source + ": unknown component '" + instance +
                        "' (not run in this process and not a registered component)");
    }
  }
  if (!r.realtime_priority) r.realtime_priority = realtime_priority_from_environment();
  if (!r.list && r.components.empty()) throw ConfigError("no component named");
  for (const auto& [type, inst] : r.components) r.context.component_names.push_back(inst);
  return r;
}

int run_main(const std::vector<std::string>& args) {
  for (const auto& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
  }
  RunArgs r;
  try {
    r = parse(args);
    // Before any thread exists (the participant's, the executors'): they inherit it.
    if (r.realtime_priority) set_process_realtime_priority(*r.realtime_priority);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "harc run: %s\n", e.what());
    return 2;
  }
  install_shutdown_handlers();
  try {
    StartupGuard startup;
    Context context(r.context);
    if (r.list) {
      startup.done();
      std::cout << describe_registered_components(context);
      return 0;
    }
    Container container(context, r.overrides);
    for (const auto& [type, instance] : r.components) container.add(type, instance);
    startup.done();
    container.start();
    const auto start = std::chrono::steady_clock::now();
    while (!shutdown_requested()) {
      if (r.duration &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >=
              *r.duration) {
        break;
      }
      wait_for_shutdown(100ms);
    }
    if (shutdown_requested()) arm_stop_deadline(kStopBudget, "harc run");
    container.stop();
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "harc run: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace
}  // namespace harc::cli

HARC_REGISTER_COMMAND("run", "run components in one process", harc::cli::run_main)
