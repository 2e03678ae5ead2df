#include "multibody/Joint.h"

#include "core/SystemBuilder.h"

namespace soro {

namespace {
const double kDegree = SimTK::Pi / 180.0;

SimTK::UnitVec3 unitAxis(const Component& joint, const Attr<Vec3>& axis) {
    if (!(axis.get().norm() > 1e-12)) joint.fail(axis, "the axis must not be zero");
    return SimTK::UnitVec3(toSimTK(axis.get()));
}
}  // namespace

// ---- Joint ----

void Joint::init(Scene&) {
    if (parent.get() == child.get()) fail(parent, "a body cannot be its own parent");
    child->attachJoint(*this);
}

void Joint::requireNoBodyVelocity() const {
    const RigidBody& body = *child.get();
    if (body.velocity.get().norm() != 0)
        body.fail(body.velocity, "an initial body velocity needs a FreeJoint; give " + describe() + " its own velocity");
    if (body.angularVelocity.get().norm() != 0)
        body.fail(body.angularVelocity, "an initial body velocity needs a FreeJoint; give " + describe() + " its own velocity");
}

void Joint::addToSystem(SystemBuilder& builder) {
    // The parent's mobilized body first (that builds the parent's own joint, recursively).
    if (parent.get()) builder.build(*parent.get());
    SimTK::Transform X_GP = parent.get() ? parent->getReferencePose() : SimTK::Transform();
    SimTK::Transform X_GB = child->getReferencePose();
    SimTK::Transform X_BM(calcJointFrameRotation(), toSimTK(location.get()));
    // F coincides with M at zero coordinates, i.e. in the reference pose.
    SimTK::Transform X_PF = ~X_GP * X_GB * X_BM;
    SimTK::Body::Rigid body(child->getMassProperties());
    SimTK::MobilizedBody mobod = createMobilizer(builder.updMobilizedBody(parent.get()), X_PF, body, X_BM);
    builder.setMobilizedBody(child.get(), mobod.getMobilizedBodyIndex());
}

SimTK::Rotation Joint::calcFrameRotationInGround() const {
    return child->getReferencePose().R() * calcJointFrameRotation();
}

// ---- PinJoint: Simbody's Pin turns about the common z axis of F and M ----

void PinJoint::init(Scene& scene) {
    Joint::init(scene);
    unitAxis(*this, axis);
    requireNoBodyVelocity();
}

SimTK::Rotation PinJoint::calcJointFrameRotation() const {
    return SimTK::Rotation(unitAxis(*this, axis), SimTK::ZAxis);
}

SimTK::MobilizedBody PinJoint::createMobilizer(SimTK::MobilizedBody& parentBody, const SimTK::Transform& X_PF,
                                               const SimTK::Body::Rigid& body, const SimTK::Transform& X_BM) const {
    return SimTK::MobilizedBody::Pin(parentBody, X_PF, body, X_BM);
}

void PinJoint::initializeState(const SystemBuilder& builder, SimTK::State& state) const {
    const SimTK::MobilizedBody& mobod = builder.getMobilizedBody(child.get());
    mobod.setOneQ(state, 0, angle.get() * kDegree);
    mobod.setOneU(state, 0, angularVelocity.get() * kDegree);
}

// ---- SliderJoint: Simbody's Slider translates along the common x axis ----

void SliderJoint::init(Scene& scene) {
    Joint::init(scene);
    unitAxis(*this, axis);
    requireNoBodyVelocity();
}

SimTK::Rotation SliderJoint::calcJointFrameRotation() const {
    return SimTK::Rotation(unitAxis(*this, axis), SimTK::XAxis);
}

SimTK::MobilizedBody SliderJoint::createMobilizer(SimTK::MobilizedBody& parentBody, const SimTK::Transform& X_PF,
                                                  const SimTK::Body::Rigid& body, const SimTK::Transform& X_BM) const {
    return SimTK::MobilizedBody::Slider(parentBody, X_PF, body, X_BM);
}

void SliderJoint::initializeState(const SystemBuilder& builder, SimTK::State& state) const {
    const SimTK::MobilizedBody& mobod = builder.getMobilizedBody(child.get());
    mobod.setOneQ(state, 0, position.get());
    mobod.setOneU(state, 0, velocity.get());
}

// ---- BallJoint ----

void BallJoint::init(Scene& scene) {
    Joint::init(scene);
    requireNoBodyVelocity();
}

SimTK::MobilizedBody BallJoint::createMobilizer(SimTK::MobilizedBody& parentBody, const SimTK::Transform& X_PF,
                                                const SimTK::Body::Rigid& body, const SimTK::Transform& X_BM) const {
    return SimTK::MobilizedBody::Ball(parentBody, X_PF, body, X_BM);
}

void BallJoint::initializeState(const SystemBuilder& builder, SimTK::State& state) const {
    const SimTK::MobilizedBody& mobod = builder.getMobilizedBody(child.get());
    mobod.setQToFitRotation(state, rotationFromDegrees(rotation.get()));
    SimTK::Vec3 w_G = toSimTK(angularVelocity.get()) * kDegree;
    mobod.setUToFitAngularVelocity(state, ~calcFrameRotationInGround() * w_G);
}

// ---- TranslationJoint ----

void TranslationJoint::init(Scene& scene) {
    Joint::init(scene);
    requireNoBodyVelocity();
}

SimTK::MobilizedBody TranslationJoint::createMobilizer(SimTK::MobilizedBody& parentBody, const SimTK::Transform& X_PF,
                                                       const SimTK::Body::Rigid& body, const SimTK::Transform& X_BM) const {
    return SimTK::MobilizedBody::Translation(parentBody, X_PF, body, X_BM);
}

void TranslationJoint::initializeState(const SystemBuilder& builder, SimTK::State& state) const {
    const SimTK::MobilizedBody& mobod = builder.getMobilizedBody(child.get());
    SimTK::Rotation R_FG = ~calcFrameRotationInGround();
    mobod.setQToFitTranslation(state, R_FG * toSimTK(position.get()));
    mobod.setUToFitLinearVelocity(state, R_FG * toSimTK(velocity.get()));
}

// ---- FreeJoint ----

SimTK::MobilizedBody FreeJoint::createMobilizer(SimTK::MobilizedBody& parentBody, const SimTK::Transform& X_PF,
                                                const SimTK::Body::Rigid& body, const SimTK::Transform& X_BM) const {
    return SimTK::MobilizedBody::Free(parentBody, X_PF, body, X_BM);
}

void FreeJoint::initializeState(const SystemBuilder& builder, SimTK::State& state) const {
    const SimTK::MobilizedBody& mobod = builder.getMobilizedBody(child.get());
    SimTK::Rotation R_FG = ~calcFrameRotationInGround();
    mobod.setUToFitAngularVelocity(state, R_FG * toSimTK(child->angularVelocity.get()) * kDegree);
    mobod.setUToFitLinearVelocity(state, R_FG * toSimTK(child->velocity.get()));
}

// ---- WeldJoint ----

void WeldJoint::init(Scene& scene) {
    Joint::init(scene);
    requireNoBodyVelocity();
}

SimTK::MobilizedBody WeldJoint::createMobilizer(SimTK::MobilizedBody& parentBody, const SimTK::Transform& X_PF,
                                                const SimTK::Body::Rigid& body, const SimTK::Transform& X_BM) const {
    return SimTK::MobilizedBody::Weld(parentBody, X_PF, body, X_BM);
}

}  // namespace soro
