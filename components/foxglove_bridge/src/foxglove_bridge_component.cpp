// foxglove_bridge: the live system for Foxglove and Lichtblick, over the Foxglove WebSocket
// protocol (foxglove.websocket.v1, protocol.hpp) on ws://<address>:<port> — the DDS shell
// around the protocol codec and the WebSocket server (websocket_server.hpp).
//
// Topics in:  every discovered topic with a publisher, a known type and a name that
//             topic_whitelist allows, as raw CDR, read only while a client subscribes;
//             rt/clock (rosgraph_msgs/Clock) under simulated time, sent as time frames.
// Topics out: what clients publish (clientAdvertise) on topics client_topic_whitelist allows
//             (none by default), after the CDR decodes as the advertised type.
// Services:   calls every discovered harc service that service_whitelist allows
//             (callService), and every component's ~/list_parameters, ~/get_parameters and
//             ~/set_parameters (getParameters / setParameters).
// Threads: client messages arrive on the server's I/O thread; subscriptions, unsubscriptions
// and client publishing are handled there, calls that wait for a reply (services,
// parameters) on the component's executor. Samples go from the DDS thread that delivered
// them straight into the subscribed clients' bounded send queues; a client that does not
// read loses its oldest messages (counted as foxglove.frames_dropped) and never delays DDS.
#include <harc/foxglove_bridge/parameter_json.hpp>
#include <harc/foxglove_bridge/protocol.hpp>
#include <harc/foxglove_bridge/stable_ids.hpp>
#include <harc/foxglove_bridge/websocket_server.hpp>
#include <harc/introspection/cdr_codec.hpp>
#include <harc/introspection/cli_support.hpp>
#include <harc/introspection/service_call.hpp>
#include <harc/introspection/session.hpp>
#include <harc/msg/system.hpp>
#include <harc/msg/type_registry.hpp>
#include <harc/runtime/component.hpp>
#include <harc/runtime/names.hpp>

#include <cstring>
#include <map>
#include <mutex>
#include <regex>
#include <set>

namespace harc::foxglove {
namespace {

namespace intro = harc::introspection;
using nlohmann::json;

constexpr const char* kMessageEncoding = "cdr";
/// The encoding of the service schemas Session::schema_for() returns (rosidl's generated
/// form); topics carry what Session::mcap_schema_for() gives, as the bags do.
constexpr const char* kSchemaEncoding = "ros2idl";
constexpr const char* kClockType = "rosgraph_msgs::msg::dds_::Clock_";
// What one client may hold: each subscription costs a frame per sample, each client channel a
// DDS writer.
constexpr std::size_t kMaxSubscriptionsPerClient = 4096;
constexpr std::size_t kMaxPublicationsPerClient = 256;

std::vector<std::regex> compile(const std::vector<std::string>& patterns, const char* what,
                                const std::function<void(const std::string&)>& fail) {
  std::vector<std::regex> out;
  for (const auto& p : patterns) {
    try {
      out.emplace_back(p, std::regex::ECMAScript);
    } catch (const std::regex_error& e) {
      fail(std::string(what) + ": '" + p + "' is not a regular expression (" + e.what() + ")");
    }
  }
  return out;
}

bool allowed(const std::vector<std::regex>& list, const std::string& name) {
  for (const auto& r : list)
    if (std::regex_match(name, r)) return true;
  return false;
}

std::string_view bytes_view(const std::vector<uint8_t>& v) {
  return {reinterpret_cast<const char*>(v.data()), v.size()};
}

}  // namespace

class FoxgloveBridge final : public Component {
 public:
  explicit FoxgloveBridge(ComponentContext& ctx) : Component(ctx) {
    server_options_.address = declare_parameter<std::string>(
        "address", "127.0.0.1", "address to listen on (0.0.0.0: every interface)");
    server_options_.port = static_cast<uint16_t>(
        declare_parameter<int>("port", 8765, "WebSocket port (0: any free port)", range(0, 65535)));
    const auto fail = [this](const std::string& why) { parameter_error("topic_whitelist", why); };
    topics_ = compile(declare_parameter<std::vector<std::string>>(
                          "topic_whitelist", {".*"},
                          "regular expressions; topics matching one are offered to clients"),
                      "topic_whitelist", fail);
    client_topics_ = compile(
        declare_parameter<std::vector<std::string>>(
            "client_topic_whitelist", {},
            "regular expressions; clients may publish on topics matching one (none by default)"),
        "client_topic_whitelist",
        [this](const std::string& why) { parameter_error("client_topic_whitelist", why); });
    services_allowed_ =
        compile(declare_parameter<std::vector<std::string>>(
                    "service_whitelist", {".*"},
                    "regular expressions; services matching one are offered to clients"),
                "service_whitelist",
                [this](const std::string& why) { parameter_error("service_whitelist", why); });
    server_options_.queue.max_bytes = static_cast<std::size_t>(declare_parameter<int>(
        "send_buffer_limit", 10000000,
        "bytes queued per client before its oldest messages are dropped", range(65536, 1 << 30)));
    server_options_.queue.max_frames = static_cast<std::size_t>(declare_parameter<int>(
        "max_queued_messages", 1000, "messages queued per client before the oldest are dropped",
        range(1, 1000000)));
    server_options_.queue.overflow_bytes = 4 * server_options_.queue.max_bytes;
    server_options_.max_clients = static_cast<std::size_t>(
        declare_parameter<int>("max_clients", 32, "simultaneous clients", range(1, 1024)));
    server_options_.subprotocol = kSubprotocol;
    discovery_period_ = from_seconds(declare_parameter<double>(
        "discovery_period_s", 0.5, "how often new topics and services are advertised, s",
        range(0.05, 60.0)));
    call_timeout_ = from_seconds(declare_parameter<double>(
        "service_timeout_s", 5.0, "longest wait for a service or parameter reply, s",
        range(0.1, 600.0)));
    sim_time_ = process().sim_clock() != nullptr;
  }

