#include <harc/base/check.hpp>
#include <harc/runtime/registry.hpp>

#include "plugin_loader.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace harc {
namespace {

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      cur[j] =
          std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    }
    prev.swap(cur);
  }
  return prev[b.size()];
}

}  // namespace

ComponentRegistry& ComponentRegistry::instance() {
  static ComponentRegistry registry;
  return registry;
}

bool ComponentRegistry::add(const std::string& name, ComponentFactory factory) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!factories_.emplace(name, std::move(factory)).second) {
    std::fprintf(stderr, "harc: component name '%s' registered twice\n", name.c_str());
    std::abort();
  }
  return true;
}

const ComponentFactory* ComponentRegistry::lookup(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = factories_.find(name);
  // std::map nodes are stable: the pointer outlives the lock.
  return it == factories_.end() ? nullptr : &it->second;
}

const ComponentFactory* ComponentRegistry::find(const std::string& name) {
  if (const ComponentFactory* f = lookup(name)) return f;
  std::lock_guard<std::mutex> load(load_mutex_);
  if (const ComponentFactory* f = lookup(name)) return f;  // loaded meanwhile
  const std::string file = detail::find_component_plugin(name);
  if (file.empty()) return nullptr;
  detail::load_component_plugin(file);  // its static initialiser calls add()
  const ComponentFactory* f = lookup(name);
  if (f == nullptr)
    throw ConfigError(file + ": loaded, but it registers no component named '" + name + "'");
  return f;
}

bool ComponentRegistry::known(const std::string& name) const {
  return lookup(name) != nullptr || !detail::find_component_plugin(name).empty();
}

std::vector<std::string> ComponentRegistry::names() const {
  std::vector<std::string> out = detail::list_component_plugins();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [name, f] : factories_) out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::string> ComponentRegistry::closest(const std::string& name, size_t max) const {
  std::vector<std::pair<size_t, std::string>> scored;
  for (const auto& n : names()) scored.emplace_back(edit_distance(name, n), n);
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (const auto& [d, n] : scored) {
    if (out.size() >= max || d > std::max<size_t>(3, name.size() / 2)) break;
    out.push_back(n);
  }
  return out;
}

}  // namespace harc
