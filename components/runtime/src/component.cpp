#include <harc/runtime/component.hpp>
#include <harc/runtime/msg_time.hpp>
#include <harc/runtime/names.hpp>

#include <harc/msg/system.hpp>

namespace harc {

namespace {

harc_msgs::msg::ParameterDescriptor to_msg(const ParameterDescriptor& d, const ParameterValue& v) {
  harc_msgs::msg::ParameterDescriptor m;
  m.name(d.name);
  m.type(static_cast<uint8_t>(d.type));
  m.value(to_yaml(v));
  m.description(d.description);
  m.read_only(d.options.read_only);
  m.has_range(d.options.min.has_value() || d.options.max.has_value());
  m.min_value(d.options.min.value_or(-std::numeric_limits<double>::infinity()));
  m.max_value(d.options.max.value_or(std::numeric_limits<double>::infinity()));
  return m;
}

constexpr Duration kHealthPeriod = 1s;
constexpr Duration kDegradedAfterError = 10s;

}  // namespace

Component::Component(ComponentContext& ctx)
    : process_(ctx.process),
      instance_(ctx.instance),
      type_(ctx.type),
      listing_only_(ctx.listing_only),
      inert_(ctx.listing_only || ctx.declare_only),
      logger_(ctx.instance),
      parameters_(ctx.instance, ctx.overrides, ctx.listing_only),
      started_(wall_clock_.now()) {
  logger_.set_sink([this](LogLevel level, const std::string& message) {
    if (level < LogLevel::kError) return;
    std::lock_guard<std::mutex> lock(state_mutex_);
    last_error_ = message;
    last_error_stamp_ = process_.clock().now();
  });
  if (inert_) {
    declare_topic(DeclaredEndpoint::Direction::kPublish, "/harc/health");
    create_parameter_services();  // only declares them in listing mode
    return;
  }
  MessageTraits<harc_msgs::msg::Health>::register_type_objects();
  health_writer_ = detail::Writer::create(
      env(), "/harc/health", std::make_unique<MessageTraits<harc_msgs::msg::Health>::PubSubType>(),
      qos::sensor(10));
  executor_.add_timer(wall_clock_, kHealthPeriod, [this] { publish_health(); });
  create_parameter_services();
}

Component::~Component() { shutdown(); }

void Component::shutdown() {
  {
    // From here on no DDS listener touches this component, even through handles kept by
    // someone else (they wait for a listener callback in progress to finish).
    std::unique_lock<std::shared_mutex> lock(liveness_->mutex);
    liveness_->alive = false;
  }
  executor_.stop();
  std::vector<std::shared_ptr<void>> endpoints;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    endpoints.swap(endpoints_);
  }
  // Newest first, as an rclcpp node tears down.
  while (!endpoints.empty()) endpoints.pop_back();
  health_writer_.reset();
  logger_.set_sink(nullptr);
}

detail::EndpointEnv Component::env() {
  return detail::EndpointEnv{process_, executor_, logger_,
                             [this](const std::string& counter, int64_t n) { count(counter, n); },
                             liveness_};
}

void Component::declare_topic(DeclaredEndpoint::Direction direction, const std::string& topic) {
  declared_.push_back({direction, names::topic_to_dds(resolve(topic))});
}

void Component::declare_service(bool server, const std::string& name) {
  using D = DeclaredEndpoint::Direction;
  const std::string resolved = resolve(name);
  declared_.push_back(
      {server ? D::kSubscribe : D::kPublish, names::service_request_topic(resolved)});
  declared_.push_back({server ? D::kPublish : D::kSubscribe, names::service_reply_topic(resolved)});
}

std::string Component::resolve(const std::string& name) const {
  return names::resolve(name, instance_);
}

std::shared_ptr<detail::ServiceClient> Component::create_generic_client(
    const std::string& name, std::unique_ptr<eprosima::fastdds::dds::TopicDataType> request_type,
    std::unique_ptr<eprosima::fastdds::dds::TopicDataType> reply_type) {
  if (listing_only_) return nullptr;
  auto client = detail::ServiceClient::create(env(), resolve(name), std::move(request_type),
                                              std::move(reply_type));
  keep(client);
  return client;
}

void Component::keep(std::shared_ptr<void> endpoint) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  endpoints_.push_back(std::move(endpoint));
}