  ~FoxgloveBridge() override {
    if (server_) server_->stop();  // no client handler runs after this
    std::map<uint32_t, ChannelState> channels;
    std::map<ClientId, ClientState> clients;
    {
      std::lock_guard<std::mutex> g(mutex_);
      channels.swap(channels_);
      clients.swap(clients_);
    }
    delete_retired();
    std::lock_guard<std::mutex> d(dds_mutex_);
    clock_sub_.reset();
    channels.clear();
    clients.clear();
    session_.reset();
  }

  void on_activate() override {
    intro::SessionOptions so;
    so.domain_id = process().domain_id();
    so.tool_name = "harc foxglove_bridge " + name();
    session_ = std::make_unique<intro::Session>(so);
    ServerHandlers h;
    h.on_open = [this](ClientId c, const std::string& remote) { on_open(c, remote); };
    h.on_message = [this](ClientId c, std::string&& data, bool binary) {
      on_message(c, std::move(data), binary);
    };
    h.on_close = [this](ClientId c) { on_close(c); };
    server_ = std::make_unique<WebSocketServer>(server_options_, std::move(h));
    server_->start();
    log().info("Foxglove WebSocket server on ws://", server_options_.address, ":", server_->port());
    create_wall_timer(discovery_period_, [this] { refresh(); });
    create_wall_timer(std::chrono::seconds(1), [this] { report_clients(); });
  }

 private:
  struct ChannelState {
    Channel channel;
    std::string dds_topic;
    std::string wire_type;
    std::shared_ptr<intro::Session::Subscription> reader;  // while someone subscribes
    std::map<ClientId, std::set<uint32_t>> subscribers;    // client → subscription ids
  };
  struct ServiceState {
    ServiceDescription description;
    std::string request_wire;
    std::string response_wire;
  };
  struct ClientPublication {
    std::shared_ptr<intro::Session::Publication> writer;
    intro::TypeDescPtr type;
    std::string topic;
  };
  struct ClientState {
    std::map<uint32_t, uint32_t> subscriptions;          // subscription id → channel id
    std::map<uint32_t, ClientPublication> publications;  // client channel id → writer
  };

  // ---- sending ----------------------------------------------------------------------------

