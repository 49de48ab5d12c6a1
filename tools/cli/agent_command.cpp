// harc agent [--host NAME] [--runtime-dir DIR] [--domain N]: runs on each machine of a
// deployment, announces itself over DDS and starts the host's processes when `harc launch`
// asks (tools/launch/agent.hpp is the core; this file only carries its messages). With
// security on ($HARC_SECURITY_KEYSTORE/_ENCLAVE) only authenticated, permitted
// participants can reach its request topic.
#include <harc/cli/agent_topics.hpp>
#include <harc/cli/command.hpp>
#include <harc/introspection/cli_args.hpp>
#include <harc/launch/agent.hpp>
#include <harc/launch/runtime_dir.hpp>
#include <harc/msg/common.hpp>
#include <harc/runtime/container.hpp>
#include <harc/runtime/signals.hpp>
#include <harc/security/enclave.hpp>

#include <unistd.h>

#include <filesystem>
#include <iostream>

namespace harc::cli {
namespace {

using namespace harc::launch;

constexpr const char* kUsage =
    "usage: harc agent [--host NAME] [--runtime-dir DIR] [--domain N]\n"
    "Serves `harc launch FILE` for host NAME of a deployment (default $HARC_HOST, else the\n"
    "machine's host name): starts, supervises and stops that host's processes, sends their\n"
    "output back. Refuses a deployment naming a component or program this host lacks.\n"
    "Stops its processes and exits on SIGINT/SIGTERM.\n";

class AgentNode final : public Component {
 public:
  AgentNode(ComponentContext& ctx, AgentOptions options) : Component(ctx) {
    announce_ =
        create_publisher<std_msgs::msg::String>(agent_topics::kAnnounce, agent_topics::announce());
    events_ = create_publisher<std_msgs::msg::String>(agent_topics::kEvent, agent_topics::event());
    options.send = [this](const AgentEvent& e) { publish(events_, encode(e)); };
    options.on_change = [this] { announce(); };
    host_ = options.host;
    agent_ = std::make_unique<Agent>(std::move(options));
    create_subscription<std_msgs::msg::String>(agent_topics::kRequest, agent_topics::request(),
                                               [this](const std_msgs::msg::String& m) {
                                                 const auto r = decode_request(m.data());
                                                 if (!r) {
                                                   count("agent.bad_request");
                                                   return;
                                                 }
                                                 agent_->handle(*r);
                                               });
    announce();
    // The heartbeat (agent_protocol.hpp): a launcher notices this agent's death by its silence.
    create_wall_timer(std::chrono::milliseconds(kAgentHeartbeatPeriodMs), [this] { announce(); });
  }
  ~AgentNode() override { stop(); }
  /// Stops the running launch (its processes first, while the topics still exist).
  void stop() {
    if (agent_) agent_->stop();
  }

 private:
  static void publish(const Publisher<std_msgs::msg::String>& p, const std::string& text) {
    std_msgs::msg::String m;
    m.data(text);
    p.publish(m);
  }
  void announce() {
    publish(announce_, encode(AgentAnnouncement{host_, static_cast<int>(getpid()),
                                                agent_ ? agent_->current_launch() : ""}));
  }

  std::string host_;
  Publisher<std_msgs::msg::String> announce_;
  Publisher<std_msgs::msg::String> events_;
  std::unique_ptr<Agent> agent_;
};

std::string self_exe() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? "harc" : p.string();
}

int agent_main(const std::vector<std::string>& argv) {
  try {
    introspection::Args a(argv, {"-h", "--help"}, {"--host", "--runtime-dir", "--domain"});
    if (a.flag("-h") || a.flag("--help")) {
      std::cout << kUsage;
      return 0;
    }
    if (!a.positionals().empty()) throw UsageError("unexpected argument " + a.positionals()[0]);
    AgentOptions o;
    o.host = a.value("--host").value_or(host_name());
    o.harc_exe = self_exe();
    o.runtime_dir = a.value("--runtime-dir").value_or(default_runtime_dir() + "-agent");
    o.component_known = [](const std::string& type) {
      return ComponentRegistry::instance().known(type);
    };
    o.check_child = [](const ChildSpec& c) -> std::string {
      const auto ks = c.env.find("HARC_SECURITY_KEYSTORE");
      if (ks == c.env.end()) return "";
      try {
        security::check_enclave(
            security::enclave_files(ks->second, c.env.at("HARC_SECURITY_ENCLAVE")),
            std::chrono::system_clock::now());
      } catch (const ConfigError& e) {
        return e.what();
      }
      return "";
    };
    install_shutdown_handlers();
    ContextOptions co;
    co.domain_id = a.domain();
    co.process_name = "harc_agent_" + o.host;
    Context context(co);
    Container container(context);
    auto& node = container.add_as<AgentNode>("harc_agent", o);
    container.start();
    std::cerr << "[agent] host " << o.host << " on domain " << context.domain_id()
              << ", waiting for `harc launch`\n";
    while (!shutdown_requested()) wait_for_shutdown(200ms);
    node.stop();
    container.stop();
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "harc agent: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const ConfigError& e) {
    std::cerr << "harc agent: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace
}  // namespace harc::cli

HARC_REGISTER_COMMAND("agent", "serve `harc launch` on this host", harc::cli::agent_main)
