#pragma once
// State that a component keeps in the Simbody State: one discrete variable of any copyable type
// T, allocated in realizeTopology by a Force::Custom that applies no force (the Simbody idiom for
// state owned by a force element). Copying or restoring a State copies it.
//
//   // in addToSystem:  variable_ = DiscreteState<MyState>::add(builder, initialValue);
//   // later:           variable_->upd(state).lambda = ...;
#include "core/Simbody.h"
#include "core/SystemBuilder.h"

#include <ostream>

namespace soro {

// What SystemBuilder knows of every DiscreteState: its value copied between States of the system.
class DiscreteStateBase {
public:
    virtual ~DiscreteStateBase() = default;
    virtual void copyValue(const SimTK::State& from, SimTK::State& to) const = 0;
};

template <class T>
class DiscreteState : public SimTK::Force::Custom::Implementation, public DiscreteStateBase {
public:
    // Adds the variable to the system being built; the system owns it.
    static const DiscreteState* add(SystemBuilder& builder, T initial) {
        auto* variable = new DiscreteState(builder.updForces(), std::move(initial));
        SimTK::Force::Custom(builder.updForces(), variable);
        builder.addDiscreteState(variable);
        return variable;
    }
    const T& get(const SimTK::State& state) const {
        return SimTK::Value<T>::downcast(forces_.getDiscreteVariable(state, index_)).get();
    }
    T& upd(SimTK::State& state) const { return SimTK::Value<T>::updDowncast(forces_.updDiscreteVariable(state, index_)).upd(); }
    // T's assignment: no allocation when the sizes match (Eigen vectors).
    void copyValue(const SimTK::State& from, SimTK::State& to) const override { upd(to) = get(from); }

    void realizeTopology(SimTK::State& state) const override {
        index_ = forces_.allocateDiscreteVariable(state, SimTK::Stage::Position, new SimTK::Value<T>(initial_));
    }
    void calcForce(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                   SimTK::Vector&) const override {}
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

private:
    DiscreteState(SimTK::GeneralForceSubsystem& forces, T initial) : forces_(forces), initial_(std::move(initial)) {}
    SimTK::GeneralForceSubsystem& forces_;
    T initial_;
    mutable SimTK::DiscreteVariableIndex index_;  // set once by realizeTopology
};

}  // namespace soro