  void send(ClientId c, std::string bytes, bool binary, bool droppable) {
    const auto dropped = server_->send(
        c, Frame{binary, droppable, std::make_shared<const std::string>(std::move(bytes))});
    if (dropped > 0) count("foxglove.frames_dropped", static_cast<int64_t>(dropped));
  }
  void send_text(ClientId c, std::string text) { send(c, std::move(text), false, false); }
  void send_status(ClientId c, StatusLevel level, const std::string& message) {
    send_text(c, status(level, message));
  }
  /// To every client; the caller holds mutex_.
  void broadcast_locked(const std::string& text) {
    for (const auto& [c, state] : clients_) send_text(c, text);
  }

  // ---- discovery → advertisements (executor) ----------------------------------------------

  void refresh() {
    delete_retired();
    const intro::Graph graph = session_->graph();
    std::map<std::string, Channel> channels;       // key → channel without id
    std::map<std::string, ServiceState> services;  // key → service without id
    for (const auto& s : graph.services()) add_service(s, services);
    for (const auto& t : graph.topics()) {
      if (t.publishers == 0) continue;
      const std::string topic = intro::display_topic(t.topic);
      if (!allowed(topics_, topic)) continue;
      for (const auto& type : t.types) {
        // The schema the bags carry (ros2msg where harc knows the type), so a live view and
        // a recording decode alike.
        auto schema = session_->mcap_schema_for(type);
        if (!schema) continue;  // no type information: nothing a client could decode
        channels.emplace(t.topic + '\n' + type,
                         Channel{0, topic, kMessageEncoding, intro::display_type(type),
                                 std::move(schema->text), schema->encoding});
      }
    }
    if (sim_time_ && !clock_sub_) subscribe_clock(graph);

    std::lock_guard<std::mutex> g(mutex_);
    std::set<std::string> keys;
    for (const auto& [k, c] : channels) keys.insert(k);
    const auto change = channel_ids_.update(keys);
    std::vector<uint32_t> removed;
    for (const auto& [id, key] : change.removed) {
      auto it = channels_.find(id);
      if (it == channels_.end()) continue;
      if (it->second.reader) retire_later(std::move(it->second.reader));
      for (const auto& [client, subs] : it->second.subscribers)
        for (uint32_t s : subs) clients_[client].subscriptions.erase(s);
      channels_.erase(it);
      removed.push_back(id);
    }
    std::vector<Channel> added;
    for (const auto& [id, key] : change.added) {
      ChannelState s;
      s.channel = channels.at(key);
      s.channel.id = id;
      s.dds_topic = key.substr(0, key.find('\n'));
      s.wire_type = key.substr(key.find('\n') + 1);
      added.push_back(s.channel);
      channels_.emplace(id, std::move(s));
    }
    if (!removed.empty()) broadcast_locked(unadvertise(removed));
    if (!added.empty()) broadcast_locked(advertise(added));

    std::set<std::string> service_keys;
    for (const auto& [k, s] : services) service_keys.insert(k);
    const auto service_change = service_ids_.update(service_keys);
    std::vector<uint32_t> removed_services;
    for (const auto& [id, key] : service_change.removed) {
      services_.erase(id);
      removed_services.push_back(id);
    }
    std::vector<ServiceDescription> added_services;
    for (const auto& [id, key] : service_change.added) {
      ServiceState s = services.at(key);
      s.description.id = id;
      added_services.push_back(s.description);
      services_.emplace(id, std::move(s));
    }
    if (!removed_services.empty()) broadcast_locked(unadvertise_services(removed_services));
    if (!added_services.empty()) broadcast_locked(advertise_services(added_services));
  }

  void add_service(const intro::ServiceSummary& s, std::map<std::string, ServiceState>& out) {
    if (s.servers == 0 || !allowed(services_allowed_, s.name)) return;
    for (const auto& request_wire : s.request_types) {
      const std::string type = intro::service_type_of_request(request_wire);
      if (type.empty()) continue;
      const std::string response_wire = intro::service_wire_types(type).response;
      const std::string request_schema = session_->schema_for(request_wire);
      const std::string response_schema = session_->schema_for(response_wire);
      if (request_schema.empty() || response_schema.empty()) continue;
      ServiceState st;
      st.request_wire = request_wire;
      st.response_wire = response_wire;
      st.description.name = s.name;
      st.description.type = type;
      st.description.request = {kMessageEncoding, intro::display_type(request_wire),
                                kSchemaEncoding, request_schema};
      st.description.response = {kMessageEncoding, intro::display_type(response_wire),
                                 kSchemaEncoding, response_schema};
      out.emplace(s.name + '\n' + request_wire, std::move(st));
    }
  }

