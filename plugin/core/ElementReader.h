#pragma once
// Reading the attributes of an XML element that is not a component (a scene's <Set>, the elements
// of a sweep file): each attribute named once in the constructor's list, anything else an error
// at its file:line:col with a suggestion, and typed reads whose errors name the element, the
// attribute and the text found.
#include "core/SceneDescription.h"

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace soro {

class ElementReader {
public:
    // Throws SceneError at the first attribute not in `known`.
    ElementReader(const ElementDesc& element, std::vector<std::string> known);

    const AttributeDesc* find(const std::string& name) const { return element_.findAttribute(name); }
    std::string text(const std::string& name, const std::string& fallback = "") const;
    // The attribute, which must be there (its value may be empty).
    const AttributeDesc& given(const std::string& name) const;
    // The attribute's value, which must be there and not empty.
    std::string required(const std::string& name) const;
    std::optional<double> number(const std::string& name) const;
    long integer(const std::string& name, long fallback, long least, long most = std::numeric_limits<int>::max()) const;
    double positive(const std::string& name, double fallback) const;
    // The attribute's location, or the element's when it is not given.
    SourceLocation where(const std::string& name) const;

    // A finite number (surrounding blanks allowed), or nothing.
    static std::optional<double> parseNumber(const std::string& text);
    static std::string join(const std::vector<std::string>& names);

private:
    const ElementDesc& element_;
    std::vector<std::string> known_;
    std::string prefix() const { return "<" + element_.tag + ">: "; }
};

}  // namespace soro
