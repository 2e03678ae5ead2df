#include "multibody/SpringDamper.h"

#include "core/SystemBuilder.h"

namespace soro {

void SpringDamper::init(Scene&) {
    if (!body1.get() && !body2.get()) fail("at least one of body1 and body2 must be a body (both are Ground)");
    if (body1.get() == body2.get()) fail(body2, "body1 and body2 are the same body");
}

void SpringDamper::addToSystem(SystemBuilder& builder) {
    for (RigidBody* body : {body1.get(), body2.get()})
        if (body) builder.build(*body);
    const SimTK::MobilizedBody& b1 = builder.getMobilizedBody(body1.get());
    const SimTK::MobilizedBody& b2 = builder.getMobilizedBody(body2.get());
    if (stiffness.get() > 0)
        SimTK::Force::TwoPointLinearSpring(builder.updForces(), b1, toSimTK(point1.get()), b2, toSimTK(point2.get()),
                                           stiffness.get(), restLength.get());
    if (damping.get() > 0)
        SimTK::Force::TwoPointLinearDamper(builder.updForces(), b1, toSimTK(point1.get()), b2, toSimTK(point2.get()),
                                           damping.get());
}

}  // namespace soro