  void subscribe_clock(const intro::Graph& graph) {
    const auto writers = graph.endpoints("rt/clock");
    std::vector<intro::Endpoint> w;
    for (const auto& e : writers)
      if (e.is_writer) w.push_back(e);
    if (w.empty()) return;
    std::lock_guard<std::mutex> d(dds_mutex_);
    clock_sub_ = session_->subscribe("rt/clock", kClockType, intro::reader_qos_for(w, 1),
                                     [this](intro::RawSample&& s) { on_clock(s); });
  }

  void on_clock(const intro::RawSample& s) {
    // rosgraph_msgs/Clock: encapsulation (4), int32 sec, uint32 nanosec, little-endian
    // (CDR_LE, what harc writes; a big-endian sample is skipped).
    if (s.data.size() < 12 || s.data[1] != 0x01) return;
    int32_t sec = 0;
    uint32_t nsec = 0;
    std::memcpy(&sec, s.data.data() + 4, 4);
    std::memcpy(&nsec, s.data.data() + 8, 4);
    if (sec < 0 || nsec >= 1000000000u) return;
    const std::string frame = time_frame(static_cast<uint64_t>(sec) * 1000000000ull + nsec);
    std::lock_guard<std::mutex> g(mutex_);
    for (const auto& [c, state] : clients_) send(c, frame, true, true);
  }

  // ---- clients (I/O thread) ---------------------------------------------------------------

  void on_open(ClientId c, const std::string& remote) {
    std::vector<std::string> capabilities = {"parameters", "services"};
    if (!client_topics_.empty()) capabilities.push_back("clientPublish");
    if (sim_time_) capabilities.push_back("time");
    std::lock_guard<std::mutex> g(mutex_);
    clients_.emplace(c, ClientState{});
    send_text(c, server_info("harc " + name(), capabilities, {kMessageEncoding},
                             std::to_string(process().pid()) + "-" + std::to_string(c)));
    std::vector<Channel> channels;
    for (const auto& [id, s] : channels_) channels.push_back(s.channel);
    send_text(c, advertise(channels));
    std::vector<ServiceDescription> services;
    for (const auto& [id, s] : services_) services.push_back(s.description);
    send_text(c, advertise_services(services));
    count("foxglove.clients_connected");
    log().info("client ", c, " connected from ", remote);
  }

  void on_close(ClientId c) {
    std::vector<std::shared_ptr<intro::Session::Subscription>> retired;
    ClientState state;
    {
      std::lock_guard<std::mutex> g(mutex_);
      auto it = clients_.find(c);
      if (it == clients_.end()) return;
      state = std::move(it->second);
      clients_.erase(it);
      for (auto& [id, ch] : channels_) {
        ch.subscribers.erase(c);
        if (ch.subscribers.empty() && ch.reader) retired.push_back(std::move(ch.reader));
      }
    }
    std::lock_guard<std::mutex> d(dds_mutex_);
    retired.clear();
    state.publications.clear();
    log().info("client ", c, " disconnected");
  }

  void on_message(ClientId c, std::string&& data, bool binary) {
    ClientMessage m;
    try {
      m = binary ? parse_binary(data) : parse_text(data);
    } catch (const FormatError& e) {
      count("foxglove.malformed_messages");
      send_status(c, StatusLevel::kError, e.what());
      return;
    }
    std::visit([&](auto& msg) { handle(c, msg); }, m);
  }

