#pragma once
// A linear spring and damper between two points on two bodies (either may be Ground):
//   f = k (|p2 - p1| - L0) + c d|p2 - p1|/dt along the line of the points (Simbody's
//   TwoPointLinearSpring and TwoPointLinearDamper). Units: k in mN/mm, c in mN.s/mm.
#include "core/Component.h"
#include "multibody/RigidBody.h"

namespace soro {

class SpringDamper : public Component {
public:
    Link<RigidBody> body1{this, "body1", "RigidBody", "First body (default: Ground)"};
    Attr<Vec3> point1{this, "point1", Vec3::Zero(), "mm", "Attachment point in body1's frame (World for Ground)"};
    Link<RigidBody> body2{this, "body2", "RigidBody", "Second body (default: Ground)"};
    Attr<Vec3> point2{this, "point2", Vec3::Zero(), "mm", "Attachment point in body2's frame (World for Ground)"};
    Attr<double> stiffness{this, "stiffness", 0.0, "mN/mm", "Spring stiffness k", Check().nonNegative()};
    Attr<double> restLength{this, "restLength", 0.0, "mm", "Rest length L0", Check().nonNegative()};
    Attr<double> damping{this, "damping", 0.0, "mN.s/mm", "Damping coefficient c", Check().nonNegative()};

    void init(Scene& scene) override;
    void addToSystem(SystemBuilder& builder) override;
};

}  // namespace soro
