#pragma once
// Runs components in one process. `harc run` is a Container; so are integration tests.
//
// Lifecycle: add() constructs components (declaring parameters; an unknown component,
// unknown parameter, wrong type or out-of-range value is a ConfigError), activate() calls
// every on_activate(), then either start() gives each component its own executor thread or
// the caller drives them with spin_some() / spin_until(). stop() (or the destructor) stops the
// executors, then deletes components in reverse order of creation.

#include <harc/runtime/component.hpp>

#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace harc {

class Container {
 public:
  explicit Container(Context& context, ParameterOverrides overrides = {});
  ~Container();
  Container(const Container&) = delete;
  Container& operator=(const Container&) = delete;

  /// Constructs a registered component. `instance` defaults to `type`. Throws ConfigError for
  /// an unknown type (naming the closest registered ones), a duplicate instance name, or a
  /// parameter error; the component is not added then.
  Component& add(const std::string& type, const std::string& instance = "");
  /// Constructs an unregistered component class (tests).
  template <class C, class... Args>
  C& add_as(const std::string& instance, Args&&... args) {
    ComponentContext ctx = make_context(instance, instance);
    auto component = std::make_unique<C>(ctx, std::forward<Args>(args)...);
    C& ref = *component;
    adopt(std::move(component));
    return ref;
  }

  /// Calls on_activate() on every component not yet activated (in order of creation).
  void activate();
  /// One thread per component running its executor. Calls activate() first.
  void start();
  /// Stops the threads (if started) and shuts every component down. Idempotent.
  void stop();

  /// Runs ready work of every component on the calling thread (do not mix with start()).
  size_t spin_some();
  /// spin_some() until `done` returns true or `timeout` (steady time) passes; true if done.
  bool spin_until(const std::function<bool()>& done, Duration timeout);

  const std::vector<std::unique_ptr<Component>>& components() const { return components_; }
  Component* find(const std::string& instance) const;
  Context& context() { return context_; }

 private:
  ComponentContext make_context(const std::string& type, const std::string& instance);
  void adopt(std::unique_ptr<Component> component);

  Context& context_;
  ParameterOverrides overrides_;
  std::vector<std::unique_ptr<Component>> components_;
  size_t activated_ = 0;
  std::vector<std::thread> threads_;
};

/// One line describing each registered component and its parameters (`harc run --list`):
/// each is constructed in listing mode on `context`.
std::string describe_registered_components(Context& context);

/// The topics component `type` declares as instance `instance` with `overrides` (a
/// parameter may rename a topic): it is constructed with ComponentContext::declare_only on
/// `context` (its files loaded, its endpoints inert, never activated), so it opens nothing. @throws
/// ConfigError for an unknown type or a parameter error.
std::vector<DeclaredEndpoint> declared_endpoints(Context& context, const std::string& type,
                                                 const std::string& instance,
                                                 const ParameterOverrides& overrides);

}  // namespace harc