  void handle(ClientId c, Subscribe& m) {
    for (const auto& e : m.subscriptions) {
      std::string dds_topic, wire;
      bool need_reader = false;
      {
        std::lock_guard<std::mutex> g(mutex_);
        auto ch = channels_.find(e.channel_id);
        auto& client = clients_[c];
        if (ch == channels_.end()) {
          send_status(c, StatusLevel::kWarning,
                      "subscribe: unknown channel " + std::to_string(e.channel_id));
          continue;
        }
        if (client.subscriptions.size() >= kMaxSubscriptionsPerClient) {
          send_status(c, StatusLevel::kError,
                      "subscribe: at most " + std::to_string(kMaxSubscriptionsPerClient) +
                          " subscriptions per client");
          continue;
        }
        if (client.subscriptions.count(e.subscription_id)) {
          send_status(c, StatusLevel::kWarning,
                      "subscribe: subscription id " + std::to_string(e.subscription_id) +
                          " is already in use");
          continue;
        }
        client.subscriptions[e.subscription_id] = e.channel_id;
        ch->second.subscribers[c].insert(e.subscription_id);
        need_reader = !ch->second.reader;
        dds_topic = ch->second.dds_topic;
        wire = ch->second.wire_type;
      }
      if (need_reader) open_reader(e.channel_id, dds_topic, wire);
    }
  }

  /// Creates the channel's DDS reader outside mutex_ (a sample may arrive before it returns).
  void open_reader(uint32_t channel_id, const std::string& dds_topic, const std::string& wire) {
    std::vector<intro::Endpoint> writers;
    for (const auto& e : session_->graph().endpoints(dds_topic))
      if (e.is_writer && e.type_name == wire) writers.push_back(e);
    std::shared_ptr<intro::Session::Subscription> reader;
    try {
      std::lock_guard<std::mutex> d(dds_mutex_);
      reader = session_->subscribe(
          dds_topic, wire, intro::reader_qos_for(writers, 10),
          [this, channel_id](intro::RawSample&& s) { on_sample(channel_id, s); });
    } catch (const harc::Error& e) {
      report_error(std::string("cannot subscribe to ") + dds_topic + ": " + e.what());
      return;
    }
    std::lock_guard<std::mutex> g(mutex_);
    auto ch = channels_.find(channel_id);
    if (ch != channels_.end() && !ch->second.reader && !ch->second.subscribers.empty()) {
      ch->second.reader = std::move(reader);
      reader = nullptr;
    }
    if (reader) retire_later(std::move(reader));
  }

  /// A reader nobody needs any more: deleted by the next refresh() or the destructor, never
  /// under mutex_ and never on the DDS thread that may be delivering to it.
  void retire_later(std::shared_ptr<intro::Session::Subscription> reader) {
    std::lock_guard<std::mutex> r(retired_mutex_);
    retired_.push_back(std::move(reader));
  }
  void delete_retired() {
    std::vector<std::shared_ptr<intro::Session::Subscription>> retired;
    {
      std::lock_guard<std::mutex> r(retired_mutex_);
      retired.swap(retired_);
    }
    std::lock_guard<std::mutex> d(dds_mutex_);
    retired.clear();
  }

  /// DDS thread: one sample to every subscribed client.
  void on_sample(uint32_t channel_id, const intro::RawSample& s) {
    const uint64_t stamp = sim_time_ ? static_cast<uint64_t>(now().nanoseconds())
                                     : static_cast<uint64_t>(s.reception_ns);
    std::lock_guard<std::mutex> g(mutex_);
    const auto ch = channels_.find(channel_id);
    if (ch == channels_.end()) return;
    for (const auto& [client, subs] : ch->second.subscribers)
      for (uint32_t sub : subs)
        send(client, message_data(sub, stamp, bytes_view(s.data)), true, true);
    count("foxglove.messages_forwarded");
  }

  void handle(ClientId c, Unsubscribe& m) {
    std::vector<std::shared_ptr<intro::Session::Subscription>> retired;
    {
      std::lock_guard<std::mutex> g(mutex_);
      auto& client = clients_[c];
      for (uint32_t sub : m.subscription_ids) {
        auto it = client.subscriptions.find(sub);
        if (it == client.subscriptions.end()) continue;
        auto ch = channels_.find(it->second);
        client.subscriptions.erase(it);
        if (ch == channels_.end()) continue;
        auto& subs = ch->second.subscribers[c];
        subs.erase(sub);
        if (subs.empty()) ch->second.subscribers.erase(c);
        if (ch->second.subscribers.empty() && ch->second.reader)
          retired.push_back(std::move(ch->second.reader));
      }
    }
    for (auto& r : retired) retire_later(std::move(r));
  }

