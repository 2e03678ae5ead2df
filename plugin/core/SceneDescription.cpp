#include "core/SceneDescription.h"

namespace soro {

const AttributeDesc* ElementDesc::findAttribute(const std::string& name) const {
    for (const auto& a : attributes)
        if (a.name == name) return &a;
    return nullptr;
}

AttributeDesc* ElementDesc::updAttribute(const std::string& name) {
    for (auto& a : attributes)
        if (a.name == name) return &a;
    return nullptr;
}

std::string ElementDesc::name() const {
    const AttributeDesc* a = findAttribute("name");
    return a ? a->value : std::string();
}

void ElementDesc::setAttribute(const std::string& name, const std::string& value, const SourceLocation& where) {
    if (AttributeDesc* a = updAttribute(name)) {
        a->value = value;
        a->location = where;
    } else {
        attributes.push_back({name, value, where});
    }
}

}  // namespace soro
