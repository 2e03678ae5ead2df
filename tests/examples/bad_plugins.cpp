// Deliberately broken plugins for the plugin-loading tests; one source, three libraries,
// selected by BAD_PLUGIN_KIND.
#include "core/Registry.h"

#include <stdexcept>

#define EXPORT extern "C" __attribute__((visibility("default")))

#if BAD_PLUGIN_KIND == 1
// Built against "another soro version".
EXPORT const char* soro_plugin_abi() { return "soro-0.0"; }
EXPORT void soro_plugin_register(soro::Registry&) {}
#elif BAD_PLUGIN_KIND == 2
// Right version, but no registration function.
#include "core/Version.h"
EXPORT const char* soro_plugin_abi() { return SORO_PLUGIN_ABI; }
#elif BAD_PLUGIN_KIND == 3
// A registration that throws.
#include "core/Version.h"
EXPORT const char* soro_plugin_abi() { return SORO_PLUGIN_ABI; }
EXPORT void soro_plugin_register(soro::Registry&) { throw std::runtime_error("database of widgets unavailable"); }
#endif