  void handle(ClientId c, ClientAdvertise& m) {
    for (const auto& ch : m.channels) {
      const auto refuse = [&](const std::string& why) {
        count("foxglove.client_publish_refused");
        send_status(c, StatusLevel::kError, "advertise " + ch.topic + ": " + why);
      };
      std::string dds_topic;
      try {
        dds_topic = intro::to_dds_topic(ch.topic);
      } catch (const harc::Error& e) {
        refuse(e.what());
        continue;
      }
      {
        std::lock_guard<std::mutex> g(mutex_);
        if (clients_[c].publications.size() >= kMaxPublicationsPerClient) {
          refuse("at most " + std::to_string(kMaxPublicationsPerClient) +
                 " client channels per client");
          continue;
        }
      }
      if (!allowed(client_topics_, intro::display_topic(dds_topic))) {
        refuse("clients may not publish on this topic (client_topic_whitelist)");
        continue;
      }
      if (ch.encoding != kMessageEncoding) {
        refuse("encoding '" + ch.encoding + "' is not supported (cdr)");
        continue;
      }
      const std::string wire = names::type_from_ros(ch.schema_name);
      std::string why;
      auto type = intro::resolve_type(wire, &why);
      if (!type) {
        refuse(why);
        continue;
      }
      ClientPublication pub;
      try {
        std::lock_guard<std::mutex> d(dds_mutex_);
        pub.writer = session_->advertise(dds_topic, wire, qos::reliable());
      } catch (const harc::Error& e) {
        refuse(e.what());
        continue;
      }
      pub.type = type;
      pub.topic = intro::display_topic(dds_topic);
      std::lock_guard<std::mutex> g(mutex_);
      clients_[c].publications[ch.id] = std::move(pub);
    }
  }

  void handle(ClientId c, ClientUnadvertise& m) {
    std::vector<ClientPublication> retired;
    {
      std::lock_guard<std::mutex> g(mutex_);
      auto& client = clients_[c];
      for (uint32_t id : m.channel_ids) {
        auto it = client.publications.find(id);
        if (it == client.publications.end()) continue;
        retired.push_back(std::move(it->second));
        client.publications.erase(it);
      }
    }
    std::lock_guard<std::mutex> d(dds_mutex_);
    retired.clear();
  }

  void handle(ClientId c, ClientMessageData& m) {
    ClientPublication pub;
    {
      std::lock_guard<std::mutex> g(mutex_);
      auto& client = clients_[c];
      auto it = client.publications.find(m.channel_id);
      if (it == client.publications.end()) {
        count("foxglove.client_messages_rejected");
        send_status(c, StatusLevel::kError,
                    "message on unknown client channel " + std::to_string(m.channel_id));
        return;
      }
      pub = it->second;
    }
    // Only a message that decodes as the advertised type is written, never a fragment.
    const auto* bytes = reinterpret_cast<const uint8_t*>(m.payload.data());
    try {
      (void)intro::decode_cdr(*pub.type, bytes, m.payload.size());
    } catch (const harc::Error& e) {
      count("foxglove.client_messages_rejected");
      send_status(c, StatusLevel::kError, "message for " + pub.topic + " rejected: " + e.what());
      return;
    }
    if (!pub.writer->publish(intro::RawBytes(bytes, bytes + m.payload.size()))) {
      count("foxglove.client_messages_rejected");
      return;
    }
    count("foxglove.client_messages_published");
  }

  void handle(ClientId c, GetParameters& m) {
    executor().post([this, c, m] { get_parameters(c, m.names, m.id); });
  }
  void handle(ClientId c, SetParameters& m) {
    executor().post([this, c, m] { set_parameters(c, m); });
  }
  void handle(ClientId c, ServiceCallRequest& m) {
    executor().post([this, c, m = std::move(m)] { call_service(c, m); });
  }
  void handle(ClientId c, Unsupported& m) {
    send_status(c, StatusLevel::kWarning, "operation '" + m.op + "' is not supported");
  }

