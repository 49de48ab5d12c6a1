// Linked into every component plugin (lib/harc/<name>.so) with the component's objects:
// the loader refuses a shared object without this mark, or with another plugin ABI.
#include <harc/runtime/registry.hpp>

extern "C" __attribute__((visibility("default"))) const char harc_component_plugin_abi[] =
    HARC_COMPONENT_PLUGIN_ABI;
