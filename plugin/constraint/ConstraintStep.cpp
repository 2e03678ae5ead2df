#include "constraint/ConstraintStep.h"

#include "constraint/PositionEffector.h"
#include "fem/Compliance.h"
#include "softbody/MechanicalObject.h"
#include "solver/SoftBodySolver.h"

#include <Eigen/Cholesky>

#include <cmath>

namespace soro {

ConstraintStep::ConstraintStep(const ConstraintSolver& component) : component_(component) {
    for (const Actuator* a : component.getActuators()) {
        commands_.push_back(a->getInitialCommand());
        limits_.push_back(a->getLimits());
        hasSparseStiffness_ = hasSparseStiffness_ || a->hasSparseStiffness();
    }
    space_->actuators = component.getActuators();
    space_->effectors = component.getEffectors();
    effectorRows_ = component.getEffectorRowCount();
    // The weight of each effector row, for the controllers (PositionEffector weight).
    space_->effectorWeight.resize(effectorRows_);
    int row = 0;
    for (const PositionEffector* e : component.getEffectors()) {
        space_->effectorWeight.segment(row, e->getRowCount()).setConstant(e->weight.get());
        row += e->getRowCount();
    }
}

Eigen::VectorXd ConstraintStep::calcExternalForce() const {
    Eigen::VectorXd f = component_.getSolver().getExternalForce();
    if (externalLoad_.size()) f += externalLoad_;
    if (effectorLoad_.size()) f += effectorLoad_;
    return f;
}

void ConstraintStep::checkEffectorLoadRows(const Eigen::VectorXd& rows) const {
    if (rows.size() != effectorRows_)
        throw std::invalid_argument(component_.describe() + ": an effector load of " + std::to_string(rows.size()) + " rows for " +
                                    std::to_string(effectorRows_) + " effector rows");
}

void ConstraintStep::setEffectorLoad(const Eigen::VectorXd& rows, const Eigen::VectorXd& x) {
    checkEffectorLoadRows(rows);
    effectorLoad_ = calcEffectorRows(x).transpose() * rows;
}

std::vector<Eigen::Index> ConstraintStep::findHeldActuators(const Eigen::VectorXd& lambda) const {
    std::vector<Eigen::Index> held;
    for (size_t i = 0; i < commands_.size(); ++i) {
        const Eigen::Index k = static_cast<Eigen::Index>(i);
        if (commands_[i].kind == ActuatorCommand::Kind::Displacement && lambda[k] > limits_[i].minForce && lambda[k] < limits_[i].maxForce)
            held.push_back(k);
    }
    return held;
}

Eigen::MatrixXd ConstraintStep::calcSensitivity(fem::CholmodSolver& factor, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda,
                                                const Eigen::MatrixXd& B) const {
    const Eigen::MatrixXd Ha = calcActuatorRows(x), He = calcEffectorRows(x);
    Eigen::MatrixXd J, G;
    calcGeometricStiffness(x, lambda, J, G);
    const fem::Compliance compliance = fem::calcCompliance(factor, Ha, He, nullptr, J, G);
    Eigen::MatrixXd U(B.rows(), B.cols());
    for (Eigen::Index j = 0; j < B.cols(); ++j) U.col(j) = compliance.solve(factor, B.col(j));
    Eigen::MatrixXd dy = He * U;
    // The held cables: their length does not change, their tension does.
    const std::vector<Eigen::Index> held = findHeldActuators(lambda);
    if (held.empty()) return dy;
    const Eigen::Index h = static_cast<Eigen::Index>(held.size());
    Eigen::MatrixXd Whh(h, h), Weh(He.rows(), h), HhU(h, B.cols());
    for (Eigen::Index r = 0; r < h; ++r) {
        for (Eigen::Index c = 0; c < h; ++c) Whh(r, c) = compliance.Waa(held[r], held[c]);
        Weh.col(r) = compliance.Wea.col(held[r]);
        HhU.row(r) = Ha.row(held[r]) * U;
    }
    dy -= Weh * Whh.ldlt().solve(HhU);
    return dy;
}

void ConstraintStep::setExternalLoad(const Eigen::VectorXd& f) {
    if (f.size() != component_.getSolver().getExternalForce().size())
        throw std::invalid_argument(component_.describe() + ": an external load of " + std::to_string(f.size()) + " values for " +
                                    std::to_string(component_.getSolver().getExternalForce().size()) + " DOFs");
    externalLoad_ = f;
}

// ---- Rows and values ----

Eigen::MatrixXd ConstraintStep::calcActuatorRows(const Eigen::VectorXd& x) const {
    const auto& actuators = component_.getActuators();
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(actuators.size()), x.size());
    for (size_t i = 0; i < actuators.size(); ++i) actuators[i]->addRow(x, H.middleRows(static_cast<Eigen::Index>(i), 1));
    return H;
}