  // ---- parameters (executor) --------------------------------------------------------------

  /// The harc component instances on the graph (tools excluded).
  std::vector<std::string> nodes() const {
    std::set<std::string> out;
    const intro::Graph graph = session_->graph();
    for (const auto& [guid, p] : graph.participants())
      if (!p.is_tool)
        for (const auto& c : p.components) out.insert(c);
    return {out.begin(), out.end()};
  }

  template <class Srv>
  std::optional<typename Srv::Response> call_parameters(std::map<std::string, Client<Srv>>& cache,
                                                        const std::string& node,
                                                        const char* service,
                                                        const typename Srv::Request& request) {
    auto it = cache.find(node);
    if (it == cache.end())
      it = cache.emplace(node, create_client<Srv>("/" + node + "/" + service)).first;
    if (!it->second.wait_for_service(call_timeout_)) return std::nullopt;
    // As `harc param`: the reply writer may match a moment after the request writer.
    for (int attempt = 0; attempt < 3; ++attempt)
      if (auto r = it->second.call(request, call_timeout_ / 3)) return r;
    return std::nullopt;
  }

  /// Every parameter of `node` (or none when it does not answer).
  std::vector<Parameter> node_parameters(const std::string& node, std::string* error) {
    std::vector<Parameter> out;
    if (node == name()) {  // our own: the executor that would serve the call is this one
      for (const auto& d : parameters().descriptors()) {
        out.push_back(
            {join_parameter_name(node, d.name),
             parameter_to_json(to_yaml(*parameters().get(d.name)), static_cast<uint8_t>(d.type))});
      }
      return out;
    }
    auto r = call_parameters(list_clients_, node, "list_parameters",
                             harc_msgs::srv::ListParameters::Request{});
    if (!r) {
      *error = "/" + node + " does not answer on /" + node + "/list_parameters";
      return out;
    }
    for (const auto& d : r->parameters()) {
      try {
        out.push_back(
            {join_parameter_name(node, d.name()), parameter_to_json(d.value(), d.type())});
      } catch (const FormatError& e) {
        *error = e.what();
      }
    }
    return out;
  }

  void get_parameters(ClientId c, const std::vector<std::string>& names,
                      const std::optional<std::string>& id) {
    std::vector<Parameter> out;
    std::set<std::string> wanted_nodes;
    std::set<std::string> wanted(names.begin(), names.end());
    for (const auto& n : names) {
      try {
        wanted_nodes.insert(split_parameter_name(n).node);
      } catch (const FormatError& e) {
        send_status(c, StatusLevel::kWarning, e.what());
      }
    }
    const auto targets = names.empty()
                             ? nodes()
                             : std::vector<std::string>(wanted_nodes.begin(), wanted_nodes.end());
    for (const auto& node : targets) {
      std::string error;
      for (auto& p : node_parameters(node, &error))
        if (names.empty() || wanted.count(p.name)) out.push_back(std::move(p));
      if (!error.empty()) send_status(c, StatusLevel::kWarning, error);
    }
    send_text(c, parameter_values(out, id));
  }

  void set_parameters(ClientId c, const SetParameters& m) {
    std::map<std::string, harc_msgs::srv::SetParameters::Request> requests;  // by node
    std::vector<std::string> names;
    for (const auto& p : m.parameters) {
      try {
        const auto n = split_parameter_name(p.name);
        harc_msgs::msg::ParameterAssignment a;
        a.name(n.parameter);
        a.value(json_to_parameter_text(p.value));
        requests[n.node].assignments().push_back(a);
        names.push_back(p.name);
      } catch (const FormatError& e) {
        count("foxglove.parameters_rejected");
        send_status(c, StatusLevel::kError, "setParameters " + p.name + ": " + e.what());
      }
    }
    for (const auto& [node, request] : requests) {
      if (node == name()) {
        for (const auto& a : request.assignments()) {
          if (auto error = parameters().set(a.name(), a.value())) {
            count("foxglove.parameters_rejected");
            send_status(c, StatusLevel::kError, "rejected by /" + node + ": " + *error);
          }
        }
        continue;
      }
      auto r = call_parameters(set_clients_, node, "set_parameters", request);
      if (!r) {
        send_status(c, StatusLevel::kError,
                    "/" + node + " does not answer on /" + node + "/set_parameters");
      } else if (!r->success()) {
        count("foxglove.parameters_rejected");
        send_status(c, StatusLevel::kError, "rejected by /" + node + ": " + r->message());
      }
    }
    // As ROS 2's bridge: the values after the change (or after the refusal).
    if (m.id) get_parameters(c, names, m.id);
  }

