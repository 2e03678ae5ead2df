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
        // Servos: displacement targets only; the solver applies them at the next sample, rate-limited.
        for (size_t i = 0; i < command.cables.size(); ++i) {
            if (command.cables[i].kind != ActuatorCommand::Kind::Displacement)
                throw std::runtime_error(component_.describe() + ": cable " + std::to_string(i) + " got a force command at sample " +
                                         std::to_string(command.sample) + "; servo-driven cables take displacement targets (mm)");
            task_->setCommand(static_cast<int>(i), command.cables[i]);
        }
    }

private:
    const ServoCablePlant& component_;
    const RunContext& context_;
    ConstraintSolverTask* task_ = nullptr;
};

}  // namespace

void ServoCablePlant::init(Scene&) { solver_ = &findConstraintSolver(*this, solver, solver.get()); }

void ServoCablePlant::addToSystem(SystemBuilder&) { checkConstraintSolver(*this, solver, *solver_); }

int ServoCablePlant::getActuatorCount() const { return static_cast<int>(solver_->getActuators().size()); }

std::unique_ptr<CommandSink> ServoCablePlant::makeCommandSink(const RunContext& context) const {
    return std::make_unique<ServoSink>(*this, context);
}

}  // namespace soro
