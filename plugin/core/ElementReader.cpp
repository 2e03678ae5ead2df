#include "core/ElementReader.h"

#include "core/Diagnostics.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace soro {

ElementReader::ElementReader(const ElementDesc& element, std::vector<std::string> known) : element_(element), known_(std::move(known)) {
    for (const AttributeDesc& a : element.attributes)
        if (std::find(known_.begin(), known_.end(), a.name) == known_.end())
            throw SceneError(a.location, prefix() + "unknown attribute '" + a.name + "'" + didYouMean(a.name, known_) + " (attributes: " +
                                             join(known_) + ")");
}

std::string ElementReader::text(const std::string& name, const std::string& fallback) const {
    const AttributeDesc* a = find(name);
    return a ? a->value : fallback;
}

const AttributeDesc& ElementReader::given(const std::string& name) const {
    const AttributeDesc* a = find(name);
    if (!a) throw SceneError(element_.location, prefix() + "missing required attribute '" + name + "'");
    return *a;
}

std::string ElementReader::required(const std::string& name) const {
    const AttributeDesc& a = given(name);
    if (a.value.empty()) throw SceneError(element_.location, prefix() + "missing required attribute '" + name + "'");
    return a.value;
}

std::optional<double> ElementReader::number(const std::string& name) const {
    const AttributeDesc* a = find(name);
    if (!a) return std::nullopt;
    std::optional<double> v = parseNumber(a->value);
    if (!v) throw SceneError(a->location, prefix() + "attribute '" + name + "': expected a number, got '" + a->value + "'");
    return v;
}

long ElementReader::integer(const std::string& name, long fallback, long least, long most) const {
    const AttributeDesc* a = find(name);
    if (!a) return fallback;
    long v = 0;
    auto [end, ec] = std::from_chars(a->value.data(), a->value.data() + a->value.size(), v);
    if (ec != std::errc() || end != a->value.data() + a->value.size())
        throw SceneError(a->location, prefix() + "attribute '" + name + "': expected an integer, got '" + a->value + "'");
    if (v < least)
        throw SceneError(a->location, prefix() + "attribute '" + name + "': must be at least " + std::to_string(least) + ", got " + a->value);
    if (v > most)
        throw SceneError(a->location, prefix() + "attribute '" + name + "': must be at most " + std::to_string(most) + ", got " + a->value);
    return v;
}

double ElementReader::positive(const std::string& name, double fallback) const {
    std::optional<double> v = number(name);
    if (v && !(*v > 0)) throw SceneError(find(name)->location, prefix() + "attribute '" + name + "': must be > 0, got " + find(name)->value);
    return v.value_or(fallback);
}

SourceLocation ElementReader::where(const std::string& name) const {
    const AttributeDesc* a = find(name);
    return a ? a->location : element_.location;
}

std::optional<double> ElementReader::parseNumber(const std::string& text) {
    size_t b = text.find_first_not_of(" \t\n");
    size_t e = text.find_last_not_of(" \t\n");
    if (b == std::string::npos) return std::nullopt;
    double v = 0;
    auto [end, ec] = std::from_chars(text.data() + b, text.data() + e + 1, v);
    if (ec != std::errc() || end != text.data() + e + 1 || !std::isfinite(v)) return std::nullopt;
    return v;
}

std::string ElementReader::join(const std::vector<std::string>& names) {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
}

}  // namespace soro
