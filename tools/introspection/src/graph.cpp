#include "harc/introspection/graph.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

namespace harc::introspection {
namespace {

const char* name(QosSummary::Reliability r) {
  return r == QosSummary::Reliability::kReliable ? "reliable" : "best_effort";
}
const char* name(QosSummary::Durability d) {
  switch (d) {
    case QosSummary::Durability::kVolatile: return "volatile";
    case QosSummary::Durability::kTransientLocal: return "transient_local";
    case QosSummary::Durability::kTransient: return "transient";
    case QosSummary::Durability::kPersistent: return "persistent";
  }
  return "?";
}
const char* name(QosSummary::Liveliness l) {
  switch (l) {
    case QosSummary::Liveliness::kAutomatic: return "automatic";
    case QosSummary::Liveliness::kManualByParticipant: return "manual_by_participant";
    case QosSummary::Liveliness::kManualByTopic: return "manual_by_topic";
  }
  return "?";
}
std::string seconds(double s) {
  if (std::isinf(s)) return "infinite";
  std::ostringstream os;
  os << s << " s";
  return os.str();
}

}  // namespace

std::string QosSummary::describe() const {
  std::ostringstream os;
  os << name(reliability) << ", " << name(durability);
  if (!std::isinf(deadline_s)) os << ", deadline " << seconds(deadline_s);
  os << ", liveliness " << name(liveliness);
  if (!std::isinf(liveliness_lease_s)) os << " " << seconds(liveliness_lease_s);
  if (exclusive_ownership) os << ", exclusive ownership";
  if (!partitions.empty()) {
    os << ", partitions [";
    for (std::size_t i = 0; i < partitions.size(); ++i) os << (i ? ", " : "") << partitions[i];
    os << "]";
  }
  return os.str();
}

std::vector<std::string> qos_incompatibilities(const QosSummary& w, const QosSummary& r) {
  std::vector<std::string> out;
  // Each RxO policy: the offered value must be at least as strong as the requested one.
  if (w.reliability < r.reliability) {
    out.push_back(std::string("reliability: writer offers ") + name(w.reliability) +
                  ", reader requests " + name(r.reliability));
  }
  if (w.durability < r.durability) {
    out.push_back(std::string("durability: writer offers ") + name(w.durability) +
                  ", reader requests " + name(r.durability) +
                  " (late joiners would get no history)");
  }
  if (w.deadline_s > r.deadline_s) {
    out.push_back("deadline: writer offers a period of " + seconds(w.deadline_s) +
                  ", reader requests at most " + seconds(r.deadline_s));
  }
  if (w.liveliness < r.liveliness) {
    out.push_back(std::string("liveliness: writer offers ") + name(w.liveliness) +
                  ", reader requests " + name(r.liveliness));
  }
  if (w.liveliness_lease_s > r.liveliness_lease_s) {
    out.push_back("liveliness lease: writer offers " + seconds(w.liveliness_lease_s) +
                  ", reader requests at most " + seconds(r.liveliness_lease_s));
  }
  if (w.exclusive_ownership != r.exclusive_ownership) {
    out.push_back(std::string("ownership: writer is ") +
                  (w.exclusive_ownership ? "exclusive" : "shared") + ", reader is " +
                  (r.exclusive_ownership ? "exclusive" : "shared"));
  }
  // Partitions: they match when they share a name (empty means the default partition "").
  const auto parts = [](const QosSummary& q) {
    return q.partitions.empty() ? std::vector<std::string>{""} : q.partitions;
  };
  const auto wp = parts(w), rp = parts(r);
  const bool shared = std::any_of(wp.begin(), wp.end(), [&](const std::string& p) {
    return std::find(rp.begin(), rp.end(), p) != rp.end();
  });
  if (!shared) out.push_back("partition: writer and reader share no partition");
  return out;
}

void Graph::upsert_participant(Participant p) {
  auto key = p.guid;
  participants_[key] = std::move(p);
}

void Graph::remove_participant(const std::string& guid) {
  participants_.erase(guid);
  for (auto it = endpoints_.begin(); it != endpoints_.end();) {
    it = it->second.participant_guid == guid ? endpoints_.erase(it) : std::next(it);
  }
}

void Graph::upsert_endpoint(Endpoint e) {
  auto key = e.guid;
  endpoints_[key] = std::move(e);
}

void Graph::remove_endpoint(const std::string& guid) { endpoints_.erase(guid); }

const Participant* Graph::participant(const std::string& guid) const {
  auto it = participants_.find(guid);
  return it == participants_.end() ? nullptr : &it->second;
}

std::string Graph::host_of(const Endpoint& e) const {
  const auto* p = participant(e.participant_guid);
  return p && !p->host.empty() ? p->host : "?";
}

bool is_hidden_topic(const std::string& dds_topic) {
  for (std::size_t i = 0; i < dds_topic.size(); ++i) {
    if (dds_topic[i] == '/' && i + 1 < dds_topic.size() && dds_topic[i + 1] == '_') return true;
  }
  return false;
}

std::vector<TopicSummary> Graph::topics(bool all) const {
  std::map<std::string, TopicSummary> by_name;
  std::map<std::string, std::set<std::string>> types, hosts;
  for (const auto& [guid, e] : endpoints_) {
    if (!all && (e.topic.rfind("rt/", 0) != 0 || is_hidden_topic(e.topic))) continue;
    auto& t = by_name[e.topic];
    t.topic = e.topic;
    (e.is_writer ? t.publishers : t.subscribers) += 1;
    types[e.topic].insert(e.type_name);
    hosts[e.topic].insert(host_of(e));
  }
  std::vector<TopicSummary> out;
  for (auto& [n, t] : by_name) {
    t.types.assign(types[n].begin(), types[n].end());
    t.hosts.assign(hosts[n].begin(), hosts[n].end());
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<ServiceSummary> Graph::services() const {
  const std::string prefix = "rq/", suffix = "Request";
  std::map<std::string, ServiceSummary> by_name;
  std::map<std::string, std::set<std::string>> types;
  for (const auto& [guid, e] : endpoints_) {
    const auto& t = e.topic;
    if (t.size() <= prefix.size() + suffix.size() || t.rfind(prefix, 0) != 0 ||
        t.compare(t.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string name =
        "/" + t.substr(prefix.size(), t.size() - prefix.size() - suffix.size());
    auto& s = by_name[name];
    s.name = name;
    (e.is_writer ? s.clients : s.servers) += 1;
    types[name].insert(e.type_name);
  }
  std::vector<ServiceSummary> out;
  for (auto& [n, s] : by_name) {
    s.request_types.assign(types[n].begin(), types[n].end());
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<Endpoint> Graph::endpoints(const std::string& topic) const {
  std::vector<Endpoint> out;
  for (const auto& [guid, e] : endpoints_) {
    if (e.topic == topic) out.push_back(e);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Endpoint& a, const Endpoint& b) { return a.is_writer > b.is_writer; });
  return out;
}

std::vector<Incompatibility> Graph::incompatibilities(const std::string& topic) const {
  std::vector<Incompatibility> out;
  const auto eps = endpoints(topic);
  for (const auto& w : eps) {
    if (!w.is_writer) continue;
    for (const auto& r : eps) {
      if (r.is_writer) continue;
      auto reasons = qos_incompatibilities(w.qos, r.qos);
      if (w.type_name != r.type_name) {
        reasons.insert(reasons.begin(),
                       "type: writer publishes " + w.type_name + ", reader expects " + r.type_name);
      }
      if (!reasons.empty()) out.push_back({w, r, std::move(reasons)});
    }
  }
  return out;
}

std::vector<std::string> closest_names(const std::string& wanted,
                                       const std::vector<std::string>& candidates, std::size_t n) {
  const auto distance = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        cur[j] =
            std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      }
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const auto& c : candidates) {
    const auto d = distance(wanted, c);
    const bool contains =
        c.find(wanted) != std::string::npos || wanted.find(c) != std::string::npos;
    if (contains || d <= std::max<std::size_t>(2, wanted.size() / 2))
      scored.emplace_back(contains ? 0 : d, c);
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (std::size_t i = 0; i < scored.size() && out.size() < n; ++i) out.push_back(scored[i].second);
  return out;
}

}  // namespace harc::introspection
