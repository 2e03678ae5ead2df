#include "multibody/registerComponents.h"

#include "multibody/Joint.h"
#include "multibody/PrescribedMotion.h"
#include "multibody/RigidBody.h"
#include "multibody/SpringDamper.h"

namespace soro {

void registerMultibodyComponents(Registry& r) {
    r.setModule("multibody");
    r.add<RigidBody>("RigidBody", "A rigid body: mass properties (given or from a shape), reference pose, initial velocity");
    r.add<PinJoint>("PinJoint", "One rotation about an axis (Simbody Pin mobilizer)");
    r.add<SliderJoint>("SliderJoint", "One translation along an axis (Simbody Slider mobilizer)");
    r.add<BallJoint>("BallJoint", "Three rotations about a point (Simbody Ball mobilizer)");
    r.add<TranslationJoint>("TranslationJoint", "Three translations, no rotation (Simbody Translation mobilizer)");
    r.add<FreeJoint>("FreeJoint", "Six degrees of freedom (Simbody Free mobilizer)");
    r.add<WeldJoint>("WeldJoint", "A rigid attachment to the parent (Simbody Weld mobilizer)");
    r.add<SpringDamper>("SpringDamper", "A linear spring and damper between two points of two bodies");
    r.add<PrescribedMotion>("PrescribedMotion", "Drives a joint's coordinates along offset + slope*t + amplitude*sin(2 pi f t + phase)");
}

}  // namespace soro
