#pragma once
// A rigid body: mass properties, reference pose and, with a FreeJoint, initial velocity.
// Units: mm, kg, s; angles in degrees. Every body needs exactly one joint to its parent (a body
// or Ground); joints are separate components (PinJoint, SliderJoint, BallJoint, FreeJoint, ...).
//
// Mass properties come from either `mass` + `inertia` (about the centre of mass, in the body
// frame), or a `shape` (sphere, box, cylinder along z) with `mass` or `density`.
// The reference pose is where the body is when all joint coordinates are zero.
#include "core/Component.h"
#include "core/Simbody.h"
#include "core/StateReporter.h"

namespace soro {

class Joint;

class RigidBody : public Component, public StateReporter {
public:
    Attr<std::string> shape{this, "shape", "none", "", "Shape giving the inertia: none, sphere, box or cylinder (axis z)",
                            Check().oneOf({"none", "sphere", "box", "cylinder"})};
    Attr<double> mass{this, "mass", 0.0, "kg", "Mass (required unless a shape and a density are given)", Check().nonNegative()};
    Attr<double> density{this, "density", 0.0, "kg/mm^3", "Density, with a shape, instead of the mass", Check().nonNegative()};
    Attr<std::vector<double>> inertia{this, "inertia", {0, 0, 0}, "kg.mm^2",
                                      "Inertia about the centre of mass: Ixx Iyy Izz [Ixy Ixz Iyz] (no shape)", Check().count({3, 6})};
    Attr<Vec3> massCenter{this, "massCenter", Vec3::Zero(), "mm", "Centre of mass in the body frame"};
    Attr<double> radius{this, "radius", 0.0, "mm", "Sphere or cylinder radius", Check().nonNegative()};
    Attr<double> height{this, "height", 0.0, "mm", "Cylinder height (along the body z axis)", Check().nonNegative()};
    Attr<Vec3> size{this, "size", Vec3::Zero(), "mm", "Box edge lengths along x, y, z"};
    Attr<Vec3> position{this, "position", Vec3::Zero(), "mm", "Reference position of the body frame in World"};
    Attr<Vec3> orientation{this, "orientation", Vec3::Zero(), "deg",
                           "Reference orientation: rotations about the World x, then y, then z axes"};
    Attr<Vec3> velocity{this, "velocity", Vec3::Zero(), "mm/s",
                        "Initial velocity of the body origin relative to its parent, in World axes (FreeJoint only)"};
    Attr<Vec3> angularVelocity{this, "angularVelocity", Vec3::Zero(), "deg/s",
                               "Initial angular velocity relative to its parent, in World axes (FreeJoint only)"};

    void init(Scene& scene) override;
    void addToSystem(SystemBuilder& builder) override;

    // The body's mass properties (valid after init).
    const SimTK::MassProperties& getMassProperties() const { return massProperties_; }
    // Reference pose X_GB (valid after init).
    SimTK::Transform getReferencePose() const;
    // The joint that connects this body to its parent (set by the joint's init).
    const Joint* getJoint() const { return joint_; }
    void attachJoint(Joint& joint);

    std::vector<std::string> getColumnNames() const override;
    void appendColumnValues(const SystemBuilder& system, const SimTK::State& state, std::vector<double>& out) const override;

private:
    SimTK::MassProperties massProperties_;
    Joint* joint_ = nullptr;
};

// Rotation from SOFA-style angles in degrees: about x, then y, then z (space-fixed).
SimTK::Rotation rotationFromDegrees(const Vec3& degrees);
SimTK::Vec3 toSimTK(const Vec3& v);

}  // namespace soro
