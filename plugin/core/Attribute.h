#pragma once
// Attributes: declared once per component, as members,
//
//     Attr<double> mass{this, "mass", 1.0, "kg", "Mass of the body", Check().positive()};
//
// That single declaration gives the XML name, the type, the default, the unit, the help text
// and the checks; the scene reader, `soro components`, docs/components.md and `--set` all read it.
// Values are parsed from text; a text starting with '@' is a link (see Link below and
// docs/scene-format.md): for a value attribute it is a data link `@path/component.attribute`
// whose value is copied from the other component's attribute once that one is initialised.
#include "core/SourceLocation.h"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace soro {

class Base;
class Component;

using Vec3 = Eigen::Vector3d;

enum class AttrKind { Bool, Int, Real, String, Vec3, RealList, IndexList, Vec3List, StringList, Link };

// Checks applied to every value an attribute receives (literal or linked).
struct Check {
    std::optional<double> min, max;  // scalars and each list entry
    bool minExclusive = false, maxExclusive = false;
    bool isRequired = false;
    bool isOutput = false;             // computed by the component in init(); a scene cannot set it
    std::vector<std::string> choices;  // strings: allowed values
    std::vector<int> counts;           // lists: allowed numbers of entries (empty: any)

    Check& positive() { min = 0.0; minExclusive = true; return *this; }
    Check& nonNegative() { min = 0.0; minExclusive = false; return *this; }
    Check& atLeast(double v) { min = v; minExclusive = false; return *this; }
    Check& range(double lo, double hi) { min = lo; max = hi; minExclusive = false; return *this; }
    Check& below(double hi) { max = hi; return *this; }  // inclusive upper bound
    Check& lessThan(double hi) { max = hi; maxExclusive = true; return *this; }
    Check& required() { isRequired = true; return *this; }
    Check& output() { isOutput = true; return *this; }
    Check& oneOf(std::vector<std::string> values) { choices = std::move(values); return *this; }
    Check& count(std::vector<int> allowed) { counts = std::move(allowed); return *this; }
};

// Thrown by parsing and checks; the caller adds file, line, component and attribute.
struct ValueError {
    std::string message;  // e.g. "expected 3 numbers, got 2"
};

class AttributeBase {
public:
    AttributeBase(Base* owner, std::string name, AttrKind kind, std::string unit, std::string help, Check check);
    AttributeBase(const AttributeBase&) = delete;
    AttributeBase& operator=(const AttributeBase&) = delete;
    virtual ~AttributeBase() = default;

    const std::string& getName() const { return name_; }
    AttrKind getKind() const { return kind_; }
    const std::string& getUnit() const { return unit_; }
    const std::string& getHelp() const { return help_; }
    const Check& getCheck() const { return check_; }
    // Human-readable type: "real", "vec3", "list of vec3", "link to RigidBody", ...
    virtual std::string getTypeName() const;
    virtual std::string getDefaultText() const = 0;
    virtual std::string getValueText() const = 0;

    // Parse and check a literal value; throws ValueError.
    virtual void parse(const std::string& text) = 0;
    // Copy the value of a data-link source of the same kind, then check it; throws ValueError.
    virtual void copyFrom(const AttributeBase& source) = 0;

    // Whether the scene gave a value (literal or link), and where.
    bool isSet() const { return isSet_; }
    const SourceLocation& getLocation() const { return location_; }
    void markSet(const SourceLocation& where) { isSet_ = true; location_ = where; }
    // The link text ("@...") when the value is a link, else "".
    const std::string& getLinkText() const { return linkText_; }
    void setLinkText(const std::string& text) { linkText_ = text; }

protected:
    void checkNumber(double v) const;
    void checkCount(size_t n) const;
    void checkChoice(const std::string& v) const;

private:
    std::string name_;
    AttrKind kind_;
    std::string unit_, help_;
    Check check_;
    bool isSet_ = false;
    SourceLocation location_;
    std::string linkText_;
};

// Per-type parsing and formatting.
template <class T> struct AttrTraits;
template <> struct AttrTraits<bool> { static constexpr AttrKind kind = AttrKind::Bool; };
template <> struct AttrTraits<int> { static constexpr AttrKind kind = AttrKind::Int; };
template <> struct AttrTraits<double> { static constexpr AttrKind kind = AttrKind::Real; };
template <> struct AttrTraits<std::string> { static constexpr AttrKind kind = AttrKind::String; };
template <> struct AttrTraits<Vec3> { static constexpr AttrKind kind = AttrKind::Vec3; };
template <> struct AttrTraits<std::vector<double>> { static constexpr AttrKind kind = AttrKind::RealList; };
template <> struct AttrTraits<std::vector<int>> { static constexpr AttrKind kind = AttrKind::IndexList; };
template <> struct AttrTraits<std::vector<Vec3>> { static constexpr AttrKind kind = AttrKind::Vec3List; };
template <> struct AttrTraits<std::vector<std::string>> { static constexpr AttrKind kind = AttrKind::StringList; };

