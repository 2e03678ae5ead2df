#include "core/Registry.h"

#include <stdexcept>

namespace soro {

void Registry::addFactory(const std::string& name, const std::string& summary,
                          std::function<std::unique_ptr<Component>()> create) {
    if (summary.empty()) throw std::logic_error("Registry: component '" + name + "' has no summary");
    if (components_.count(name) || aliases_.count(name))
        throw std::runtime_error("component '" + name + "' is registered twice (by module '" +
                                 (components_.count(name) ? components_.at(name).module : "alias") + "' and by '" +
                                 module_ + "')");
    components_[name] = ComponentInfo{name, summary, module_, std::move(create)};
}

void Registry::addAlias(const std::string& alias, const std::string& name) {
    if (!components_.count(name)) throw std::logic_error("Registry: alias '" + alias + "' of unknown '" + name + "'");
    if (components_.count(alias) || aliases_.count(alias))
        throw std::runtime_error("component name '" + alias + "' is registered twice");
    aliases_[alias] = name;
}

const ComponentInfo* Registry::find(const std::string& name) const {
    auto alias = aliases_.find(name);
    auto it = components_.find(alias != aliases_.end() ? alias->second : name);
    return it == components_.end() ? nullptr : &it->second;
}

std::vector<std::string> Registry::getNames() const {
    std::vector<std::string> names;
    for (const auto& [name, info] : components_) names.push_back(name);
    for (const auto& [alias, name] : aliases_) names.push_back(alias);
    return names;
}

std::vector<const ComponentInfo*> Registry::getComponents() const {
    std::vector<const ComponentInfo*> infos;
    for (const auto& [name, info] : components_) infos.push_back(&info);
    return infos;
}

}  // namespace soro