  // ---- services (executor) ----------------------------------------------------------------

  struct GenericService {
    std::unique_ptr<intro::CdrServiceCall> codec;
    std::shared_ptr<detail::ServiceClient> client;
  };

  void call_service(ClientId c, const ServiceCallRequest& m) {
    const auto fail = [&](const std::string& why) {
      count("foxglove.service_calls_failed");
      send_text(c, service_call_failure(m.service_id, m.call_id, why));
    };
    ServiceState service;
    {
      std::lock_guard<std::mutex> g(mutex_);
      auto it = services_.find(m.service_id);
      if (it == services_.end()) return fail("unknown service id " + std::to_string(m.service_id));
      service = it->second;
    }
    if (m.encoding != kMessageEncoding)
      return fail("encoding '" + m.encoding + "' is not supported (cdr)");
    auto& generic = generic_clients_[service.description.name + '\n' + service.request_wire];
    if (!generic.client) {
      try {
        generic.codec =
            std::make_unique<intro::CdrServiceCall>(service.request_wire, service.response_wire);
      } catch (const InvalidArgument&) {
        return fail(service.description.type + " is not a type this bridge links");
      }
      generic.client =
          create_generic_client(service.description.name, generic.codec->make_request_type(),
                                generic.codec->make_response_type());
    }
    std::string why;
    const auto reply = generic.codec->call(*generic.client,
                                           std::vector<uint8_t>(m.payload.begin(), m.payload.end()),
                                           call_timeout_, &why);
    if (!reply) return fail(service.description.name + ": " + why);
    count("foxglove.service_calls");
    send(c, service_call_response(m.service_id, m.call_id, kMessageEncoding, bytes_view(*reply)),
         true, false);
  }

  // ---- health -----------------------------------------------------------------------------

  void report_clients() {
    if (!server_) return;
    const auto stats = server_->stats();
    std::lock_guard<std::mutex> g(stats_mutex_);
    for (const auto& s : stats) {
      auto& last = last_dropped_[s.id];
      if (s.frames_dropped > last) {
        log().warn("client ", s.id, " (", s.remote, ") is not keeping up: ", s.frames_dropped,
                   " messages dropped so far, ", s.frames_queued, " queued");
      }
      last = s.frames_dropped;
    }
  }

  ServerOptions server_options_;
  std::vector<std::regex> topics_, client_topics_, services_allowed_;
  Duration discovery_period_{};
  Duration call_timeout_{};
  bool sim_time_ = false;

  std::unique_ptr<intro::Session> session_;
  std::unique_ptr<WebSocketServer> server_;
  std::mutex dds_mutex_;  // Session's entity creation and deletion
  std::shared_ptr<intro::Session::Subscription> clock_sub_;
  std::mutex retired_mutex_;
  std::vector<std::shared_ptr<intro::Session::Subscription>> retired_;

  std::mutex mutex_;  // what follows: client handlers, DDS threads and the executor share it
  StableIds channel_ids_;
  StableIds service_ids_;
  std::map<uint32_t, ChannelState> channels_;
  std::map<uint32_t, ServiceState> services_;
  std::map<ClientId, ClientState> clients_;

  // Executor only:
  std::map<std::string, Client<harc_msgs::srv::ListParameters>> list_clients_;
  std::map<std::string, Client<harc_msgs::srv::SetParameters>> set_clients_;
  std::map<std::string, GenericService> generic_clients_;
  std::mutex stats_mutex_;
  std::map<ClientId, uint64_t> last_dropped_;
};

}  // namespace harc::foxglove

HARC_REGISTER_COMPONENT(harc::foxglove::FoxgloveBridge, "foxglove_bridge")
