#pragma once
// Joints connect a child RigidBody to its parent (another body, or Ground when `parent` is not
// given) through a Simbody mobilizer. The joint frame M sits on the child at `location` (child
// body frame, mm); its fixed twin F on the parent is placed so that at zero joint coordinates the
// child is in its reference pose (RigidBody position/orientation): X_PF = X_GP^-1 X_GB X_BM.
//
// Each joint kind maps to one Simbody mobilizer:
//   PinJoint -> MobilizedBody::Pin (1 rotation about `axis`)
//   SliderJoint -> MobilizedBody::Slider (1 translation along `axis`)
//   BallJoint -> MobilizedBody::Ball, FreeJoint -> MobilizedBody::Free,
//   TranslationJoint -> MobilizedBody::Translation, WeldJoint -> MobilizedBody::Weld.
#include "core/Component.h"
#include "core/Simbody.h"
#include "multibody/RigidBody.h"

namespace soro {

class Joint : public Component {
public:
    Link<RigidBody> parent{this, "parent", "RigidBody", "Parent body (default: Ground)"};
    Link<RigidBody> child{this, "child", "RigidBody", "The body this joint moves", Check().required()};
    Attr<Vec3> location{this, "location", Vec3::Zero(), "mm", "Joint centre in the child body frame"};

    void init(Scene& scene) override;
    void addToSystem(SystemBuilder& builder) override;

    // For PrescribedMotion: the number of coordinates a time function can drive and the factor
    // from scene units (deg, mm) to Simbody's (rad, mm); 0 coordinates = cannot be prescribed.
    virtual int getPrescribableCoordinates() const { return 0; }
    virtual double getCoordinateScale() const { return 1.0; }

protected:
    // Orientation of the joint frame M in the child frame (e.g. z along the pin axis).
    virtual SimTK::Rotation calcJointFrameRotation() const { return SimTK::Rotation(); }
    virtual SimTK::MobilizedBody createMobilizer(SimTK::MobilizedBody& parentBody, const SimTK::Transform& X_PF,
                                                 const SimTK::Body::Rigid& body, const SimTK::Transform& X_BM) const = 0;
    // Rotation from World to the F frame, for joints whose velocities are given in World axes.
    SimTK::Rotation calcFrameRotationInGround() const;
    // Rejects a FreeJoint-only initial velocity on the child body.
    void requireNoBodyVelocity() const;
};

class PinJoint : public Joint {
public:
    Attr<Vec3> axis{this, "axis", Vec3(0, 0, 1), "", "Rotation axis in the child body frame"};
    Attr<double> angle{this, "angle", 0.0, "deg", "Initial angle from the reference pose"};
    Attr<double> angularVelocity{this, "angularVelocity", 0.0, "deg/s", "Initial angular velocity"};
    void init(Scene& scene) override;
    void initializeState(const SystemBuilder& builder, SimTK::State& state) const override;
    int getPrescribableCoordinates() const override { return 1; }
    double getCoordinateScale() const override { return SimTK::Pi / 180.0; }

protected:
    SimTK::Rotation calcJointFrameRotation() const override;
    SimTK::MobilizedBody createMobilizer(SimTK::MobilizedBody& parentBody, const SimTK::Transform& X_PF,
                                         const SimTK::Body::Rigid& body, const SimTK::Transform& X_BM) const override;
};

class SliderJoint : public Joint {
public:
    Attr<Vec3> axis{this, "axis", Vec3(1, 0, 0), "", "Sliding direction in the child body frame"};
    Attr<double> position{this, "position", 0.0, "mm", "Initial displacement from the reference pose"};
    Attr<double> velocity{this, "velocity", 0.0, "mm/s", "Initial sliding velocity"};
    void init(Scene& scene) override;
    void initializeState(const SystemBuilder& builder, SimTK::State& state) const override;
    int getPrescribableCoordinates() const override { return 1; }

protected:
    SimTK::Rotation calcJointFrameRotation() const override;
    SimTK::MobilizedBody createMobilizer(SimTK::MobilizedBody& parentBody, const SimTK::Transform& X_PF,
                                         const SimTK::Body::Rigid& body, const SimTK::Transform& X_BM) const override;
};

class BallJoint : public Joint {
public:
    Attr<Vec3> rotation{this, "rotation", Vec3::Zero(), "deg",
                        "Initial rotation from the reference pose: about x, then y, then z of the parent-side frame"};
    Attr<Vec3> angularVelocity{this, "angularVelocity", Vec3::Zero(), "deg/s", "Initial angular velocity, in World axes"};
    void init(Scene& scene) override;
    void initializeState(const SystemBuilder& builder, SimTK::State& state) const override;

protected:
    SimTK::MobilizedBody createMobilizer(SimTK::MobilizedBody& parentBody, const SimTK::Transform& X_PF,
                                         const SimTK::Body::Rigid& body, const SimTK::Transform& X_BM) const override;
};

class TranslationJoint : public Joint {
public:
    Attr<Vec3> position{this, "position", Vec3::Zero(), "mm", "Initial displacement from the reference pose, in World axes"};
    Attr<Vec3> velocity{this, "velocity", Vec3::Zero(), "mm/s", "Initial velocity, in World axes"};
    void init(Scene& scene) override;
    void initializeState(const SystemBuilder& builder, SimTK::State& state) const override;
    int getPrescribableCoordinates() const override { return 3; }

protected:
    SimTK::MobilizedBody createMobilizer(SimTK::MobilizedBody& parentBody, const SimTK::Transform& X_PF,
                                         const SimTK::Body::Rigid& body, const SimTK::Transform& X_BM) const override;
};

// Six degrees of freedom; the initial velocity is the child body's `velocity`/`angularVelocity`.
class FreeJoint : public Joint {
public:
    void initializeState(const SystemBuilder& builder, SimTK::State& state) const override;

protected:
    SimTK::MobilizedBody createMobilizer(SimTK::MobilizedBody& parentBody, const SimTK::Transform& X_PF,
                                         const SimTK::Body::Rigid& body, const SimTK::Transform& X_BM) const override;
};

class WeldJoint : public Joint {
public:
    void init(Scene& scene) override;

protected:
    SimTK::MobilizedBody createMobilizer(SimTK::MobilizedBody& parentBody, const SimTK::Transform& X_PF,
                                         const SimTK::Body::Rigid& body, const SimTK::Transform& X_BM) const override;
};

}  // namespace soro
