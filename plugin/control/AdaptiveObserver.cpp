#include "control/AdaptiveObserver.h"

#include "constraint/ConstraintSolver.h"
#include "constraint/JacobianAnalysis.h"
#include "constraint/PositionEffector.h"
#include "core/Scene.h"
#include "softbody/SoftBodyParts.h"
#include "solver/SoftBodySolver.h"
#include "solver/StaticSolver.h"

#include <stdexcept>

namespace soro {

void AdaptiveObserver::init(Scene& scene) {
    // Links only: the solver and the force fields may be initialized after this component (it can
    // sit in the body's node, whose solver initializes the node's components first).
    solver_ = &findConstraintSolver(*this, solver, solver.get());
    for (const std::string& link : stiffness.get()) {
        std::string error;
        Component* target = resolveComponentLink(*getNode(), "@" + link, error);
        if (!target) fail(stiffness, error);
        if (!dynamic_cast<const SoftForceField*>(target))
            fail(stiffness, "'" + link + "' refers to " + target->describe() + ", expected a force field (TetrahedronFEMForceField, ...)");
        if (std::find(fieldComponents_.begin(), fieldComponents_.end(), target) != fieldComponents_.end())
            fail(stiffness, "'" + link + "' is named twice");
        scene.requireInitialized(*target);
        fieldComponents_.push_back(target);
    }
    if (stiffnessBounds.get().size() != 2 || stiffnessBounds.get()[0] > 1 || stiffnessBounds.get()[1] < 1)
        fail(stiffnessBounds, "expected a lower bound <= 1 and an upper bound >= 1 (the scale starts at 1)");
}

void AdaptiveObserver::addToSystem(SystemBuilder&) {
    if (!dynamic_cast<const StaticSolver*>(&solver_->getSolver()))
        fail(solver, "an adaptive observer needs a quasi-static observer (StaticSolver); " + solver_->describe() + " has " +
                         solver_->getSolver().describe());
    // The force fields, each one of the observer's body.
    const fem::SoftBodyModel& model = solver_->getSolver().getModel();
    fields_.clear();
    names_.clear();
    for (const Component* target : fieldComponents_) {
        const fem::ForceField* f = &dynamic_cast<const SoftForceField*>(target)->getForceField();
        if (std::find(model.forceFields.begin(), model.forceFields.end(), f) == model.forceFields.end())
            fail(stiffness, target->describe() + " is not a force field of the body of " + solver_->describe());
        fields_.push_back(f);
        names_.push_back("stiffness_" + target->getName());
    }
    if (effectorLoad.get()) {
        const char* axes[] = {"x", "y", "z"};
        for (const PositionEffector* e : solver_->getEffectors()) {
            int used = 0;
            for (int j = 0; j < 3; ++j) used += e->useDirections.get()[j] ? 1 : 0;
            for (size_t point = 0; point < e->getSelectedPoints().size(); ++point)
                for (int j = 0; j < 3; ++j)
                    if (e->useDirections.get()[j])
                        names_.push_back("load_" + e->getName() + (e->getSelectedPoints().size() > 1 ? std::to_string(point) + "_" : "_") +
                                         (used == 3 ? axes[j] : "d" + std::to_string(j)));
        }
    }
    if (names_.empty()) fail("estimates nothing: name force fields in 'stiffness' or set effectorLoad=\"true\"");
}

ParameterEstimatorSettings AdaptiveObserver::makeSettings() const {
    const Eigen::Index q = static_cast<Eigen::Index>(fields_.size()), p = static_cast<Eigen::Index>(names_.size());
    ParameterEstimatorSettings s;
    s.initial = Eigen::VectorXd::Zero(p);
    s.uncertainty = Eigen::VectorXd::Constant(p, loadUncertainty.get());
    s.lower = Eigen::VectorXd::Constant(p, -loadBound.get());
    s.upper = Eigen::VectorXd::Constant(p, loadBound.get());
    s.initial.head(q).setOnes();
    s.uncertainty.head(q).setConstant(stiffnessUncertainty.get());
    s.lower.head(q).setConstant(stiffnessBounds.get()[0]);
    s.upper.head(q).setConstant(stiffnessBounds.get()[1]);
    s.measurementNoise = measurementNoise.get();
    s.forgetting = forgetting.get();
    s.minExcitation = minExcitation.get();
    s.outlierGate = outlierGate.get();
    s.maxStep = maxStep.get();
    return s;
}

std::unique_ptr<AdaptiveObserver::Run> AdaptiveObserver::makeRun() const { return std::make_unique<Run>(*this); }

void AdaptiveObserver::Run::begin(ConstraintSolverTask& observer) const {
    const Vec3 g = component_.gravity.get();
    if (g.isZero()) return;
    const fem::SoftBodyModel& model = component_.getSolver().getSolver().getModel();
    if (!model.hasMass()) throw std::runtime_error(component_.describe() + ": attribute 'gravity': the observer's body has no mass");
    Eigen::VectorXd weight(model.size());
    for (int i = 0; i < model.size(); ++i) weight[i] = model.lumpedMass[i] * g[i % 3];  // kg mm/s^2 = mN
    observer.setExternalLoad(weight);
}

ParameterUpdate AdaptiveObserver::Run::update(const Eigen::VectorXd& measured, const ConstraintSpace& space, ConstraintSolverTask& observer) {
    try {
        const auto& fields = component_.getForceFields();
        const Eigen::MatrixXd Phi = observer.calcParameterSensitivity(fields, component_.effectorLoad.get());
        ParameterUpdate update = estimator_.update(measured, space.deltaE, Phi);
        const Eigen::Index q = static_cast<Eigen::Index>(fields.size());
        for (Eigen::Index i = 0; i < q; ++i) observer.setStiffnessScale(*fields[static_cast<size_t>(i)], update.theta[i]);
        if (component_.effectorLoad.get()) observer.setEffectorLoad(update.theta.tail(update.theta.size() - q));
        return update;
    } catch (const std::exception& e) {
        throw std::runtime_error(component_.describe() + ": " + e.what());
    }
}

}  // namespace soro
