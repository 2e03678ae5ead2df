#pragma once
// Components and nodes of the scene graph.
//
// A Component is a model element (a body, a joint, a force field, a solver, an output...). Its
// parameters are attributes declared once as members (core/Attribute.h). Once the scene is built
// a component is read-only: everything that changes during a run lives in the Simbody State or
// in the per-run SampleTask the component creates (solver workspaces, open output files).
//
// Build phases, called by the Scene in this order:
//   1. attributes parsed from XML, links bound, data links copied in dependency order;
//   2. init(): cross-attribute checks and derived model data (e.g. a loader reads its file);
//   3. addToSystem(): create Simbody elements and state variables, keep their indices;
//   4. initializeState(): set this component's part of the initial State;
//   5. per run: makeSampleTask() gives the object called at every sample.
#include "core/Attribute.h"
#include "core/Diagnostics.h"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace SimTK {
class State;
}

namespace soro {

class Node;
class Scene;
class SystemBuilder;
class SampleTask;
struct RunContext;

// What components and nodes share: a name, attributes, a source location.
class Base {
public:
    Base() = default;
    Base(const Base&) = delete;
    Base& operator=(const Base&) = delete;
    virtual ~Base() = default;

    const std::vector<AttributeBase*>& getAttributes() const { return attributes_; }
    AttributeBase* findAttribute(const std::string& attributeName) const;
    std::vector<std::string> getAttributeNames() const;
    void addAttribute(AttributeBase* attribute) { attributes_.push_back(attribute); }

    const std::string& getName() const { return name.get(); }
    const SourceLocation& getLocation() const { return location_; }
    void setLocation(const SourceLocation& where) { location_ = where; }

private:
    std::vector<AttributeBase*> attributes_;  // declared first: filled by the members below
    SourceLocation location_;

public:
    Attr<std::string> name{this, "name", "", "", "Name, unique among siblings; links refer to it (default: the class name)"};
};

class Component : public Base {
public:
    const std::string& getClassName() const { return className_; }
    Node* getNode() const { return node_; }
    // "PinJoint 'hinge'", as messages name components.
    std::string describe() const;
    // Path from the root, e.g. "/Robot/hinge".
    std::string getPath() const;

    virtual void init(Scene&) {}
    virtual void addToSystem(SystemBuilder&) {}
    virtual void initializeState(const SystemBuilder&, SimTK::State&) const {}
    virtual std::unique_ptr<SampleTask> makeSampleTask(const RunContext&) const;

    // Throw a SceneError located at the component: "<Class> '<name>': <message>".
    [[noreturn]] void fail(const std::string& message) const;
    // ... located at the attribute (or the component when the attribute was not given):
    // "<Class> '<name>': attribute '<attr>': <message>".
    [[noreturn]] void fail(const AttributeBase& attribute, const std::string& message) const;

private:
    friend class SceneBuilder;
    std::string className_;
    Node* node_ = nullptr;
};

// A node groups components and child nodes and passes its context (gravity, sampling period)
// down: a child that does not set an attribute of its context inherits its parent's value.
class Node : public Base {
public:
    Attr<Vec3> gravity{this, "gravity", Vec3(0, 0, -9810), "mm/s^2", "Gravity acceleration (inherited by child nodes)"};
    Attr<double> dt{this, "dt", 0.01, "s", "Sampling period: solvers, controllers and outputs act every dt (inherited)", Check().positive()};

    Node* getParent() const { return parent_; }
    const std::vector<std::unique_ptr<Node>>& getChildren() const { return children_; }
    const std::vector<std::unique_ptr<Component>>& getComponents() const { return components_; }
    Vec3 getGravity() const;
    double getDt() const;
    std::string getPath() const;
    Node* findChild(const std::string& childName) const;
    Component* findComponent(const std::string& componentName) const;

private:
    friend class SceneBuilder;
    Node* parent_ = nullptr;
    std::vector<std::unique_ptr<Node>> children_;
    std::vector<std::unique_ptr<Component>> components_;
};

template <class T>
bool Link<T>::bind(Component* target) {
    target_ = dynamic_cast<T*>(target);
    return target_ != nullptr || target == nullptr;
}

template <class T>
Component* Link<T>::getTargetComponent() const {
    return target_;
}

// Component names, or their paths where a name occurs twice in the list (column and key names of
// the monitors).
template <class T>
std::vector<std::string> uniqueNames(const std::vector<const T*>& components) {
    std::map<std::string, int> uses;
    for (const T* c : components) ++uses[c->getName()];
    std::vector<std::string> names;
    for (const T* c : components) names.push_back(uses[c->getName()] > 1 ? c->getPath() : c->getName());
    return names;
}

}  // namespace soro
