#include "core/Component.h"

#include "core/Sample.h"

namespace soro {

AttributeBase* Base::findAttribute(const std::string& attributeName) const {
    for (AttributeBase* a : attributes_)
        if (a->getName() == attributeName) return a;
    return nullptr;
}

std::vector<std::string> Base::getAttributeNames() const {
    std::vector<std::string> names;
    for (AttributeBase* a : attributes_) names.push_back(a->getName());
    return names;
}

std::string Component::describe() const { return className_ + " '" + getName() + "'"; }

std::string Component::getPath() const {
    std::string nodePath = node_ ? node_->getPath() : std::string();
    return (nodePath == "/" ? "" : nodePath) + "/" + getName();
}

std::unique_ptr<SampleTask> Component::makeSampleTask(const RunContext&) const { return nullptr; }

void Component::fail(const std::string& message) const { throw SceneError(getLocation(), describe() + ": " + message); }

void Component::fail(const AttributeBase& attribute, const std::string& message) const {
    const SourceLocation& where = attribute.isSet() ? attribute.getLocation() : getLocation();
    throw SceneError(where, describe() + ": attribute '" + attribute.getName() + "': " + message);
}

Vec3 Node::getGravity() const {
    if (gravity.isSet() || !parent_) return gravity.get();
    return parent_->getGravity();
}

double Node::getDt() const {
    if (dt.isSet() || !parent_) return dt.get();
    return parent_->getDt();
}

std::string Node::getPath() const {
    if (!parent_) return "/";
    std::string parentPath = parent_->getPath();
    return (parentPath == "/" ? "" : parentPath) + "/" + getName();
}

Node* Node::findChild(const std::string& childName) const {
    for (const auto& c : children_)
        if (c->getName() == childName) return c.get();
    return nullptr;
}

Component* Node::findComponent(const std::string& componentName) const {
    for (const auto& c : components_)
        if (c->getName() == componentName) return c.get();
    return nullptr;
}

}  // namespace soro
