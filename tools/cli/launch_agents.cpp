#include <harc/base/file.hpp>
#include <harc/cli/agent_topics.hpp>
#include <harc/cli/launch_agents.hpp>
#include <harc/cli/stop_deadline.hpp>
#include <harc/launch/agent_protocol.hpp>
#include <harc/launch/systemd_unit.hpp>
#include <harc/msg/common.hpp>
#include <harc/runtime/container.hpp>
#include <harc/runtime/signals.hpp>

#include <unistd.h>

#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace harc::cli {
namespace {

using namespace harc::launch;
using Clock = std::chrono::steady_clock;

/// After a stop was sent, how long the launcher waits for every host's `ended`: it must
/// itself exit within 1 s of SIGINT, its DDS teardown included.
constexpr double kStopBoundS = 0.8;

/// The launcher's endpoints: announcements and events in, requests out.
class LauncherNode final : public Component {
 public:
  explicit LauncherNode(ComponentContext& ctx) : Component(ctx) {
    requests_ =
        create_publisher<std_msgs::msg::String>(agent_topics::kRequest, agent_topics::request());
    create_subscription<std_msgs::msg::String>(agent_topics::kAnnounce,
                                               agent_topics::announce_reader(),
                                               [this](const std_msgs::msg::String& m) {
                                                 if (auto a = decode_announcement(m.data())) {
                                                   std::lock_guard<std::mutex> lock(mutex_);
                                                   heard_[a->host] = Clock::now();
                                                   agents_[a->host] = *a;
                                                   cv_.notify_all();
                                                 }
                                               });
    create_subscription<std_msgs::msg::String>(agent_topics::kEvent, agent_topics::event(),
                                               [this](const std_msgs::msg::String& m) {
                                                 if (auto e = decode_event(m.data())) {
                                                   std::lock_guard<std::mutex> lock(mutex_);
                                                   events_.push_back(std::move(*e));
                                                   cv_.notify_all();
                                                 }
                                               });
  }

  void send(const AgentRequest& r) {
    std_msgs::msg::String m;
    m.data(encode(r));
    requests_.publish(m);
  }
  /// Waits until every host in `hosts` has announced itself and the request writer is
  /// matched with that many readers; returns the hosts still missing.
  std::set<std::string> wait_for_agents(const std::set<std::string>& hosts, double wait_s) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(wait_s);
    std::unique_lock<std::mutex> lock(mutex_);
    std::set<std::string> missing;
    while (true) {
      missing.clear();
      for (const auto& h : hosts)
        if (!agents_.count(h)) missing.insert(h);
      if ((missing.empty() && requests_.matched_count() >= static_cast<int>(hosts.size())) ||
          Clock::now() >= deadline) {
        return missing;
      }
      cv_.wait_for(lock, std::chrono::milliseconds(50));
    }
  }
  std::map<std::string, AgentAnnouncement> agents() {
    std::lock_guard<std::mutex> lock(mutex_);
    return agents_;
  }
  /// The first of `hosts` whose agent has not announced itself for `limit_s`, with how long
  /// it has been silent; nullopt when all were heard within it.
  std::optional<std::pair<std::string, double>> silent(const std::set<std::string>& hosts,
                                                       double limit_s) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = Clock::now();
    for (const auto& h : hosts) {
      const auto it = heard_.find(h);
      if (it == heard_.end()) continue;  // never heard: wait_for_agents() reports it
      const double quiet = std::chrono::duration<double>(now - it->second).count();
      if (quiet > limit_s) return std::make_pair(h, quiet);
    }
    return std::nullopt;
  }
  /// Events received so far (waiting up to `timeout` for the first).
  std::deque<AgentEvent> take(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, timeout, [this] { return !events_.empty(); });
    std::deque<AgentEvent> out;
    out.swap(events_);
    return out;
  }

 private:
  Publisher<std_msgs::msg::String> requests_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, AgentAnnouncement> agents_;
  std::map<std::string, Clock::time_point> heard_;  ///< host -> its agent's last announcement
  std::deque<AgentEvent> events_;
};