Eigen::MatrixXd ConstraintStep::calcEffectorRows(const Eigen::VectorXd& x) const {
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(effectorRows_, x.size());
    int row = 0;
    for (const PositionEffector* e : component_.getEffectors()) {
        e->addRows(x, H.middleRows(row, e->getRowCount()));
        row += e->getRowCount();
    }
    return H;
}

Eigen::VectorXd ConstraintStep::calcShortening(const Eigen::VectorXd& x) const {
    const auto& actuators = component_.getActuators();
    Eigen::VectorXd d(static_cast<Eigen::Index>(actuators.size()));
    for (size_t i = 0; i < actuators.size(); ++i) d[i] = actuators[i]->calcDisplacement(x);
    return d;
}

Eigen::VectorXd ConstraintStep::calcEffectorValues(const Eigen::VectorXd& x) const {
    Eigen::VectorXd values(effectorRows_);
    int row = 0;
    for (const PositionEffector* e : component_.getEffectors()) {
        values.segment(row, e->getRowCount()) = e->calcValues(x);
        row += e->getRowCount();
    }
    return values;
}

Eigen::VectorXd ConstraintStep::calcCableLengths(const Eigen::VectorXd& x) const {
    const auto& actuators = component_.getActuators();
    Eigen::VectorXd lengths(static_cast<Eigen::Index>(actuators.size()));
    for (size_t i = 0; i < actuators.size(); ++i) lengths[i] = actuators[i]->calcMeasure(x);
    return lengths;
}

Eigen::VectorXd ConstraintStep::getEffectorGoals() const {
    Eigen::VectorXd goals(effectorRows_);
    int row = 0;
    for (const PositionEffector* e : component_.getEffectors()) {
        goals.segment(row, e->getRowCount()) = e->getGoalValues();
        row += e->getRowCount();
    }
    return goals;
}

void ConstraintStep::calcGeometricStiffness(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, Eigen::MatrixXd& J,
                                            Eigen::MatrixXd& G, bool denseOnly) const {
    const auto& actuators = component_.getActuators();
    auto taken = [&](const Actuator* a) { return !denseOnly || !a->hasSparseStiffness(); };
    Eigen::Index points = 0;
    for (const Actuator* a : actuators)
        if (taken(a)) points += a->getGeometricStiffnessRows();
    J = Eigen::MatrixXd::Zero(points, x.size());
    G = Eigen::MatrixXd::Zero(points, points);
    Eigen::Index at = 0;
    for (size_t i = 0; i < actuators.size(); ++i) {
        if (!taken(actuators[i])) continue;
        const Eigen::Index k = actuators[i]->getGeometricStiffnessRows();
        actuators[i]->calcGeometricStiffness(x, lambda[static_cast<Eigen::Index>(i)], J.middleRows(at, k), G.block(at, at, k, k));
        at += k;
    }
}

