#include "core/Attribute.h"

#include "core/Component.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace soro {

AttributeBase::AttributeBase(Base* owner, std::string name, AttrKind kind, std::string unit, std::string help, Check check)
    : name_(std::move(name)), kind_(kind), unit_(std::move(unit)), help_(std::move(help)), check_(std::move(check)) {
    owner->addAttribute(this);
}

std::string AttributeBase::getTypeName() const {
    switch (kind_) {
        case AttrKind::Bool: return "bool";
        case AttrKind::Int: return "int";
        case AttrKind::Real: return "real";
        case AttrKind::String: return check_.choices.empty() ? "string" : "choice";
        case AttrKind::Vec3: return "vec3";
        case AttrKind::RealList: return "list of real";
        case AttrKind::IndexList: return "list of index";
        case AttrKind::Vec3List: return "list of vec3";
        case AttrKind::StringList: return "list of string";
        case AttrKind::Link: return "link";
    }
    return "?";
}

void AttributeBase::checkNumber(double v) const {
    auto fmt = [](double x) { return formatValue(x); };
    if (check_.min) {
        bool bad = check_.minExclusive ? !(v > *check_.min) : !(v >= *check_.min);
        if (bad)
            throw ValueError{"expected a value " + std::string(check_.minExclusive ? "> " : ">= ") + fmt(*check_.min) +
                             ", got " + fmt(v)};
    }
    if (check_.max) {
        bool bad = check_.maxExclusive ? !(v < *check_.max) : !(v <= *check_.max);
        if (bad)
            throw ValueError{"expected a value " + std::string(check_.maxExclusive ? "< " : "<= ") + fmt(*check_.max) +
                             ", got " + fmt(v)};
    }
}

void AttributeBase::checkCount(size_t n) const {
    if (check_.counts.empty()) return;
    for (int c : check_.counts)
        if (static_cast<size_t>(c) == n) return;
    std::string allowed;
    for (size_t i = 0; i < check_.counts.size(); ++i)
        allowed += (i ? " or " : "") + std::to_string(check_.counts[i]);
    throw ValueError{"expected " + allowed + " values, got " + std::to_string(n)};
}

void AttributeBase::checkChoice(const std::string& v) const {
    if (check_.choices.empty()) return;
    for (const auto& c : check_.choices)
        if (c == v) return;
    std::string allowed;
    for (size_t i = 0; i < check_.choices.size(); ++i) allowed += (i ? ", " : "") + check_.choices[i];
    throw ValueError{"expected one of " + allowed + ", got '" + v + "'" + didYouMean(v, check_.choices)};
}

// ---- parsing ----

