#pragma once
// The scene description: what the XML says, element by element, with the source position of
// every element and attribute, before anything is built. Overrides (`--set`) and includes act on
// this tree; the SceneBuilder turns it into components.
#include "core/SourceLocation.h"

#include <string>
#include <vector>

namespace soro {

struct AttributeDesc {
    std::string name;
    std::string value;
    SourceLocation location;  // of the attribute name
};

struct ElementDesc {
    std::string tag;  // "Node", "Include", or a component class name
    SourceLocation location;  // of the '<' that opens the element
    std::vector<AttributeDesc> attributes;
    std::vector<ElementDesc> children;

    const AttributeDesc* findAttribute(const std::string& name) const;
    AttributeDesc* updAttribute(const std::string& name);
    // The element's `name` attribute, or "" when it has none.
    std::string name() const;
    // Set (or add) an attribute value.
    void setAttribute(const std::string& name, const std::string& value, const SourceLocation& where);
};

}  // namespace soro