/// "[can] text" from host bbb -> "[can@bbb] text".
std::string prefixed(const AgentEvent& e) {
  if (e.text.size() > 1 && e.text[0] == '[') {
    const auto close = e.text.find("] ");
    if (close != std::string::npos)
      return "[" + e.text.substr(1, close - 1) + "@" + e.host + e.text.substr(close);
  }
  return "[" + e.host + "] " + e.text;
}

std::string deployment_name(const Deployment& d) {
  return d.name.empty() ? std::filesystem::path(d.file).stem().string() : d.name;
}

}  // namespace

int launch_through_agents(const Deployment& d, const std::string& path,
                          const AgentLaunchOptions& o) {
  std::set<std::string> hosts;
  for (const auto& p : d.processes) hosts.insert(p.host);
  const std::string name = deployment_name(d);
  install_shutdown_handlers();
  ContextOptions co;
  co.domain_id = d.domain_id;
  co.process_name = "harc_launch";
  // A secured deployment: the launcher joins in the launchers' enclave unless the
  // environment names one (HARC_SECURITY_*).
  if (!d.keystore.empty() && std::getenv("HARC_SECURITY_ENCLAVE") == nullptr)
    co.security = {d.keystore, kLauncherEnclave};
  Context context(co);
  Container container(context);
  auto& node = container.add_as<LauncherNode>("harc_launch");
  container.start();
  const auto t0 = Clock::now();
  const auto missing = node.wait_for_agents(hosts, o.wait_s);
  if (!missing.empty()) {
    std::cerr << "harc launch: " << d.file << ": no agent for host '" << *missing.begin()
              << "' (is `harc agent --host " << *missing.begin() << "` running there, on domain "
              << d.domain_id << "?)\n";
    return 2;
  }
  if (o.mode == AgentLaunchMode::kStatus || o.mode == AgentLaunchMode::kStop) {
    const auto agents = node.agents();
    std::set<std::string> busy;
    for (const auto& h : hosts) {
      const auto& a = agents.at(h);
      std::cout << h << ": agent pid " << a.pid << ", "
                << (a.launch_id.empty() ? "idle" : "running " + a.launch_id) << "\n";
      if (addresses(name, a.launch_id)) busy.insert(h);
      node.send({h, o.mode == AgentLaunchMode::kStop ? AgentVerb::kStop : AgentVerb::kStatus, name,
                 "", ""});
    }
    const auto deadline =
        Clock::now() + std::chrono::duration<double>(o.mode == AgentLaunchMode::kStop ? 15.0 : 1.0);
    while (Clock::now() < deadline && !(o.mode == AgentLaunchMode::kStop && busy.empty())) {
      for (const auto& e : node.take(std::chrono::milliseconds(100))) {
        if (!addresses(name, e.launch_id)) continue;
        if (e.kind == AgentEventKind::kState) std::cout << "  " << e.host << ": " << e.text << "\n";
        if (e.kind == AgentEventKind::kEnded) {
          busy.erase(e.host);
          std::cout << e.host << ": stopped\n";
        }
      }
    }
    container.stop();
    return o.mode == AgentLaunchMode::kStop && !busy.empty() ? 1 : 0;
  }

  std::string text;
  try {
    text = read_file(path, 16u << 20);
  } catch (const harc::Error& e) {
    std::cerr << "harc launch: " << e.what() << "\n";
    return 2;
  }
  const std::string id = make_launch_id(
      name, host_name(), static_cast<int>(getpid()),
      std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
          .count());
  const std::string abs_path = std::filesystem::absolute(path).lexically_normal().string();
  for (const auto& h : hosts) node.send({h, AgentVerb::kStart, id, abs_path, text});

  std::set<std::string> accepted, answered, ended, lost;
  std::string refusal;
  int rc = 0;
  bool stopping = false;
  bool all_accepted_reported = false;
  Clock::time_point stop_sent{}, stop_deadline{};
  auto stop_all = [&] {
    if (stopping) return;
    stopping = true;
    stop_sent = Clock::now();
    stop_deadline = stop_sent + std::chrono::milliseconds(static_cast<int>(kStopBoundS * 1000));
    for (const auto& h : accepted)
      if (!lost.count(h)) node.send({h, AgentVerb::kStop, id, "", ""});
  };
  const auto answer_deadline = Clock::now() + std::chrono::duration<double>(o.wait_s);
  while (true) {
    // Short, so that a Ctrl-C (a flag; the handler cannot wake the wait) is acted on at once.
    for (const auto& e : node.take(std::chrono::milliseconds(20))) {
      if (e.launch_id != id) continue;
      switch (e.kind) {
        case AgentEventKind::kAccepted:
          accepted.insert(e.host);
          answered.insert(e.host);
          std::cerr << "[launch] " << e.host << ": " << e.text << " starting\n";
          break;
        case AgentEventKind::kRefused:
          answered.insert(e.host);
          if (refusal.empty()) refusal = "host '" + e.host + "' refused: " + e.text;
          break;
        case AgentEventKind::kLine: std::cout << prefixed(e) << "\n"; break;
        case AgentEventKind::kState:
          std::cerr << "[launch] " << e.host << ": " << e.text << "\n";
          break;
        case AgentEventKind::kEnded:
          ended.insert(e.host);
          if (e.text != "0") rc = 1;
          std::cerr << "[launch] " << e.host << ": ended (" << e.text << ")\n";
          break;
      }
    }
    std::cout.flush();
    if (!all_accepted_reported && accepted.size() == hosts.size()) {
      all_accepted_reported = true;
      std::cerr << "[launch] " << name << ": every host accepted, "
                << std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0).count()
                << " ms after start (" << hosts.size() << " hosts)\n";
    }
    if (!refusal.empty() && answered.size() == hosts.size()) stop_all();
    if (answered.size() < hosts.size() && Clock::now() > answer_deadline && refusal.empty()) {
      for (const auto& h : hosts)
        if (!answered.count(h)) refusal = "host '" + h + "': its agent did not answer";
      stop_all();
    }
    if (shutdown_requested()) {
      // The wait for "ended" is bounded above; this bounds the launcher's own DDS teardown
      // after it, which a starved CPU can stretch past the 1 s SIGINT standard.
      arm_stop_deadline(std::chrono::milliseconds(950), "harc launch", 1);
      stop_all();
    }
    // An agent that died (its heartbeat stopped) ends the launch: on-exit shutdown, as
    // ROS 2 launch's, since the deployment runs only whole.
    std::set<std::string> watched;
    for (const auto& h : accepted)
      if (!lost.count(h) && !ended.count(h)) watched.insert(h);
    if (const auto quiet = node.silent(watched, o.agent_lost_s)) {
      lost.insert(quiet->first);
      std::ostringstream line;
      line << "harc launch: agent of host " << quiet->first << " lost (no heartbeat for "
           << std::fixed << std::setprecision(1) << quiet->second << " s); stopping the others\n";
      std::cerr << line.str();
      rc = 1;
      stop_all();
    }
    bool all_ended = true;
    for (const auto& h : accepted) all_ended = all_ended && (ended.count(h) || lost.count(h));
    if (answered.size() == hosts.size() && all_ended && (stopping || !accepted.empty())) {
      if (stopping && !accepted.empty()) {
        std::cerr << "[launch] every host reported its processes stopped "
                  << std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - stop_sent)
                         .count()
                  << " ms after the stop\n";
      }
      break;
    }
    if (stopping && Clock::now() > stop_deadline) {
      std::string late;
      for (const auto& h : accepted)
        if (!ended.count(h) && !lost.count(h)) late += (late.empty() ? "" : ", ") + h;
      std::cerr << "harc launch: host(s) " << late
                << " did not report their processes stopped within " << kStopBoundS
                << " s (their agents go on stopping them)\n";
      rc = 1;
      break;
    }
  }
  container.stop();
  if (!refusal.empty()) {
    std::cerr << "harc launch: " << d.file << ": " << refusal << "\n";
    return 2;
  }
  return rc;
}

}  // namespace harc::cli
