#include "core/Plugin.h"

#include <dlfcn.h>

#include <filesystem>

namespace soro {

PluginLibrary::~PluginLibrary() {
    if (handle_) dlclose(handle_);
}

std::shared_ptr<PluginLibrary> loadPlugin(const std::string& path, const std::string& name, Registry& registry,
                                          const SourceLocation& where) {
    const std::string what = "RequiredPlugin '" + name + "': ";
    std::error_code ec;  // a name too long for the system is "not found", not an exception
    if (!std::filesystem::exists(path, ec)) throw SceneError(where, what + "plugin library not found: '" + path + "'");
    // An absolute path: dlopen must not search LD_LIBRARY_PATH or the system directories.
    std::string absolute = std::filesystem::absolute(path).string();
    void* handle = dlopen(absolute.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* why = dlerror();
        throw SceneError(where, what + "cannot load '" + path + "': " + (why ? why : "unknown error"));
    }
    auto library = std::make_shared<PluginLibrary>(handle, absolute);

    // The ABI stamp first: never call into a library built against another soro.
    using AbiFunction = const char* (*)();
    auto abi = reinterpret_cast<AbiFunction>(dlsym(handle, "soro_plugin_abi"));
    if (!abi)
        throw SceneError(where, what + "'" + path + "' is not a soro plugin (no soro_plugin_abi entry point; declare it with SORO_PLUGIN(...))");
    std::string builtFor = abi();
    if (builtFor != SORO_PLUGIN_ABI)
        throw SceneError(where, what + "'" + path + "' was built against " + builtFor + ", but this is " + SORO_PLUGIN_ABI +
                                    " (rebuild the plugin)");
    using RegisterFunction = void (*)(Registry&);
    auto registration = reinterpret_cast<RegisterFunction>(dlsym(handle, "soro_plugin_register"));
    if (!registration)
        throw SceneError(where, what + "'" + path + "' has no registration function (soro_plugin_register; declare it with SORO_PLUGIN(...))");

    // The registration runs in a scratch registry so that a failure leaves the scene's untouched.
    Registry scratch = registry;
    scratch.setModule(name);
    try {
        registration(scratch);
    } catch (const std::exception& e) {
        throw SceneError(where, what + "registration failed: " + e.what());
    } catch (...) {
        throw SceneError(where, what + "registration failed with an unknown exception");
    }
    registry = std::move(scratch);
    return library;
}

}  // namespace soro
