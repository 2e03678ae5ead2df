#pragma once
// The Simbody host of a scene: one MultibodySystem with its matter and force subsystems, the
// mapping from rigid-body components to mobilized bodies, and the periodic sample event.
#include "core/Component.h"
#include "core/Simbody.h"

#include <functional>
#include <map>

namespace soro {

class DiscreteStateBase;

// Fires exactly at t = k * dt (Simbody's PeriodicEventHandler) and hands the State to the
// listener, which is the Simulation running the scene (one at a time per Scene).
class SampleEventHandler : public SimTK::PeriodicEventHandler {
public:
    using Listener = std::function<void(SimTK::State&, bool& shouldTerminate)>;
    explicit SampleEventHandler(double period) : SimTK::PeriodicEventHandler(period) {}
    void setListener(Listener listener) { listener_ = std::move(listener); }
    void handleEvent(SimTK::State& state, SimTK::Real accuracy, bool& shouldTerminate) const override;

private:
    Listener listener_;
};

class SystemBuilder {
public:
    // Gravity (mm/s^2) acts on every rigid body; soft bodies take their node's gravity.
    SystemBuilder(double samplePeriod, const Vec3& gravity);
    const Vec3& getGravity() const { return gravity_; }

    SimTK::MultibodySystem& updSystem() { return system_; }
    const SimTK::MultibodySystem& getSystem() const { return system_; }
    SimTK::SimbodyMatterSubsystem& updMatter() { return matter_; }
    const SimTK::SimbodyMatterSubsystem& getMatter() const { return matter_; }
    SimTK::GeneralForceSubsystem& updForces() { return forces_; }
    SampleEventHandler& updSampleEvent() { return *sampleEvent_; }

    // Builds a component's Simbody elements once; a component may require another one to be
    // built first (a joint needs its parent body). Throws SceneError on a build cycle.
    void build(Component& component);

    // Rigid bodies: which mobilized body represents a body component (nullptr: Ground).
    void setMobilizedBody(const Component* body, SimTK::MobilizedBodyIndex index);
    bool hasMobilizedBody(const Component* body) const;
    const SimTK::MobilizedBody& getMobilizedBody(const Component* body) const;
    SimTK::MobilizedBody& updMobilizedBody(const Component* body);

    // The components' variables in the Simbody State (core/DiscreteState.h), registered as added.
    void addDiscreteState(const DiscreteStateBase* variable) { discreteStates_.push_back(variable); }
    // Copies what changes during a run from one State of this system into another: the time, the
    // continuous variables y = {q, u, z} and every DiscreteState's value, without the cache (a
    // fraction of a State copy's cost, which clones every cache entry). `to` must be a State of
    // this system (e.g. an earlier copy of `from`); its cache is invalidated.
    void copyVariables(const SimTK::State& from, SimTK::State& to) const;

private:
    SimTK::MultibodySystem system_;
    SimTK::SimbodyMatterSubsystem matter_;
    SimTK::GeneralForceSubsystem forces_;
    SampleEventHandler* sampleEvent_;  // owned by system_
    Vec3 gravity_;
    std::map<const Component*, SimTK::MobilizedBodyIndex> bodies_;
    std::map<const Component*, bool> built_;  // false while being built
    std::vector<const Component*> buildStack_;
    std::vector<const DiscreteStateBase*> discreteStates_;  // owned by system_
};

}  // namespace soro