void ConstraintStep::addSparseStiffness(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, fem::SparseAssembler& K) const {
    const auto& actuators = component_.getActuators();
    sparseStiffnessSlots_.restart();
    for (size_t i = 0; i < actuators.size(); ++i)
        if (actuators[i]->hasSparseStiffness())
            actuators[i]->forEachStiffnessBlock(x, lambda[static_cast<Eigen::Index>(i)],
                                                [&](int a, int b, const Eigen::Matrix3d& B) { sparseStiffnessSlots_.add(K, a, b, B); });
}

Eigen::VectorXd ConstraintStep::setUpDynamicStep(DynamicStepper& stepper, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda) const {
    const auto& actuators = component_.getActuators();
    // The held tensions: a constant load lambda_i H_i(x)^T for the cables; a follower load for the
    // actuators with a stiffness of their own (cavities): f(x) = sum lambda_i H_i(x)^T,
    // K_f = -sum lambda_i d2 delta_i/dx2, P = -sum lambda_i delta_i(x).
    Eigen::VectorXd load = calcExternalForce();
    Eigen::MatrixXd row(1, x.size());
    std::vector<std::pair<const Actuator*, double>> followers;
    for (size_t i = 0; i < actuators.size(); ++i) {
        const double l = lambda[static_cast<Eigen::Index>(i)];
        if (l == 0) continue;
        if (actuators[i]->hasSparseStiffness()) {
            followers.emplace_back(actuators[i], l);
            continue;
        }
        row.setZero();
        actuators[i]->addRow(x, row);
        load += l * row.row(0).transpose();
    }
    if (!hasSparseStiffness_) return load;
    fem::FollowerLoad follower;
    if (!followers.empty()) {
        follower.addForce = [followers](const Eigen::VectorXd& at, Eigen::VectorXd& f) {
            Eigen::MatrixXd r(1, at.size());
            for (const auto& [a, l] : followers) {
                r.setZero();
                a->addRow(at, r);
                f += l * r.row(0).transpose();
            }
        };
        follower.forEachStiffnessBlock = [followers](const Eigen::VectorXd& at, const std::function<void(int, int, const fem::Mat3&)>& add) {
            for (const auto& [a, l] : followers) a->forEachStiffnessBlock(at, l, add);
        };
        follower.calcPotential = [followers](const Eigen::VectorXd& at) {
            double P = 0;
            for (const auto& [a, l] : followers) P -= l * a->calcDisplacement(at);
            return P;
        };
    }
    stepper.setFollowerLoad(std::move(follower));
    return load;
}

void ConstraintStep::addSparseStiffnessProduct(const Eigen::VectorXd& u, Eigen::VectorXd& out) const {
    if (sparseX_.size() == 0) return;
    const auto& actuators = component_.getActuators();
    for (size_t i = 0; i < actuators.size(); ++i)
        if (actuators[i]->hasSparseStiffness())
            actuators[i]->forEachStiffnessBlock(sparseX_, sparseLambda_[static_cast<Eigen::Index>(i)], [&](int a, int b, const Eigen::Matrix3d& B) {
                out.segment<3>(3 * a) += B * u.segment<3>(3 * b);
            });
}

// ---- Linearization and actuation ----

