#pragma once
// An example component from a plugin: linear viscous damping of a rigid body's origin,
//   F = -c v   (c in mN.s/mm, v the velocity of the body origin in World, mm/s),
// written as a Simbody Force::Custom. It shows the three things a plugin component does:
// declare attributes once, check them in init(), create Simbody elements in addToSystem().
#include "core/Component.h"
#include "multibody/RigidBody.h"

namespace example {

class ExampleLinearDamping : public soro::Component {
public:
    soro::Link<soro::RigidBody> body{this, "body", "RigidBody", "The damped body", soro::Check().required()};
    soro::Attr<double> coefficient{this, "coefficient", 0.0, "mN.s/mm", "Damping coefficient c",
                                   soro::Check().nonNegative()};

    void addToSystem(soro::SystemBuilder& builder) override;
};

}  // namespace example
