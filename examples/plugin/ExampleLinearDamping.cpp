#include "ExampleLinearDamping.h"

#include "core/Plugin.h"
#include "core/SystemBuilder.h"

namespace example {

namespace {

// F = -c v on the body origin; dissipative, so no potential energy.
class DampingForce : public SimTK::Force::Custom::Implementation {
public:
    DampingForce(const SimTK::MobilizedBody& mobod, double c) : mobod_(mobod), c_(c) {}
    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces, SimTK::Vector_<SimTK::Vec3>&,
                   SimTK::Vector&) const override {
        SimTK::Vec3 v = mobod_.getBodyOriginVelocity(state);
        mobod_.applyForceToBodyPoint(state, SimTK::Vec3(0), -c_ * v, bodyForces);
    }
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

private:
    const SimTK::MobilizedBody& mobod_;
    double c_;
};

}  // namespace

void ExampleLinearDamping::addToSystem(soro::SystemBuilder& builder) {
    builder.build(*body.get());
    SimTK::Force::Custom(builder.updForces(), new DampingForce(builder.getMobilizedBody(body.get()), coefficient.get()));
}

void registerExampleComponents(soro::Registry& registry) {
    registry.add<ExampleLinearDamping>("ExampleLinearDamping", "Example plugin component: viscous damping F = -c v of a body");
}

}  // namespace example

SORO_PLUGIN(example::registerExampleComponents)
