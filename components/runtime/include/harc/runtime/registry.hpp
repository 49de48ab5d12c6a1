#pragma once
// Registration of components by name, so that `harc run walker_arbitration can_bridge` can
// instantiate them. HARC_REGISTER_COMPONENT(Class, "name") at the end of a component's .cpp.
// A component is either linked into the program (tests) or a plugin, <dir>/<name>.so on the
// plugin path, loaded the first time its name is asked for: a process maps the libraries of
// the components it runs and no others (libtorch costs the CAN bridge nothing).

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

/// The mark every plugin carries (tools/cmake/component_plugin.cpp); bumped when the
/// runtime's interface to components changes incompatibly.
#define HARC_COMPONENT_PLUGIN_ABI "harc-component-plugin-1"

namespace harc {

class Component;
struct ComponentContext;

using ComponentFactory = std::function<std::unique_ptr<Component>(ComponentContext&)>;

class ComponentRegistry {
 public:
  static ComponentRegistry& instance();
  /// Registers a factory; a second registration of the same name aborts (two components
  /// claiming one name is a build mistake). Returns true (for static initialisers).
  bool add(const std::string& name, ComponentFactory factory);
  /// The factory of `name`, loading its plugin first if it is not registered yet; nullptr
  /// when there is neither. Throws ConfigError when the plugin exists but cannot be loaded
  /// (a missing library, or not a harc plugin), naming the file and the loader's reason.
  const ComponentFactory* find(const std::string& name);
  /// Whether `name` is registered or has a plugin on the path (loads nothing).
  bool known(const std::string& name) const;
  /// Registered names and the names of the plugins on the path, sorted, without duplicates.
  std::vector<std::string> names() const;
  /// The known names closest to `name` (for "did you mean" messages).
  std::vector<std::string> closest(const std::string& name, size_t max = 3) const;

 private:
  const ComponentFactory* lookup(const std::string& name) const;

  mutable std::mutex mutex_;  // guards factories_ (plugins register while find() loads them)
  std::mutex load_mutex_;     // one plugin load at a time
  std::map<std::string, ComponentFactory> factories_;
};

/// Directories searched for component plugins, in order: those of $HARC_COMPONENT_PATH
/// (colon-separated), then <directory of the executable>/../lib/harc.
std::vector<std::string> component_plugin_path();

}  // namespace harc

#define HARC_REGISTER_COMPONENT_CAT2(a, b) a##b
#define HARC_REGISTER_COMPONENT_CAT(a, b) HARC_REGISTER_COMPONENT_CAT2(a, b)
#define HARC_REGISTER_COMPONENT(Class, Name)                                              \
  namespace {                                                                             \
  [[maybe_unused]] const bool HARC_REGISTER_COMPONENT_CAT(harc_registered_, __LINE__) =   \
      ::harc::ComponentRegistry::instance().add(                                          \
          Name, [](::harc::ComponentContext& ctx) -> std::unique_ptr<::harc::Component> { \
            return std::make_unique<Class>(ctx);                                          \
          });                                                                             \
  }
