#include "constraint/ConstraintMonitor.h"

#include "constraint/ConstraintSolver.h"
#include "constraint/PositionEffector.h"
#include "io/OutputFiles.h"
#include "softbody/MechanicalObject.h"
#include "solver/SoftBodySolver.h"

#include <nlohmann/json.hpp>

#include <map>

namespace soro {

void ConstraintMonitor::init(Scene&) { solver_ = &findConstraintSolver(*this, solver, solver.get()); }

void ConstraintMonitor::addToSystem(SystemBuilder&) { checkConstraintSolver(*this, solver, *solver_); }

namespace {

// A matrix as an array of rows.
nlohmann::ordered_json toJson(const Eigen::MatrixXd& A) {
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (Eigen::Index i = 0; i < A.rows(); ++i) {
        nlohmann::ordered_json row = nlohmann::ordered_json::array();
        for (Eigen::Index j = 0; j < A.cols(); ++j) row.push_back(A(i, j));
        rows.push_back(std::move(row));
    }
    return rows;
}

nlohmann::ordered_json toJson(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

class ConstraintMonitorTask : public SampleTask {
public:
    ConstraintMonitorTask(const ConstraintMonitor& component, const RunContext& context)
        : component_(component), context_(context), file_(component, resolveOutputPath(context, component.filename.get())),
          actuatorNames_(uniqueNames(component.getSolver().getActuators())),
          effectorNames_(uniqueNames(component.getSolver().getEffectors())) {}
    Phase getPhase() const override { return Phase::Output; }

    void atSample(const SampleInfo& sample, SimTK::State& state) override {
        if (sample.index % component_.every.get() != 0) return;
        if (!solverTask_) solverTask_ = &findConstraintSolverTask(component_, context_, component_.getSolver());
        const ConstraintSpace& space = solverTask_->getConstraintSpace();
        const Eigen::VectorXd& x = component_.getSolver().getSolver().getBody().getState(state).x;

        nlohmann::ordered_json line;
        line["sample"] = sample.index;
        line["time"] = sample.time;
        // Effectors: measured point positions (one point: [x,y,z]; several: a list of them).
        nlohmann::ordered_json effectors = nlohmann::ordered_json::object();
        for (size_t i = 0; i < space.effectors.size(); ++i) {
            nlohmann::ordered_json points = nlohmann::ordered_json::array();
            for (const Vec3& p : space.effectors[i]->calcPositions(x)) points.push_back({p.x(), p.y(), p.z()});
            effectors[effectorNames_[i]] = points.size() == 1 ? points[0] : points;
        }
        line["effectors"] = std::move(effectors);
        // Actuators: shortening, tension, length, saturation.
        nlohmann::ordered_json actuators = nlohmann::ordered_json::object();
        for (size_t i = 0; i < space.actuators.size(); ++i) {
            const auto k = static_cast<Eigen::Index>(i);
            actuators[actuatorNames_[i]] = {{"delta", space.deltaA[k]},
                                            {"lambda", space.lambda[k]},
                                            {"length", space.cableLength[k]},
                                            {"saturated", static_cast<bool>(space.saturated[i])}};
        }
        line["actuators"] = std::move(actuators);
        // Compliances, the Jacobian (Eq. 12) and the singular values of W_ea.
        JacobianReport report = analyzeJacobian(space.Wea, space.Waa);
        line["W_ea"] = toJson(space.Wea);
        line["W_aa"] = toJson(space.Waa);
        line["J"] = toJson(report.J);
        line["singular_values_W_ea"] = toJson(report.Wea.singularValues);
        // Quasi-static, stabilityCheck="every": the equilibrium's stability (fem/Stability.h).
        if (space.stability >= 0) {
            line["stable"] = space.stability == 1;
            line["unstable_directions"] = space.unstableDirections;
        }
        // One line, written whole and flushed.
        file_.write(line.dump() + "\n");
    }

    void finish(const SampleInfo&, const SimTK::State&) override { file_.close(); }

private:
    const ConstraintMonitor& component_;
    const RunContext& context_;
    OutputFile file_;
    const std::vector<std::string> actuatorNames_, effectorNames_;
    const ConstraintSolverTask* solverTask_ = nullptr;
};

}  // namespace

std::unique_ptr<SampleTask> ConstraintMonitor::makeSampleTask(const RunContext& context) const {
    return std::make_unique<ConstraintMonitorTask>(*this, context);
}

}  // namespace soro
