#include "core/SystemBuilder.h"

#include "core/DiscreteState.h"

namespace soro {

void SampleEventHandler::handleEvent(SimTK::State& state, SimTK::Real, bool& shouldTerminate) const {
    if (listener_) listener_(state, shouldTerminate);
}

SystemBuilder::SystemBuilder(double samplePeriod, const Vec3& gravity)
    : matter_(system_), forces_(system_), gravity_(gravity) {
    SimTK::Force::Gravity(forces_, matter_, SimTK::Vec3(gravity[0], gravity[1], gravity[2]));
    sampleEvent_ = new SampleEventHandler(samplePeriod);
    system_.addEventHandler(sampleEvent_);  // the system takes ownership
}

void SystemBuilder::build(Component& component) {
    auto it = built_.find(&component);
    if (it != built_.end()) {
        if (it->second) return;
        std::string chain;
        for (const Component* c : buildStack_) chain += c->describe() + " -> ";
        component.fail("circular dependency while building the system: " + chain + component.describe());
    }
    built_[&component] = false;
    buildStack_.push_back(&component);
    component.addToSystem(*this);
    buildStack_.pop_back();
    built_[&component] = true;
}

void SystemBuilder::setMobilizedBody(const Component* body, SimTK::MobilizedBodyIndex index) { bodies_[body] = index; }

bool SystemBuilder::hasMobilizedBody(const Component* body) const { return !body || bodies_.count(body) > 0; }

const SimTK::MobilizedBody& SystemBuilder::getMobilizedBody(const Component* body) const {
    if (!body) return matter_.getGround();
    return matter_.getMobilizedBody(bodies_.at(body));
}

SimTK::MobilizedBody& SystemBuilder::updMobilizedBody(const Component* body) {
    if (!body) return matter_.updGround();
    return matter_.updMobilizedBody(bodies_.at(body));
}

void SystemBuilder::copyVariables(const SimTK::State& from, SimTK::State& to) const {
    to.setTime(from.getTime());
    to.setY(from.getY());
    for (const DiscreteStateBase* variable : discreteStates_) variable->copyValue(from, to);
}

}  // namespace soro