namespace {

std::vector<std::string> splitWords(const std::string& text) {
    std::vector<std::string> words;
    std::istringstream in(text);
    std::string w;
    while (in >> w) words.push_back(w);
    return words;
}

// A whole word as a finite real; throws ValueError otherwise.
double parseReal(const std::string& word) {
    const char* begin = word.c_str();
    char* end = nullptr;
    errno = 0;
    double v = std::strtod(begin, &end);
    if (end == begin || *end != '\0') throw ValueError{"expected a number, got '" + word + "'"};
    if (!std::isfinite(v) || errno == ERANGE) throw ValueError{"expected a finite number, got '" + word + "'"};
    return v;
}

long parseInteger(const std::string& word) {
    const char* begin = word.c_str();
    char* end = nullptr;
    errno = 0;
    long v = std::strtol(begin, &end, 10);
    if (end == begin || *end != '\0') throw ValueError{"expected an integer, got '" + word + "'"};
    if (errno == ERANGE || v > 2147483647L || v < -2147483647L) throw ValueError{"integer out of range: '" + word + "'"};
    return v;
}

std::string countText(size_t n, const char* what) {
    return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

}  // namespace

void parseValue(const std::string& text, bool& out) {
    auto words = splitWords(text);
    if (words.size() == 1) {
        const std::string& w = words[0];
        if (w == "true" || w == "1") { out = true; return; }
        if (w == "false" || w == "0") { out = false; return; }
    }
    throw ValueError{"expected true, false, 1 or 0, got '" + text + "'"};
}

void parseValue(const std::string& text, int& out) {
    auto words = splitWords(text);
    if (words.size() != 1) throw ValueError{"expected 1 integer, got " + std::to_string(words.size()) + " values"};
    out = static_cast<int>(parseInteger(words[0]));
}

void parseValue(const std::string& text, double& out) {
    auto words = splitWords(text);
    if (words.size() != 1) throw ValueError{"expected 1 number, got " + std::to_string(words.size()) + " values"};
    out = parseReal(words[0]);
}

void parseValue(const std::string& text, std::string& out) { out = text; }

void parseValue(const std::string& text, Vec3& out) {
    auto words = splitWords(text);
    if (words.size() != 3) throw ValueError{"expected 3 numbers, got " + std::to_string(words.size())};
    for (int i = 0; i < 3; ++i) out[i] = parseReal(words[i]);
}

void parseValue(const std::string& text, std::vector<double>& out) {
    out.clear();
    for (const auto& w : splitWords(text)) out.push_back(parseReal(w));
}

void parseValue(const std::string& text, std::vector<int>& out) {
    out.clear();
    for (const auto& w : splitWords(text)) {
        long v = parseInteger(w);
        if (v < 0) throw ValueError{"expected indices >= 0, got " + w};
        out.push_back(static_cast<int>(v));
    }
}

void parseValue(const std::string& text, std::vector<Vec3>& out) {
    auto words = splitWords(text);
    if (words.size() % 3 != 0)
        throw ValueError{"expected a multiple of 3 numbers (x y z per point), got " + countText(words.size(), "number")};
    out.clear();
    for (size_t i = 0; i < words.size(); i += 3)
        out.emplace_back(parseReal(words[i]), parseReal(words[i + 1]), parseReal(words[i + 2]));
}

void parseValue(const std::string& text, std::vector<std::string>& out) { out = splitWords(text); }

// ---- formatting (shortest text that reads back to the same double) ----

std::string formatValue(bool v) { return v ? "true" : "false"; }
std::string formatValue(int v) { return std::to_string(v); }
std::string formatValue(double v) {
    char buffer[32];
    for (int precision = 6; precision <= 17; ++precision) {
        std::snprintf(buffer, sizeof buffer, "%.*g", precision, v);
        if (std::strtod(buffer, nullptr) == v) break;
    }
    return buffer;
}
std::string formatValue(const std::string& v) { return v; }
std::string formatValue(const Vec3& v) {
    return formatValue(v[0]) + " " + formatValue(v[1]) + " " + formatValue(v[2]);
}
template <class List>
static std::string joinFormatted(const List& values) {
    std::string text;
    for (const auto& v : values) {
        if (!text.empty()) text += " ";
        text += formatValue(v);
    }
    return text;
}
std::string formatValue(const std::vector<double>& v) { return joinFormatted(v); }
std::string formatValue(const std::vector<int>& v) { return joinFormatted(v); }
std::string formatValue(const std::vector<Vec3>& v) { return joinFormatted(v); }
std::string formatValue(const std::vector<std::string>& v) { return joinFormatted(v); }

// ---- links ----

LinkBase::LinkBase(Base* owner, const char* name, const char* targetType, const char* help, Check check)
    : AttributeBase(owner, name, AttrKind::Link, "", help, std::move(check)), targetType_(targetType) {}

void LinkBase::parse(const std::string& text) {
    throw ValueError{"expected a link to a " + targetType_ + " ('@name' or '@path/name'), got '" + text + "'"};
}

void LinkBase::copyFrom(const AttributeBase&) {
    throw ValueError{"a link to a " + targetType_ + " cannot take a data value"};
}

}  // namespace soro
