#pragma once
// The registry maps XML element names to component factories. Each module has one function
// `registerXxxComponents(Registry&)` with one line per component; a plugin's registration
// function does the same. There is no global registry: each Scene owns its own.
#include "core/Component.h"

#include <functional>
#include <map>

namespace soro {

struct ComponentInfo {
    std::string name;     // element name in scenes
    std::string summary;  // one line for `soro components`
    std::string module;   // "multibody", "io", or the plugin's name
    std::function<std::unique_ptr<Component>()> create;
};

class Registry {
public:
    template <class T>
    void add(const std::string& name, const std::string& summary) {
        addFactory(name, summary, [] { return std::unique_ptr<Component>(new T()); });
    }
    void addFactory(const std::string& name, const std::string& summary, std::function<std::unique_ptr<Component>()> create);
    // Another element name for a registered component (e.g. SOFA's MeshVTKLoader for MeshLoader).
    void addAlias(const std::string& alias, const std::string& name);
    // Module name recorded with the components registered from now on.
    void setModule(const std::string& module) { module_ = module; }

    // nullptr when unknown (aliases resolve to their component).
    const ComponentInfo* find(const std::string& name) const;
    std::vector<std::string> getNames() const;  // sorted, aliases included
    std::vector<const ComponentInfo*> getComponents() const;  // sorted, no aliases

private:
    std::map<std::string, ComponentInfo> components_;
    std::map<std::string, std::string> aliases_;
    std::string module_ = "core";
};

// All components built into soro (every module's registration function).
void registerBuiltinComponents(Registry& registry);

}  // namespace soro
