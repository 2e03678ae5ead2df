#include "control/ControllerMonitor.h"

#include "constraint/JacobianAnalysis.h"
#include "constraint/PositionEffector.h"
#include "io/OutputFiles.h"

#include <map>
#include <stdexcept>

namespace soro {

void ControllerMonitor::init(Scene&) {
    controller_ = controller.get();
    // Default: the only Controller of this node.
    if (!controller_) {
        int found = 0;
        for (const auto& c : getNode()->getComponents())
            if (auto* candidate = dynamic_cast<const Controller*>(c.get())) {
                controller_ = candidate;
                ++found;
            }
        if (found == 0) fail(controller, "found no controller in " + getNode()->getPath() + " (link one with controller=\"@...\")");
        if (found > 1) fail(controller, "found " + std::to_string(found) + " controllers in " + getNode()->getPath() + ": link one with controller=\"@...\"");
    }
}

namespace {

// The effector rows' names, in ConstraintSpace::deltaE order.
std::vector<std::string> effectorRowNames(const ConstraintSolver& solver) {
    const std::vector<std::string> names = uniqueNames(solver.getEffectors());
    std::vector<std::string> rows;
    for (size_t i = 0; i < solver.getEffectors().size(); ++i) {
        const PositionEffector& e = *solver.getEffectors()[i];
        const size_t points = e.getSelectedPoints().size();
        for (size_t p = 0; p < points; ++p)
            for (int j = 0; j < 3; ++j) {
                if (!e.useDirections.get()[j]) continue;
                const Vec3 d = e.directions.get()[j].normalized();
                std::string axis = "d" + std::to_string(j);
                for (int a = 0; a < 3; ++a)
                    if (d == Vec3::Unit(a)) axis = std::string(1, "xyz"[a]);
                rows.push_back(names[i] + (points > 1 ? "." + std::to_string(p) : "") + "." + axis);
            }
    }
    return rows;
}

class ControllerMonitorTask : public SampleTask {
public:
    ControllerMonitorTask(const ControllerMonitor& component, const RunContext& context)
        : component_(component), context_(context), file_(component, resolveOutputPath(context, component.filename.get())),
          rows_(effectorRowNames(component.getController().getSolver())),
          actuators_(uniqueNames(component.getController().getSolver().getActuators())) {
        // The header, written when the run starts.
        std::string header = "sample,time";
        for (const std::string& r : rows_) header += "," + r + ".measured," + r + ".desired";
        header += ",error_norm";
        for (const std::string& a : actuators_) header += "," + a + ".lambda," + a + ".delta_a";
        header += ",saturated";
        // With an adaptive observer: each parameter's estimate and standard deviation after the
        // update, whether it is at a bound, the directions the data excited and the innovation.
        if (const AdaptiveObserver* a = component.getController().estimator.get()) {
            for (const std::string& p : a->getParameterNames()) header += "," + p + "," + p + ".sigma," + p + ".at_bound";
            header += ",estimate.excited_directions,estimate.innovation_norm,estimate.normalized_innovation,estimate.outlier";
        }
        file_.write(header + "\n");
    }
    Phase getPhase() const override { return Phase::Output; }

    void atSample(const SampleInfo& sample, SimTK::State&) override {
        const Controller& controller = component_.getController();
        if (!controllerTask_) {
            controllerTask_ = dynamic_cast<const ControllerTask*>(context_.findTask(controller));
            if (!controllerTask_) throw std::runtime_error(component_.describe() + ": " + controller.describe() + " has no task in this run");
            solverTask_ = &findConstraintSolverTask(component_, context_, controller.getSolver());
        }
        // The controller's record of this sample (it ran in Phase::Control, before this); none
        // between control samples (a controller period longer than dt) and before its startTime.
        if (!controller.isControlSample(sample.index)) return;
        if (controllerTask_->getHistory().empty() || controllerTask_->getLast().sample != sample.index)
            throw std::runtime_error(component_.describe() + ": " + controller.describe() + " has no record of sample " +
                                     std::to_string(sample.index));
        const ControlSample& s = controllerTask_->getLast();
        const ConstraintSpace& space = solverTask_->getConstraintSpace();

        // One row, formatted whole, written and flushed.
        std::string row = std::to_string(sample.index);
        appendNumber(row, sample.time);
        for (Eigen::Index i = 0; i < s.measured.size(); ++i) {
            appendNumber(row, s.measured[i]);
            appendNumber(row, s.goal[i]);
        }
        appendNumber(row, s.errorNorm);
        for (Eigen::Index i = 0; i < space.lambda.size(); ++i) {
            appendNumber(row, space.lambda[i]);
            appendNumber(row, space.deltaA[i]);
        }
        row += s.saturated ? ",1" : ",0";
        if (const std::optional<ParameterUpdate>& e = s.estimate) {
            for (Eigen::Index i = 0; i < e->theta.size(); ++i) {
                appendNumber(row, e->theta[i]);
                appendNumber(row, e->sigma[i]);
                row += e->atBound[static_cast<size_t>(i)] ? ",1" : ",0";
            }
            row += "," + std::to_string(e->excitedDirections);
            appendNumber(row, e->innovation.norm());
            appendNumber(row, e->normalizedInnovation);
            row += e->outlier ? ",1" : ",0";
        }
        file_.write(row + "\n");
    }

    void finish(const SampleInfo&, const SimTK::State&) override { file_.close(); }

private:
    const ControllerMonitor& component_;
    const RunContext& context_;
    OutputFile file_;
    const std::vector<std::string> rows_, actuators_;
    const ControllerTask* controllerTask_ = nullptr;
    const ConstraintSolverTask* solverTask_ = nullptr;
};

}  // namespace

std::unique_ptr<SampleTask> ControllerMonitor::makeSampleTask(const RunContext& context) const {
    return std::make_unique<ControllerMonitorTask>(*this, context);
}

}  // namespace soro
