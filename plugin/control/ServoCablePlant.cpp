#include "control/ServoCablePlant.h"

#include "constraint/ConstraintSolver.h"
#include "constraint/JacobianAnalysis.h"

#include <stdexcept>

namespace soro {

namespace {

// The per-run side: the plant's ConstraintSolverTask, found at the first command.
class ServoSink final : public CommandSink {
public:
    ServoSink(const ServoCablePlant& component, const RunContext& context) : component_(component), context_(context) {}
    std::string describe() const override { return component_.describe() + " (servo-driven cables of " + component_.getSolver().getPath() + ")"; }

    void send(const RobotCommand& command) override {
        if (!task_) {
            task_ = dynamic_cast<ConstraintSolverTask*>(context_.findTask(component_.getSolver()));
            if (!task_) throw std::runtime_error(component_.describe() + ": " + component_.getSolver().describe() + " has no task in this run");
        }
        if (static_cast<int>(command.cables.size()) != component_.getActuatorCount())
            throw std::runtime_error(component_.describe() + ": got " + std::to_string(command.cables.size()) + " commands for " +
                                     std::to_string(component_.getActuatorCount()) + " cables");
        const Eigen::Index m = static_cast<Eigen::Index>(command.cables.size());
        if (!offset_.size()) {
            // The first command: the servos' zero (see ServoCablePlant.h, calibration).
            offset_ = Eigen::VectorXd::Zero(m);
            if (component_.calibrate.get()) {
                if (command.reference.size() != m)
                    throw std::runtime_error(component_.describe() + ": calibration needs the observer's delta_a of the " + std::to_string(m) +
                                             " cables with the first command, got " + std::to_string(command.reference.size()) + " values");
                offset_ = task_->getConstraintSpace().deltaA - command.reference;
            }
        }
        // Servos: displacement targets only; the solver applies them at the next sample, rate-limited.
        for (Eigen::Index i = 0; i < m; ++i) {
            ActuatorCommand c = command.cables[i];
            if (c.kind != ActuatorCommand::Kind::Displacement)
                throw std::runtime_error(component_.describe() + ": cable " + std::to_string(i) + " got a force command at sample " +
                                         std::to_string(command.sample) + "; servo-driven cables take displacement targets (mm)");
            c.value += offset_[i];
            task_->setCommand(static_cast<int>(i), c);
        }
    }

private:
    const ServoCablePlant& component_;
    const RunContext& context_;
    ConstraintSolverTask* task_ = nullptr;
    Eigen::VectorXd offset_;  // plant delta_a - model delta_a at the first command (mm); empty before it
};

}  // namespace

void ServoCablePlant::init(Scene&) { solver_ = &findConstraintSolver(*this, solver, solver.get()); }

void ServoCablePlant::addToSystem(SystemBuilder&) { checkConstraintSolver(*this, solver, *solver_); }

int ServoCablePlant::getActuatorCount() const { return static_cast<int>(solver_->getActuators().size()); }

std::unique_ptr<CommandSink> ServoCablePlant::makeCommandSink(const RunContext& context) const {
    return std::make_unique<ServoSink>(*this, context);
}

}  // namespace soro
