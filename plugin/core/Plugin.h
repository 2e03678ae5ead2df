#pragma once
// Plugins: shared libraries that add components to a scene's registry.
//
// A plugin defines its registration function and declares itself with one macro:
//
//     #include "core/Plugin.h"
//     static void registerMyComponents(soro::Registry& registry) {
//         registry.add<MyController>("MyController", "What it does, in one line");
//     }
//     SORO_PLUGIN(registerMyComponents)
//
// A scene loads it with <RequiredPlugin name="my_plugin" path="..."/>; soro refuses a library
// built against another soro version (SORO_PLUGIN_ABI), one without these entry points, and
// a registration that throws. Libraries load only from the paths the scene or the command line
// (--plugin-path) name, never from the system's search path.
#include "core/Registry.h"
#include "core/Version.h"

#include <memory>

#define SORO_PLUGIN(registerFunction)                                                                  \
    extern "C" __attribute__((visibility("default"))) const char* soro_plugin_abi() { return SORO_PLUGIN_ABI; } \
    extern "C" __attribute__((visibility("default"))) void soro_plugin_register(soro::Registry& registry) {   \
        registerFunction(registry);                                                                     \
    }

namespace soro {

// An open plugin library; closed when the last scene using it goes away.
class PluginLibrary {
public:
    PluginLibrary(void* handle, std::string path) : handle_(handle), path_(std::move(path)) {}
    PluginLibrary(const PluginLibrary&) = delete;
    PluginLibrary& operator=(const PluginLibrary&) = delete;
    ~PluginLibrary();
    const std::string& getPath() const { return path_; }

private:
    void* handle_;
    std::string path_;
};

// Opens the library at `path` and runs its registration into `registry` under module `name`.
// Throws SceneError located at `where` for every failure.
std::shared_ptr<PluginLibrary> loadPlugin(const std::string& path, const std::string& name, Registry& registry,
                                          const SourceLocation& where);

}  // namespace soro
