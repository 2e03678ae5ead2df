#include "control/ActuatorSchedule.h"

#include "constraint/ConstraintSolver.h"
#include "core/Scene.h"

#include <algorithm>

namespace soro {

void ActuatorSchedule::init(Scene& /*scene*/) {
    actuator_ = actuator.get();
    if (!actuator_) {
        for (const auto& c : getNode()->getComponents())
            if (auto* a = dynamic_cast<const Actuator*>(c.get())) {
                if (actuator_) fail(actuator, "the node holds several actuators: name the one commanded (actuator=\"@name\")");
                actuator_ = a;
            }
        if (!actuator_) fail(actuator, "no actuator in the node " + getNode()->getPath() + ": name one (actuator=\"@path\")");
    }
    const std::vector<double>& t = times.get();
    if (values.get().size() != t.size())
        fail(values, "expected one value per time (" + std::to_string(t.size()) + "), got " + std::to_string(values.get().size()));
    for (size_t i = 1; i < t.size(); ++i)
        if (!(t[i] > t[i - 1])) fail(times, "times must increase: " + formatValue(t[i]) + " s after " + formatValue(t[i - 1]) + " s");
    // The ConstraintSolver that drives the actuator: in its node or above (the actuator checked
    // there is exactly one). Its index among that solver's actuators is found when the run starts:
    // the solver's init may need this component's node initialized first.
    for (const Node* node = actuator_->getNode(); node && !solver_; node = node->getParent())
        for (const auto& c : node->getComponents())
            if (auto* s = dynamic_cast<const ConstraintSolver*>(c.get())) solver_ = s;
    if (!solver_) fail(actuator, actuator_->describe() + " is driven by no ConstraintSolver");
}

int ActuatorSchedule::getActuatorIndex() const {
    const auto& actuators = solver_->getActuators();
    return static_cast<int>(std::find(actuators.begin(), actuators.end(), actuator_) - actuators.begin());
}

double ActuatorSchedule::calcValue(double time) const {
    const std::vector<double>& t = times.get();
    const std::vector<double>& v = values.get();
    if (time <= t.front()) return v.front();
    if (time >= t.back()) return v.back();
    const size_t i = static_cast<size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin());  // t[i-1] <= time < t[i]
    const double s = (time - t[i - 1]) / (t[i] - t[i - 1]);
    return v[i - 1] + s * (v[i] - v[i - 1]);
}

namespace {

class ScheduleTask : public SampleTask {
public:
    ScheduleTask(const ActuatorSchedule& component, const RunContext& context)
        : component_(component), context_(context), index_(component.getActuatorIndex()) {}
    Phase getPhase() const override { return Phase::Control; }
    void atSample(const SampleInfo& sample, SimTK::State&) override {
        if (!solverTask_) solverTask_ = dynamic_cast<ConstraintSolverTask*>(context_.findTask(component_.getSolver()));
        const double next = sample.time + component_.getNode()->getDt();
        ActuatorCommand command;
        command.kind = component_.valueType.get() == "displacement" ? ActuatorCommand::Kind::Displacement : ActuatorCommand::Kind::Force;
        command.value = component_.calcValue(next);
        solverTask_->setCommand(index_, command);
    }

private:
    const ActuatorSchedule& component_;
    RunContext context_;
    ConstraintSolverTask* solverTask_ = nullptr;
    int index_;
};

}  // namespace

std::unique_ptr<SampleTask> ActuatorSchedule::makeSampleTask(const RunContext& context) const {
    return std::make_unique<ScheduleTask>(*this, context);
}

}  // namespace soro
