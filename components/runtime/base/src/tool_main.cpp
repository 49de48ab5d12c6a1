#include <harc/base/error.hpp>
#include <harc/base/tool_main.hpp>

#include <exception>
#include <iostream>

namespace harc {

int run_tool(const std::string& tool, const std::string& usage, const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::cerr << tool << ": " << e.what() << "\n";
    if (dynamic_cast<const UsageError*>(&e) != nullptr) std::cerr << usage;
    return exit_status_for(e);
  }
}

}  // namespace harc
