#pragma once
// An actuator's command as a function of time, for direct actuation runs (SoftRobots' scenes set
// it from a Python controller or the keyboard): the pressure ramp of a pneumatic finger, a cable
// pulled and released. The value is piecewise linear through (times[i], values[i]), held before
// the first time and after the last; valueType says what it is, in the actuator's units:
//   force        a tension (mN) or a pressure (kPa),
//   displacement a shortening (mm) or a volume growth (mm3),
// within the actuator's limits as any command. At sample k (Phase::Control) it sets the command of
// sample k + 1 to the value at t_{k+1}, so the run's sample k solves value(t_k); sample 0 (the rest
// state) is solved with the actuator's own value.
#include "constraint/Actuator.h"
#include "core/Sample.h"

namespace soro {

class ConstraintSolver;

class ActuatorSchedule : public Component {
public:
    Link<Actuator> actuator{this, "actuator", "CableConstraint, CableActuator or SurfacePressureConstraint",
                            "The actuator commanded (default: the only one in this node)"};
    Attr<std::string> valueType{this, "valueType", "force", "", "force (mN or kPa) or displacement (mm or mm3)",
                                Check().oneOf({"force", "displacement"})};
    Attr<std::vector<double>> times{this, "times", {}, "s", "Times of the values, increasing", Check().required().nonNegative()};
    Attr<std::vector<double>> values{this, "values", {}, "mN|kPa|mm|mm3", "The command at each time (as many as times)", Check().required()};

    void init(Scene& scene) override;
    std::unique_ptr<SampleTask> makeSampleTask(const RunContext& context) const override;
    // The value at time t (piecewise linear, held outside [times.front(), times.back()]).
    double calcValue(double t) const;
    const ConstraintSolver& getSolver() const { return *solver_; }
    // Its actuator's index among the solver's (after the scene's init).
    int getActuatorIndex() const;

private:
    const Actuator* actuator_ = nullptr;
    const ConstraintSolver* solver_ = nullptr;
};

}  // namespace soro
