#include <harc/runtime/container.hpp>

#include <sstream>
#include <thread>

namespace harc {
namespace {

// A component that cannot be built or started is a configuration error of that component,
// whatever its core threw: one line naming the instance (and type), exit status 2. Messages
// that already name the component (parameter errors) are passed on as they are.
[[noreturn]] void rethrow_as_config_error(const std::string& instance, const std::string& type,
                                          const char* stage) {
  const std::string who = "component '" + instance + "'";
  auto wrap = [&](const std::string& what) {
    if (what.find(who) != std::string::npos) return what;
    return who + (type != instance ? " (" + type + ")" : std::string()) + ": " + what;
  };
  try {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const ConfigError& e) {
    throw ConfigError(wrap(e.what()));
  } catch (const std::exception& e) {
    throw ConfigError(wrap(std::string(stage) + ": " + e.what()));
  }
}

}  // namespace

Container::Container(Context& context, ParameterOverrides overrides)
    : context_(context), overrides_(std::move(overrides)) {}

Container::~Container() { stop(); }

ComponentContext Container::make_context(const std::string& type, const std::string& instance) {
  for (const auto& c : components_) {
    if (c->name() == instance)
      throw ConfigError("component instance '" + instance + "' added twice");
  }
  auto it = overrides_.find(instance);
  return ComponentContext{
      context_, instance, type,
      it == overrides_.end() ? std::map<std::string, ParameterOverride>{} : it->second, false};
}

void Container::adopt(std::unique_ptr<Component> component) {
  try {
    component->parameters().check_all_overrides_used();
  } catch (...) {
    component->shutdown();
    throw;
  }
  components_.push_back(std::move(component));
}

Component& Container::add(const std::string& type, const std::string& instance_name) {
  const std::string instance = instance_name.empty() ? type : instance_name;
  const ComponentFactory* factory = ComponentRegistry::instance().find(type);
  if (factory == nullptr) {
    std::string hint;
    for (const auto& n : ComponentRegistry::instance().closest(type))
      hint += (hint.empty() ? "" : ", ") + n;
    std::string path;
    for (const auto& d : component_plugin_path()) path += (path.empty() ? "" : ":") + d;
    throw ConfigError("unknown component '" + type + "'" +
                      (hint.empty() ? "" : " (did you mean: " + hint + "?)") +
                      "; `harc run --list` shows the available ones (plugins are searched in " +
                      path + ")");
  }
  ComponentContext ctx = make_context(type, instance);
  std::unique_ptr<Component> component;
  try {
    component = (*factory)(ctx);
  } catch (...) {
    rethrow_as_config_error(instance, type, "cannot be configured");
  }
  Component& ref = *component;
  adopt(std::move(component));
  return ref;
}

void Container::activate() {
  for (; activated_ < components_.size(); ++activated_) {
    Component& c = *components_[activated_];
    try {
      c.on_activate();
    } catch (...) {
      rethrow_as_config_error(c.name(), c.type_name(), "cannot start");
    }
    // Only now may DDS threads run its inline_when_idle callbacks: it is fully built.
    c.executor().allow_run_if_idle();
  }
}

void Container::start() {
  activate();
  for (size_t i = threads_.size(); i < components_.size(); ++i) {
    Component* c = components_[i].get();
    c->executor().set_spin_budget(context_.executor_spin());
    threads_.emplace_back([c] { c->executor().spin(); });
  }
}

void Container::stop() {
  for (auto& c : components_) c->executor().stop();
  for (auto& t : threads_) t.join();
  threads_.clear();
  for (auto it = components_.rbegin(); it != components_.rend(); ++it) (*it)->shutdown();
  while (!components_.empty()) components_.pop_back();
  activated_ = 0;
}

size_t Container::spin_some() {
  size_t n = 0;
  for (auto& c : components_) n += c->executor().spin_some();
  return n;
}

bool Container::spin_until(const std::function<bool()>& done, Duration timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    if (spin_some() == 0) {
      // Nothing ready: wait briefly on the first executor (others are polled next round).
      if (components_.empty()) std::this_thread::sleep_for(1ms);
      else components_.front()->executor().spin_once(1ms);
    }
  }
  return true;
}

Component* Container::find(const std::string& instance) const {
  for (const auto& c : components_) {
    if (c->name() == instance) return c.get();
  }
  return nullptr;
}

std::string describe_registered_components(Context& context) {
  std::ostringstream out;
  for (const auto& type : ComponentRegistry::instance().names()) {
    ComponentContext ctx{context, type, type, {}, true};
    out << type << "\n";
    try {
      std::unique_ptr<Component> c = (*ComponentRegistry::instance().find(type))(ctx);
      for (const auto& d : c->parameters().descriptors()) {
        out << "  " << d.name << " (" << to_string(d.type) << ", default "
            << to_yaml(*c->parameters().get(d.name));
        if (d.options.min || d.options.max) {
          out << ", range [" << (d.options.min ? std::to_string(*d.options.min) : "-inf") << ", "
              << (d.options.max ? std::to_string(*d.options.max) : "inf") << "]";
        }
        if (!d.options.choices.empty()) {
          out << ", one of";
          for (const auto& choice : d.options.choices) out << " " << choice;
        }
        if (d.options.file) out << ", file";
        if (!d.options.read_only) out << ", dynamic";
        out << "): " << d.description << "\n";
      }
    } catch (const std::exception& e) {
      out << "  (parameters unavailable: " << e.what() << ")\n";
    }
  }
  return out.str();
}

std::vector<DeclaredEndpoint> declared_endpoints(Context& context, const std::string& type,
                                                 const std::string& instance,
                                                 const ParameterOverrides& overrides) {
  const ComponentFactory* factory = ComponentRegistry::instance().find(type);
  if (factory == nullptr) {
    std::string hint;
    for (const auto& n : ComponentRegistry::instance().closest(type)) hint += " " + n;
    throw ConfigError("unknown component '" + type + "'" +
                      (hint.empty() ? std::string() : " (did you mean:" + hint + "?)"));
  }
  ComponentContext ctx{context, instance, type, {}, false, true};
  if (auto it = overrides.find(instance); it != overrides.end()) ctx.overrides = it->second;
  try {
    const std::unique_ptr<Component> component = (*factory)(ctx);
    component->parameters().check_all_overrides_used();  // a typo is an error, as in add()
    return component->declared_endpoints();
  } catch (...) {
    rethrow_as_config_error(instance, type, "listing");
  }
}

}  // namespace harc
