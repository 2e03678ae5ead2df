#include "multibody/RigidBody.h"

#include "core/SystemBuilder.h"
#include "multibody/Joint.h"

namespace soro {

SimTK::Vec3 toSimTK(const Vec3& v) { return SimTK::Vec3(v[0], v[1], v[2]); }

SimTK::Rotation rotationFromDegrees(const Vec3& degrees) {
    const double toRadians = SimTK::Pi / 180.0;
    return SimTK::Rotation(SimTK::SpaceRotationSequence, degrees[0] * toRadians, SimTK::XAxis, degrees[1] * toRadians,
                           SimTK::YAxis, degrees[2] * toRadians, SimTK::ZAxis);
}

void RigidBody::init(Scene&) {
    // Mass properties: from the shape (with mass or density) or given directly.
    const std::string& s = shape.get();
    SimTK::Vec3 com = toSimTK(massCenter.get());
    if (s == "none") {
        if (density.isSet()) fail(density, "a density needs a shape (sphere, box or cylinder)");
        if (!mass.isSet()) fail("missing required attribute 'mass' (or give a shape and a density)");
        if (!(mass.get() > 0)) fail(mass, "expected a value > 0, got " + formatValue(mass.get()));
        const auto& I = inertia.get();
        SimTK::Inertia about_com = I.size() == 6 ? SimTK::Inertia(SimTK::Vec3(I[0], I[1], I[2]), SimTK::Vec3(I[3], I[4], I[5]))
                                                 : SimTK::Inertia(SimTK::Vec3(I[0], I[1], I[2]));
        if (I[0] < 0 || I[1] < 0 || I[2] < 0 ||
            I[0] + I[1] < I[2] * (1 - 1e-12) || I[0] + I[2] < I[1] * (1 - 1e-12) || I[1] + I[2] < I[0] * (1 - 1e-12))
            fail(inertia, "not a physical inertia (moments must be >= 0 and satisfy the triangle inequality)");
        // Simbody wants the inertia about the body origin.
        SimTK::Inertia about_origin = about_com.shiftFromMassCenter(-com, mass.get());
        massProperties_ = SimTK::MassProperties(mass.get(), com, about_origin);
        return;
    }
    if (inertia.isSet()) fail(inertia, "an inertia cannot be given together with a shape (the shape gives it)");
    if (mass.isSet() == density.isSet()) fail("a shape needs exactly one of 'mass' and 'density'");
    double volume = 0;
    SimTK::UnitInertia unit;  // inertia per unit mass about the centre
    if (s == "sphere") {
        if (!(radius.get() > 0)) fail(radius, "a sphere needs a radius > 0");
        volume = 4.0 / 3.0 * SimTK::Pi * std::pow(radius.get(), 3);
        unit = SimTK::UnitInertia::sphere(radius.get());
    } else if (s == "box") {
        const Vec3& e = size.get();
        if (!(e.minCoeff() > 0)) fail(size, "a box needs three edge lengths > 0");
        volume = e[0] * e[1] * e[2];
        unit = SimTK::UnitInertia::brick(e[0] / 2, e[1] / 2, e[2] / 2);
    } else {
        if (!(radius.get() > 0) || !(height.get() > 0)) fail("a cylinder needs a radius > 0 and a height > 0");
        volume = SimTK::Pi * radius.get() * radius.get() * height.get();
        unit = SimTK::UnitInertia::cylinderAlongZ(radius.get(), height.get() / 2);
    }
    double m = mass.isSet() ? mass.get() : density.get() * volume;
    if (!(m > 0)) fail(mass.isSet() ? static_cast<const AttributeBase&>(mass) : density, "the body's mass must be > 0");
    SimTK::Inertia about_com = m * unit;
    massProperties_ = SimTK::MassProperties(m, com, about_com.shiftFromMassCenter(-com, m));
}

SimTK::Transform RigidBody::getReferencePose() const {
    return SimTK::Transform(rotationFromDegrees(orientation.get()), toSimTK(position.get()));
}

void RigidBody::attachJoint(Joint& joint) {
    if (joint_)
        joint.fail(joint.child, describe() + " already has a joint (" + joint_->describe() +
                                    "); each body has exactly one joint to its parent");
    joint_ = &joint;
}

void RigidBody::addToSystem(SystemBuilder& builder) {
    if (getNode()->getGravity() != builder.getGravity())
        fail("rigid bodies take the root node's gravity; this node sets another one (" + formatValue(getNode()->getGravity()) + ")");
    if (!joint_)
        fail("has no joint: connect it to its parent body or to Ground with a PinJoint, SliderJoint, BallJoint, "
             "FreeJoint, TranslationJoint or WeldJoint");
    builder.build(*joint_);
}

std::vector<std::string> RigidBody::getColumnNames() const {
    return {"x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz"};
}

void RigidBody::appendColumnValues(const SystemBuilder& system, const SimTK::State& state, std::vector<double>& out) const {
    const SimTK::MobilizedBody& mobod = system.getMobilizedBody(this);
    const SimTK::Transform& X_GB = mobod.getBodyTransform(state);
    SimTK::Quaternion q = X_GB.R().convertRotationToQuaternion();
    const SimTK::SpatialVec& V_GB = mobod.getBodyVelocity(state);
    for (int i = 0; i < 3; ++i) out.push_back(X_GB.p()[i]);
    for (int i = 0; i < 4; ++i) out.push_back(q[i]);
    for (int i = 0; i < 3; ++i) out.push_back(V_GB[1][i]);
    for (int i = 0; i < 3; ++i) out.push_back(V_GB[0][i]);
}

}  // namespace soro
