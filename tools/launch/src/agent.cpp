#include "harc/launch/agent.hpp"

#include "harc/launch/dds_profile.hpp"
#include "harc/launch/deployment.hpp"
#include "harc/launch/launch_plan.hpp"
#include "harc/launch/runtime_dir.hpp"

#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace harc::launch {

namespace {

/// Whether `program` (argv[0]) can be executed: a path, or a name found on $PATH.
bool executable(const std::string& program) {
  if (program.empty()) return false;
  if (program.find('/') != std::string::npos) return ::access(program.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (!dir.empty() && ::access((dir + "/" + program).c_str(), X_OK) == 0) return true;
  }
  return false;
}

}  // namespace

Agent::Agent(AgentOptions options) : options_(std::move(options)) {}

Agent::~Agent() { stop(); }

std::string Agent::current_launch() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return running_ ? launch_id_ : std::string();
}

void Agent::send(const std::string& launch_id, AgentEventKind kind, const std::string& text) const {
  if (options_.send) options_.send(AgentEvent{options_.host, launch_id, kind, text});
}

void Agent::handle(const AgentRequest& r) {
  if (r.host != options_.host) return;
  switch (r.verb) {
    case AgentVerb::kStart: start(r); break;
    case AgentVerb::kStop: {
      std::lock_guard<std::mutex> lock(mutex_);
      if (running_ && addresses(r.launch_id, launch_id_) && supervisor_)
        supervisor_->request_stop(SIGINT);
      break;
    }
    case AgentVerb::kStatus: {
      std::map<std::string, std::string> states;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!running_ || !addresses(r.launch_id, launch_id_)) break;
        states = states_;
      }
      // Answered under the request's id: a launcher asking from another terminal matches
      // it, the running launch's own launcher (which filters on its id) ignores it.
      for (const auto& [process, state] : states) send(r.launch_id, AgentEventKind::kState, state);
      break;
    }
  }
}

std::string Agent::refusal(const AgentRequest& r, std::vector<ChildSpec>* children) {
  Deployment d;
  try {
    d = parse_deployment(r.deployment_text, r.deployment_path);
  } catch (const DeploymentError& e) {
    return e.what();
  }
  if (!d.find_host(options_.host)) {
    return d.file + ": names no host '" + options_.host + "' (this agent's host)";
  }
  const auto order = start_order(d, options_.host);
  if (order.empty()) return d.file + ": no process runs on host '" + options_.host + "'";
  for (const auto* p : order) {
    for (const auto& spec : p->components) {
      const std::string type = spec.substr(0, spec.find(':'));
      if (options_.component_known && !options_.component_known(type)) {
        return "process '" + p->name + "': host '" + options_.host + "' has no component '" + type +
               "'";
      }
    }
    if (!p->command.empty() && !executable(p->command.front())) {
      return "process '" + p->name + "': host '" + options_.host + "' has no program '" +
             p->command.front() + "'";
    }
  }
  const std::string stem =
      (d.name.empty() ? std::filesystem::path(d.file).stem().string() : d.name) + "-" +
      options_.host + ".xml";
  std::string profile;
  try {
    RuntimeDir dir(options_.runtime_dir);
    dir.write(stem, dds_profile_xml(d, options_.host));
    profile = dir.file(stem);
  } catch (const harc::Error& e) {
    return e.what();
  }
  *children = launch_plan(d, options_.host, profile, options_.harc_exe);
  if (options_.check_child) {
    for (const auto& c : *children) {
      if (const std::string why = options_.check_child(c); !why.empty())
        return "process '" + c.name + "': " + why;
    }
  }
  return "";
}

void Agent::join_finished() {
  std::thread finished;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (running_ || !thread_.joinable()) return;
    finished = std::move(thread_);
  }
  finished.join();
}

void Agent::start(const AgentRequest& r) {
  join_finished();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (running_) {
      if (launch_id_ != r.launch_id)
        send(r.launch_id, AgentEventKind::kRefused, "busy: runs launch " + launch_id_);
      return;  // a repeated start of the running launch is answered by its events
    }
  }
  std::vector<ChildSpec> children;
  if (const std::string why = refusal(r, &children); !why.empty()) {
    send(r.launch_id, AgentEventKind::kRefused, why);
    return;
  }
  SupervisorOptions so;
  const std::string id = r.launch_id;
  so.on_line = [this, id](const std::string& process, bool, const std::string& line) {
    send(id, AgentEventKind::kLine, "[" + process + "] " + line);
  };
  std::map<std::string, int> max_restarts;
  for (const auto& c : children) max_restarts[c.name] = c.respawn.max_restarts;
  so.on_event = [this, id, max_restarts](const Event& e) {
    const auto it = max_restarts.find(e.process);
    const std::string text = describe(e, it == max_restarts.end() ? 0 : it->second);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      states_[e.process] = text;
    }
    send(id, AgentEventKind::kState, text);
  };
  {
    std::lock_guard<std::mutex> lock(mutex_);
    launch_id_ = id;
    states_.clear();
    for (const auto& c : children) states_[c.name] = c.name + ": starting";
    supervisor_ = std::make_unique<Supervisor>(std::move(children), std::move(so));
    running_ = true;
    send(id, AgentEventKind::kAccepted, std::to_string(states_.size()) + " processes");
    thread_ = std::thread([this, id] {
      const int rc = supervisor_->run();
      {
        std::lock_guard<std::mutex> done(mutex_);
        running_ = false;
      }
      send(id, AgentEventKind::kEnded, std::to_string(rc));
      if (options_.on_change) options_.on_change();
    });
  }
  if (options_.on_change) options_.on_change();
}

void Agent::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (running_ && supervisor_) supervisor_->request_stop(SIGINT);
  }
  if (thread_.joinable()) thread_.join();
}

}  // namespace harc::launch
