#include "multibody/PrescribedMotion.h"

#include "core/SystemBuilder.h"

namespace soro {

namespace {

// Motion::Custom implementation: the prescribed q, qdot and qdotdot from the time function.
class TimeFunctionMotion : public SimTK::Motion::Custom::Implementation {
public:
    explicit TimeFunctionMotion(const PrescribedMotion& motion) : motion_(motion) {}
    Implementation* clone() const override { return new TimeFunctionMotion(*this); }
    SimTK::Motion::Level getLevel(const SimTK::State&) const override { return SimTK::Motion::Position; }
    void calcPrescribedPosition(const SimTK::State& s, int nq, SimTK::Real* q) const override {
        for (int i = 0; i < nq; ++i) q[i] = motion_.calcCoordinate(i, s.getTime())[0];
    }
    void calcPrescribedPositionDot(const SimTK::State& s, int nq, SimTK::Real* qdot) const override {
        for (int i = 0; i < nq; ++i) qdot[i] = motion_.calcCoordinate(i, s.getTime())[1];
    }
    void calcPrescribedPositionDotDot(const SimTK::State& s, int nq, SimTK::Real* qdotdot) const override {
        for (int i = 0; i < nq; ++i) qdotdot[i] = motion_.calcCoordinate(i, s.getTime())[2];
    }

private:
    const PrescribedMotion& motion_;
};

}  // namespace

void PrescribedMotion::init(Scene&) {
    coordinates_ = joint->getPrescribableCoordinates();
    if (coordinates_ == 0)
        fail(joint, joint->describe() + " cannot be prescribed (use a PinJoint, SliderJoint or TranslationJoint)");
    for (const Attr<std::vector<double>>* list : {&offset, &slope, &amplitude}) {
        size_t n = list->get().size();
        if (n != 0 && n != static_cast<size_t>(coordinates_))
            fail(*list, "expected " + std::to_string(coordinates_) + " values (one per coordinate of " + joint->describe() +
                            "), got " + std::to_string(n));
    }
}

SimTK::Vec3 PrescribedMotion::calcCoordinate(int i, double t) const {
    auto entry = [i](const Attr<std::vector<double>>& list) { return list.get().empty() ? 0.0 : list.get()[i]; };
    const double scale = joint->getCoordinateScale();
    const double w = 2 * SimTK::Pi * frequency.get();
    const double angle = w * t + phase.get() * SimTK::Pi / 180.0;
    const double a = entry(amplitude);
    return scale * SimTK::Vec3(entry(offset) + entry(slope) * t + a * std::sin(angle),
                               entry(slope) + a * w * std::cos(angle),
                               -a * w * w * std::sin(angle));
}

void PrescribedMotion::addToSystem(SystemBuilder& builder) {
    builder.build(*joint.get());
    SimTK::Motion::Custom(builder.updMobilizedBody(&*joint->child.get()), new TimeFunctionMotion(*this));
}

}  // namespace soro