void Component::count(const std::string& counter, int64_t n) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  counters_[counter] += n;
}

std::map<std::string, int64_t> Component::counters() const {
  std::lock_guard<std::mutex> lock(state_mutex_);
  return counters_;
}

void Component::report_error(const std::string& what) { logger_.error(what); }

void Component::parameter_error(const std::string& name, const std::string& why) const {
  throw ConfigError("component '" + instance_ + "': parameter '" + name + "': " + why);
}

Timer Component::create_timer(Duration period, std::function<void()> callback) {
  HARC_THROW_UNLESS(period.count() > 0, period.count());
  if (inert_) return Timer();
  const int id = executor_.add_timer(process_.clock(), period, std::move(callback));
  if (SimClock* sim = process_.sim_clock()) {
    // Simulated time moves on the /clock listener thread: wake the executor then.
    const int observer = sim->add_observer([this] { executor_.wake(); });
    keep(
        std::shared_ptr<void>(nullptr, [sim, observer](void*) { sim->remove_observer(observer); }));
  }
  return Timer(&executor_, id);
}

Timer Component::create_wall_timer(Duration period, std::function<void()> callback) {
  HARC_THROW_UNLESS(period.count() > 0, period.count());
  if (inert_) return Timer();
  return Timer(&executor_, executor_.add_timer(wall_clock_, period, std::move(callback)));
}

void Component::publish_health() {
  const Executor::Stats stats = executor_.take_stats();
  harc_msgs::msg::Health h;
  h.header().stamp(to_msg(process_.clock().now()));
  h.node(instance_);
  h.component_type(type_);
  h.host(process_.host());
  h.process(process_.process_name());
  h.pid(process_.pid());
  h.uptime_s(to_seconds(wall_clock_.now() - started_));
  h.callbacks(stats.callbacks);
  h.callback_mean_ms(stats.callback_mean_ms);
  h.callback_max_ms(stats.callback_max_ms);
  h.queue_depth(stats.queue_depth);
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    for (const auto& [k, v] : counters_) {
      harc_msgs::msg::Counter c;
      c.key(k);
      c.value(v);
      h.counters().push_back(c);
    }
    h.last_error(last_error_);
    h.last_error_stamp(to_msg(last_error_stamp_));
    const bool recent_error =
        !last_error_.empty() && process_.clock().now() - last_error_stamp_ < kDegradedAfterError;
    h.state(
        static_cast<uint8_t>(recent_error ? LifecycleState::kDegraded : LifecycleState::kActive));
  }
  health_writer_->write(&h);
}

void Component::create_parameter_services() {
  create_service<harc_msgs::srv::ListParameters>(
      "~/list_parameters", [this](const harc_msgs::srv::ListParameters::Request&) {
        harc_msgs::srv::ListParameters::Response r;
        for (const auto& d : parameters_.descriptors())
          r.parameters().push_back(to_msg(d, *parameters_.get(d.name)));
        return r;
      });
  create_service<harc_msgs::srv::GetParameters>(
      "~/get_parameters", [this](const harc_msgs::srv::GetParameters::Request& req) {
        harc_msgs::srv::GetParameters::Response r;
        r.success(true);
        const auto all = parameters_.descriptors();
        for (const auto& name : req.names()) {
          auto it =
              std::find_if(all.begin(), all.end(), [&](const auto& d) { return d.name == name; });
          if (it == all.end()) {
            r.success(false);
            r.message(r.message() + (r.message().empty() ? "" : "; ") + "no parameter '" + name +
                      "'");
            continue;
          }
          r.parameters().push_back(to_msg(*it, *parameters_.get(name)));
        }
        return r;
      });
  create_service<harc_msgs::srv::SetParameters>(
      "~/set_parameters", [this](const harc_msgs::srv::SetParameters::Request& req) {
        harc_msgs::srv::SetParameters::Response r;
        r.success(true);
        for (const auto& a : req.assignments()) {
          if (auto error = parameters_.set(a.name(), a.value())) {
            r.success(false);
            r.message(r.message() + (r.message().empty() ? "" : "; ") + *error);
          } else {
            log().info("parameter '", a.name(), "' set to ", a.value());
          }
        }
        return r;
      });
}

}  // namespace harc