// Text <-> value; parseValue throws ValueError naming what was expected.
void parseValue(const std::string& text, bool& out);
void parseValue(const std::string& text, int& out);
void parseValue(const std::string& text, double& out);
void parseValue(const std::string& text, std::string& out);
void parseValue(const std::string& text, Vec3& out);
void parseValue(const std::string& text, std::vector<double>& out);
void parseValue(const std::string& text, std::vector<int>& out);
void parseValue(const std::string& text, std::vector<Vec3>& out);
void parseValue(const std::string& text, std::vector<std::string>& out);
std::string formatValue(bool v);
std::string formatValue(int v);
std::string formatValue(double v);
std::string formatValue(const std::string& v);
std::string formatValue(const Vec3& v);
std::string formatValue(const std::vector<double>& v);
std::string formatValue(const std::vector<int>& v);
std::string formatValue(const std::vector<Vec3>& v);
std::string formatValue(const std::vector<std::string>& v);

template <class T>
class Attr : public AttributeBase {
public:
    Attr(Base* owner, const char* name, T defaultValue, const char* unit, const char* help, Check check = {})
        : AttributeBase(owner, name, AttrTraits<T>::kind, unit, help, std::move(check)),
          default_(defaultValue), value_(std::move(defaultValue)) {}

    const T& get() const { return value_; }
    const T& operator()() const { return value_; }
    // For components that compute an output attribute in init() (e.g. a loader's positions).
    void set(T v) { value_ = std::move(v); }

    std::string getDefaultText() const override { return formatValue(default_); }
    std::string getValueText() const override { return formatValue(value_); }
    void parse(const std::string& text) override {
        T parsed;
        parseValue(text, parsed);
        checkValue(parsed);
        value_ = std::move(parsed);
    }
    void copyFrom(const AttributeBase& source) override {
        const auto& typed = static_cast<const Attr<T>&>(source);  // kinds checked by the caller
        checkValue(typed.get());
        value_ = typed.get();
    }

private:
    void checkValue(const T& v) const {
        if constexpr (std::is_same_v<T, int> || std::is_same_v<T, double>) {
            checkNumber(static_cast<double>(v));
        } else if constexpr (std::is_same_v<T, std::string>) {
            checkChoice(v);
        } else if constexpr (std::is_same_v<T, std::vector<double>> || std::is_same_v<T, std::vector<int>>) {
            checkCount(v.size());
            for (auto x : v) checkNumber(static_cast<double>(x));
        } else if constexpr (std::is_same_v<T, std::vector<Vec3>> || std::is_same_v<T, std::vector<std::string>>) {
            checkCount(v.size());
        }
    }

    T default_;
    T value_;
};

// A link to another component: `@name` (this node, then its ancestors), `@../sub/name`,
// `@/absolute/path/name`. The target must be a T.
class LinkBase : public AttributeBase {
public:
    LinkBase(Base* owner, const char* name, const char* targetType, const char* help, Check check);
    std::string getTypeName() const override { return "link to " + targetType_; }
    std::string getDefaultText() const override { return ""; }
    std::string getValueText() const override { return getLinkText(); }
    void parse(const std::string& text) override;  // only links are accepted
    void copyFrom(const AttributeBase&) override;  // links are not data
    const std::string& getTargetType() const { return targetType_; }
    // Sets the target; returns false when it has the wrong type.
    virtual bool bind(Component* target) = 0;
    virtual Component* getTargetComponent() const = 0;

private:
    std::string targetType_;
};

template <class T>
class Link : public LinkBase {
public:
    Link(Base* owner, const char* name, const char* targetType, const char* help, Check check = {})
        : LinkBase(owner, name, targetType, help, std::move(check)) {}
    // nullptr when the link was not given.
    T* get() const { return target_; }
    T* operator->() const { return target_; }
    bool bind(Component* target) override;
    Component* getTargetComponent() const override;

private:
    T* target_ = nullptr;
};

}  // namespace soro
