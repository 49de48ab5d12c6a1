#pragma once
// Finding and loading component plugins (<dir>/<name>.so on component_plugin_path()).
// Internal to the registry.

#include <string>
#include <vector>

namespace harc::detail {

/// The first <dir>/<name>.so on the plugin path, "" when there is none.
std::string find_component_plugin(const std::string& name);
/// Component names of every plugin on the path (file names without .so).
std::vector<std::string> list_component_plugins();
/// dlopen()s `file` for good. Throws ConfigError naming the file and dlerror(), or when the
/// file lacks the harc plugin mark of this build's ABI.
void load_component_plugin(const std::string& file);

}  // namespace harc::detail
