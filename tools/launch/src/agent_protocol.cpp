#include "harc/launch/agent_protocol.hpp"

#include <vector>

namespace harc::launch {

namespace {

constexpr const char* kMagic = "harc-agent-1 ";

std::string join(const char* type, const std::vector<std::string>& fields) {
  std::string out = std::string(kMagic) + type;
  for (const auto& f : fields) out += "\n" + f;
  return out;
}

/// `n` fields after the header; the last takes the rest (newlines included). Fields before
/// the last may not hold a newline (encode() never writes one there).
std::optional<std::vector<std::string>> split(const std::string& text, const char* type,
                                              std::size_t n) {
  if (text.size() > kMaxAgentMessageBytes) return std::nullopt;
  const std::string head = std::string(kMagic) + type;
  if (text.compare(0, head.size(), head) != 0) return std::nullopt;
  std::size_t at = head.size();
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (at >= text.size() || text[at] != '\n') return std::nullopt;
    ++at;
    const std::size_t end = i + 1 == n ? text.size() : text.find('\n', at);
    if (end == std::string::npos) return std::nullopt;
    out.push_back(text.substr(at, end - at));
    at = end;
  }
  return out;
}

std::string one_line(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

const char* verb_name(AgentVerb v) {
  switch (v) {
    case AgentVerb::kStart: return "start";
    case AgentVerb::kStop: return "stop";
    case AgentVerb::kStatus: return "status";
  }
  return "?";
}

const char* kind_name(AgentEventKind k) {
  switch (k) {
    case AgentEventKind::kAccepted: return "accepted";
    case AgentEventKind::kRefused: return "refused";
    case AgentEventKind::kLine: return "line";
    case AgentEventKind::kState: return "state";
    case AgentEventKind::kEnded: return "ended";
  }
  return "?";
}

}  // namespace

std::string encode(const AgentAnnouncement& m) {
  return join("announce", {one_line(m.host), std::to_string(m.pid), one_line(m.launch_id)});
}

std::string encode(const AgentRequest& m) {
  return join("request", {one_line(m.host), verb_name(m.verb), one_line(m.launch_id),
                          one_line(m.deployment_path), m.deployment_text});
}

std::string encode(const AgentEvent& m) {
  return join("event", {one_line(m.host), one_line(m.launch_id), kind_name(m.kind), m.text});
}

std::optional<AgentAnnouncement> decode_announcement(const std::string& text) {
  const auto f = split(text, "announce", 3);
  if (!f || (*f)[0].empty()) return std::nullopt;
  AgentAnnouncement m;
  m.host = (*f)[0];
  try {
    m.pid = std::stoi((*f)[1]);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  m.launch_id = (*f)[2];
  return m;
}

std::optional<AgentRequest> decode_request(const std::string& text) {
  const auto f = split(text, "request", 5);
  if (!f || (*f)[0].empty()) return std::nullopt;
  AgentRequest m;
  m.host = (*f)[0];
  const std::string& v = (*f)[1];
  if (v == "start") m.verb = AgentVerb::kStart;
  else if (v == "stop") m.verb = AgentVerb::kStop;
  else if (v == "status") m.verb = AgentVerb::kStatus;
  else return std::nullopt;
  m.launch_id = (*f)[2];
  m.deployment_path = (*f)[3];
  m.deployment_text = (*f)[4];
  if (m.launch_id.empty()) return std::nullopt;
  return m;
}

std::optional<AgentEvent> decode_event(const std::string& text) {
  const auto f = split(text, "event", 4);
  if (!f || (*f)[0].empty()) return std::nullopt;
  AgentEvent m;
  m.host = (*f)[0];
  m.launch_id = (*f)[1];
  const std::string& k = (*f)[2];
  if (k == "accepted") m.kind = AgentEventKind::kAccepted;
  else if (k == "refused") m.kind = AgentEventKind::kRefused;
  else if (k == "line") m.kind = AgentEventKind::kLine;
  else if (k == "state") m.kind = AgentEventKind::kState;
  else if (k == "ended") m.kind = AgentEventKind::kEnded;
  else return std::nullopt;
  m.text = (*f)[3];
  return m;
}

std::string make_launch_id(const std::string& deployment, const std::string& launcher_host, int pid,
                           long long start_ns) {
  return one_line(deployment) + "@" + one_line(launcher_host) + ":" + std::to_string(pid) + ":" +
         std::to_string(start_ns);
}

bool addresses(const std::string& pattern, const std::string& id) {
  if (pattern == id) return true;
  return id.size() > pattern.size() && id.compare(0, pattern.size(), pattern) == 0 &&
         id[pattern.size()] == '@';
}

}  // namespace harc::launch
