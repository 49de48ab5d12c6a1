#include "plugin_loader.hpp"

#include <harc/base/check.hpp>
#include <harc/runtime/registry.hpp>

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace harc {

std::vector<std::string> component_plugin_path() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("HARC_COMPONENT_PATH"); env != nullptr) {
    std::string list = env;
    for (size_t start = 0; start <= list.size();) {
      const size_t colon = std::min(list.find(':', start), list.size());
      if (colon > start) dirs.push_back(list.substr(start, colon - start));
      start = colon + 1;
    }
  }
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back((exe.parent_path().parent_path() / "lib" / "harc").string());
  return dirs;
}

namespace detail {

std::string find_component_plugin(const std::string& name) {
  // A name is a file name, never a path.
  if (name.empty() || name.find('/') != std::string::npos || name[0] == '.') return "";
  for (const auto& dir : component_plugin_path()) {
    const std::string file = dir + "/" + name + ".so";
    if (::access(file.c_str(), R_OK) == 0) return file;
  }
  return "";
}

std::vector<std::string> list_component_plugins() {
  std::vector<std::string> out;
  for (const auto& dir : component_plugin_path()) {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      if (entry.path().extension() == ".so") out.push_back(entry.path().stem().string());
    }
  }
  return out;
}

void load_component_plugin(const std::string& file) {
  // RTLD_LOCAL: two plugins may carry their own copies of one static library.
  void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = ::dlerror();
    throw ConfigError("cannot load component plugin " + file + ": " +
                      (why ? why : "unknown dlopen error"));
  }
  const auto* abi = static_cast<const char*>(::dlsym(handle, "harc_component_plugin_abi"));
  if (abi == nullptr || std::strcmp(abi, HARC_COMPONENT_PLUGIN_ABI) != 0) {
    // Its initialisers have run; a foreign .so that registered something is still refused.
    throw ConfigError(file + ": not a harc component plugin of this build (expected mark '" +
                      std::string(HARC_COMPONENT_PLUGIN_ABI) + "', found " +
                      (abi ? "'" + std::string(abi) + "'" : std::string("none")) + ")");
  }
  // Never dlclose()d: the component's code and its static registrations stay for the
  // lifetime of the process.
}

}  // namespace detail
}  // namespace harc