fem::Compliance ConstraintStep::linearize(SoftBodyStepper& stepper, const Eigen::VectorXd& x, const Eigen::VectorXd* residual,
                                          Eigen::VectorXd* z, const Eigen::VectorXd* tensions, bool refactor) {
    // The operator's factor: with the sparse actuators' stiffness (a cavity's) in it when the
    // tensions are given and the body is quasi-static, so that only the others go by Woodbury.
    fem::CholmodSolver* factor;
    QuasiStaticStepper* quasiStatic = stepper.asQuasiStatic();
    bool sparseInFactor = false;
    ConstraintSpace& space = updSpace();
    {
        PhaseTimer timer(space.timing.factorization);
        if (refactor && tensions && hasSparseStiffness_ && quasiStatic) {
            auto addStiffness = [&](fem::SparseAssembler& K) { addSparseStiffness(x, *tensions, K); };
            factor = &quasiStatic->updOperatorFactor(x, addStiffness, sparseInFactor);
            sparseX_ = sparseInFactor ? x : Eigen::VectorXd();
            sparseLambda_ = sparseInFactor ? *tensions : Eigen::VectorXd();
        } else {
            factor = refactor ? &stepper.updOperatorFactor(x) : &stepper.updLastFactor();
            if (refactor) sparseX_.resize(0);
        }
    }
    // The rows at x (and the actuators' stiffness not in the factor).
    Eigen::MatrixXd Ha, He, J, G;
    {
        PhaseTimer timer(space.timing.rows);
        Ha = calcActuatorRows(x);
        He = calcEffectorRows(x);
        if (tensions) calcGeometricStiffness(x, *tensions, J, G, sparseInFactor);
    }
    // Y, W and delta_free in one multi-column solve.
    PhaseTimer timer(space.timing.compliance);
    fem::Compliance c = fem::calcCompliance(*factor, Ha, He, residual, J, G);
    space.Waa = std::move(c.Waa);
    space.Wea = std::move(c.Wea);
    space.deltaAFree = calcShortening(x);
    space.deltaEFree = calcEffectorValues(x);
    if (residual) {
        *z = std::move(c.z);
        space.deltaAFree += Ha * *z;
        space.deltaEFree += He * *z;
    }
    return c;
}

Eigen::VectorXd ConstraintStep::solveTensions(const Eigen::VectorXd& lambdaPrev, const Eigen::VectorXd& deltaAPrev) {
    ConstraintSpace& space = updSpace();
    const fem::ActuationProblem problem = fem::setUpActuation(space.Waa, space.deltaAFree, lambdaPrev, deltaAPrev, commands_, limits_);
    // Displacement targets need W_aa nonsingular on the cables they drive.
    const fem::TargetDependence dependence = fem::findDependentTargets(space.Waa, problem);
    if (dependence.dependent) {
        std::string names;
        for (int i : dependence.along) names += (names.empty() ? "" : ", ") + component_.getActuators()[i]->describe();
        if (dependence.indefinite)
            throw StepFailure(component_.describe() + ": W_aa is not positive definite at sample " + std::to_string(sampleIndex_) +
                              " (smallest eigenvalue " + formatValue(dependence.smallest) + ", largest " + formatValue(dependence.largest) +
                              " mm/mN, along " + names +
                              "): the body's tangent with the cables' geometric stiffness is indefinite there (the "
                              "robot buckling or snapping through under the tensions?)");
        throw std::runtime_error(component_.describe() + ": W_aa is singular at sample " + std::to_string(sampleIndex_) +
                                 " (smallest eigenvalue " + formatValue(dependence.smallest) + ", largest " +
                                 formatValue(dependence.largest) + " mm/mN): the rows of " + names +
                                 " are linearly dependent (for example two cables along the same path), so their tensions are undetermined");
    }
    // The box QP.
    fem::Actuation actuation;
    try {
        actuation = fem::solveActuation(space.Waa, problem, lambdaPrev, component_.maxIterations.get());
    } catch (const std::invalid_argument& e) {
        throw std::runtime_error(component_.describe() + ": " + e.what());
    }
    if (!actuation.qp.converged)
        throw std::runtime_error(component_.describe() + ": the actuation QP did not converge in " + std::to_string(actuation.qp.iterations) +
                                 " iterations (KKT residual " + formatValue(actuation.qp.kktResidual) + ")");
    space.solverIterations = actuation.qp.iterations;
    space.solverResidual = actuation.qp.kktResidual;
    space.saturated = actuation.saturated;
    return actuation.lambda;
}

// ---- Results ----

void ConstraintStep::setResults(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, const SampleInfo& sample) {
    ConstraintSpace& space = updSpace();
    space.lambda = lambda;
    space.deltaA = calcShortening(x);
    space.deltaE = calcEffectorValues(x);
    space.cableLength = calcCableLengths(x);
    space.effectorGoal = getEffectorGoals();
    space.sample = sample.index;
    space.time = sample.time;
}

}  // namespace soro
