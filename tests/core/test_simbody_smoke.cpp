// The NDEBUG trap (design.md): Debian's libSimTK is built without NDEBUG, and a translation unit
// that includes Simbody with -DNDEBUG disagrees with the library on class layouts. This test is
// compiled with the project's shipped flags (the default Release build) and realizes a small
// system through every stage; it crashes if the flags are wrong. core/Simbody.h refuses NDEBUG.
#include "core/Simbody.h"

#include <gtest/gtest.h>

TEST(SimbodySmoke, RealizesASmallSystemInTheShippedBuildType) {
#ifdef NDEBUG
    FAIL() << "tests must not be built with NDEBUG";
#endif
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    SimTK::Force::Gravity(forces, matter, SimTK::Vec3(0, 0, -9810));
    SimTK::Body::Rigid body(SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::Inertia(1.0)));
    SimTK::MobilizedBody::Pin pin(matter.Ground(), SimTK::Transform(), body, SimTK::Transform(SimTK::Vec3(0, 0, 100)));
    SimTK::State state = system.realizeTopology();
    pin.setAngle(state, 0.1);
    system.realize(state, SimTK::Stage::Acceleration);
    // Pendulum of length 100 mm about z? The pin axis is z and gravity is along z: no torque.
    EXPECT_NEAR(pin.getOneUDot(state, SimTK::MobilizerUIndex(0)), 0.0, 1e-12);
    EXPECT_NEAR(pin.getBodyOriginLocation(state)[2], -100.0, 1e-12);
}
