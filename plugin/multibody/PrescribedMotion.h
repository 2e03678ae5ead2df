#pragma once
// Drives the coordinates of a joint along a time function instead of letting dynamics move them
// (Simbody's Motion::Custom at the position level). Each driven coordinate follows
//   q_i(t) = offset_i + slope_i t + amplitude_i sin(2 pi frequency t + phase)
// in the joint's units (deg for a PinJoint, mm for sliders and TranslationJoint), so a constant,
// a ramp and a sine are all special cases. Used later to hang a pendulum from a moving point.
#include "core/Component.h"
#include "multibody/Joint.h"

namespace soro {

class PrescribedMotion : public Component {
public:
    Link<Joint> joint{this, "joint", "Joint", "The joint whose coordinates are prescribed", Check().required()};
    Attr<std::vector<double>> offset{this, "offset", {}, "deg|mm", "Value at t = 0, one per coordinate (default 0)"};
    Attr<std::vector<double>> slope{this, "slope", {}, "deg/s|mm/s", "Rate of the linear part, one per coordinate (default 0)"};
    Attr<std::vector<double>> amplitude{this, "amplitude", {}, "deg|mm", "Sine amplitude, one per coordinate (default 0)"};
    Attr<double> frequency{this, "frequency", 0.0, "Hz", "Sine frequency", Check().nonNegative()};
    Attr<double> phase{this, "phase", 0.0, "deg", "Sine phase at t = 0"};

    void init(Scene& scene) override;
    void addToSystem(SystemBuilder& builder) override;

    // q, dq/dt and d2q/dt2 of coordinate i at time t, in Simbody units (rad or mm).
    SimTK::Vec3 calcCoordinate(int i, double t) const;

private:
    int coordinates_ = 0;
};

}  // namespace soro
