#include "constraint/FactorReuse.h"

#include "constraint/PositionEffector.h"
#include "softbody/MechanicalObject.h"
#include "solver/SoftBodySolver.h"

#include <algorithm>
#include <cmath>

namespace soro {

FactorReuse::FactorReuse(ConstraintStep& step, DynamicStepper& stepper, DynamicStepper* checkStepper)
    : step_(step), component_(step.getComponent()), stepper_(stepper), checkStepper_(checkStepper) {}

void FactorReuse::atInitialSample(const Eigen::VectorXd& x) {
    step_.linearize(stepper_, x);
    // That factor is A(x_0), the operator of the first step.
    xRefactored_ = x;
    keepDeformationAtFactor(x);
    samplesOnFactor_ = 0;
    step_.updSpace().refactored = true;
}

Eigen::VectorXd FactorReuse::solveSample(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& lambdaPrev,
                                         const Eigen::VectorXd& deltaAPrev, double& checkMs) {
    ConstraintSpace& space = step_.updSpace();
    const int m = step_.getActuatorCount();
    const Eigen::VectorXd load = step_.setUpDynamicStep(stepper_, x, lambdaPrev);
    if (checkStepper_) step_.setUpDynamicStep(*checkStepper_, x, lambdaPrev);
    const Eigen::VectorXd xStart = x;
    // Refresh the factor at x_k when refactorEvery / refactorDisplacement / complianceTolerance say so.
    const double strain = calcDeformationChangeSinceFactor(x);
    if (needsRefactor(x, strain)) {
        // complianceTolerance without the point compliance: the held and the new factor's W_ea at
        // the rows of x_k (two m-column solves, at refreshes only).
        const bool measureByRows = component_.complianceTolerance.get() > 0 && !usesPointCompliance() && xRefactored_.size();
        auto calcWea = [&] {
            PhaseTimer timer(space.timing.compliance);
            return Eigen::MatrixXd(step_.calcEffectorRows(x) *
                                   stepper_.updLastFactor().solve(Eigen::MatrixXd(step_.calcActuatorRows(x).transpose())));
        };
        const Eigen::MatrixXd heldWea = measureByRows ? calcWea() : Eigen::MatrixXd();
        {
            PhaseTimer timer(space.timing.factorization);
            stepper_.refactorAt(x);
        }
        if (measureByRows) factorJump_ = fem::relativeDifference(heldWea, calcWea());
        xRefactored_ = x;
        keepDeformationAtFactor(x);
        samplesOnFactor_ = 0;
        space.refactored = true;
    }
    ++samplesOnFactor_;
    // The implicit step with the tensions held, on the held factor.
    {
        PhaseTimer timer(space.timing.freeMotion);
        stepper_.stepWithHeldFactor(x, v, load);
    }
    // W: exact mode by a multi-column solve; reuse: from the held compliance (the same W).
    Eigen::MatrixXd Y, ha;
    if (usesPointCompliance()) ha = linearizeWithPointCompliance(x);
    else Y = step_.linearize(stepper_, x).Y;  // with the factor held (the step's)
    if (space.refactored) adaptAllowedDeformationChange(strain);
    if (checkStepper_) {
        const Clock::time_point checkStart = Clock::now();
        space.complianceError = calcComplianceError(xStart, x);
        checkMs = msSince(checkStart);
    }
    // The actuation and the correction with the same A (Eq. 9).
    Eigen::VectorXd lambda = lambdaPrev;
    if (m > 0) {
        PhaseTimer timer(space.timing.actuation);
        lambda = step_.solveTensions(lambdaPrev, deltaAPrev);
        const Eigen::VectorXd dLambda = lambda - lambdaPrev;
        stepper_.correct(x, v, Y.size() ? Eigen::VectorXd(Y * dLambda) : Eigen::VectorXd(held_.compliance.Z * (ha.transpose() * dLambda)));
    }
    return lambda;
}

// ---- When to refactor ----

double FactorReuse::calcMotionSinceFactor(const Eigen::VectorXd& x) const {
    double largest = 0;
    for (Eigen::Index i = 0; i + 2 < x.size(); i += 3)
        largest = std::max(largest, (x.segment<3>(i) - xRefactored_.segment<3>(i)).squaredNorm());
    return std::sqrt(largest);
}

// The largest change of an element's deformation gradient since the held factor was made,
// max_e max_ij |F_e(x) - F_e(x_factor)| (infinite if none; 0 without complianceTolerance).
double FactorReuse::calcDeformationChangeSinceFactor(const Eigen::VectorXd& x) const {
    if (component_.complianceTolerance.get() <= 0) return 0;
    if (deformationAtFactor_.empty()) return std::numeric_limits<double>::infinity();
    return elements_->calcLargestDeformationChange(x, deformationAtFactor_);
}

void FactorReuse::keepDeformationAtFactor(const Eigen::VectorXd& x) {
    if (component_.complianceTolerance.get() <= 0) return;
    if (!elements_) {
        const fem::SoftBodyModel& model = component_.getSolver().getModel();
        elements_ = std::make_unique<fem::TetElements>(component_.getSolver().getBody().getRestPositions(), model.tetrahedra);
    }
    deformationAtFactor_.resize(static_cast<size_t>(elements_->getNumElements()));
    for (int e = 0; e < elements_->getNumElements(); ++e) deformationAtFactor_[e] = elements_->calcDeformationGradient(x, e);
}

bool FactorReuse::needsRefactor(const Eigen::VectorXd& x, double deformationChange) const {
    if (xRefactored_.size() != x.size() || samplesOnFactor_ >= component_.refactorEvery.get()) return true;
    const double limit = component_.refactorDisplacement.get();
    if (limit > 0 && calcMotionSinceFactor(x) > limit) return true;
    return component_.complianceTolerance.get() > 0 && deformationChange > allowedChange_;
}

// After a factorization made once the deformation gradients had changed by d: the drift rate
// r = factorJump_ / d sets the change allowed until the next, 0.8 tolerance / r, at most twice d
// (so that a rate that grows is measured again soon).
void FactorReuse::adaptAllowedDeformationChange(double deformationChange) {
    const double tolerance = component_.complianceTolerance.get();
    if (tolerance <= 0 || !std::isfinite(deformationChange) || deformationChange <= 0 || !std::isfinite(factorJump_)) return;
    const double rate = factorJump_ / deformationChange;
    allowedChange_ = rate > 0 ? std::min(0.8 * tolerance / rate, 2 * deformationChange) : 2 * deformationChange;
}

// ---- The point compliance ----

// Its refresh costs a solve with 3P columns, the other way one with m columns at every sample.
bool FactorReuse::usesPointCompliance() {
    if (component_.refactorEvery.get() == 1 || component_.getHeldCompliance() == ConstraintSolver::HeldCompliance::Solve) return false;
    if (component_.getHeldCompliance() == ConstraintSolver::HeldCompliance::Points) return true;
    if (held_.Jt.size() == 0) setUpPointCompliance(component_.getSolver().getBody().getRestPositions().size());
    return held_.Jt.cols() <= 4 * static_cast<Eigen::Index>(component_.getActuators().size());
}

int FactorReuse::pointSlot(const ConstraintPoints& points, int index) {
    for (size_t k = 0; k < held_.points.size(); ++k)
        if (&held_.points[k].first->getPointsObject() == &points.getPointsObject() && held_.points[k].second == index)
            return static_cast<int>(k);
    held_.points.push_back({&points, index});
    return static_cast<int>(held_.points.size()) - 1;
}

// The distinct points of the cables and effectors and J_P^T, the map from the body DOFs to them.
void FactorReuse::setUpPointCompliance(Eigen::Index dofs) {
    for (const Actuator* a : component_.getActuators()) {
        std::vector<int> slots;
        for (int i : a->getSelectedPoints()) slots.push_back(pointSlot(a->getPoints(), i));
        held_.cableSlots.push_back(slots);
    }
    for (const PositionEffector* e : component_.getEffectors()) {
        std::vector<int> slots;
        for (int i : e->getSelectedPoints()) slots.push_back(pointSlot(e->getPoints(), i));
        held_.effectorSlots.push_back(slots);
    }
    const auto P = static_cast<Eigen::Index>(held_.points.size());
    held_.Jt = Eigen::MatrixXd::Zero(dofs, 3 * P);
    for (Eigen::Index k = 0; k < P; ++k) {
        const auto& [points, index] = held_.points[static_cast<size_t>(k)];
        Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(3, 3 * points->size());
        unit.middleCols<3>(3 * index).setIdentity();
        Eigen::MatrixXd rows = Eigen::MatrixXd::Zero(3, dofs);
        points->addRowsToBody(unit, rows);
        held_.Jt.middleCols<3>(3 * k) = rows.transpose();
    }
}

// h_a (m x 3P) and h_e (e x 3P) at x.
void FactorReuse::calcPointRows(const Eigen::VectorXd& x, Eigen::MatrixXd& ha, Eigen::MatrixXd& he) const {
    const auto& actuators = component_.getActuators();
    ha = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(actuators.size()), held_.Jt.cols());
    for (size_t i = 0; i < actuators.size(); ++i) {
        const Eigen::VectorXd r = actuators[i]->calcPointRow(x);
        for (size_t k = 0; k < held_.cableSlots[i].size(); ++k)
            ha.block<1, 3>(static_cast<Eigen::Index>(i), 3 * held_.cableSlots[i][k]) += r.segment<3>(3 * static_cast<Eigen::Index>(k)).transpose();
    }
    he = Eigen::MatrixXd::Zero(component_.getEffectorRowCount(), held_.Jt.cols());
    Eigen::Index row = 0;
    for (size_t j = 0; j < component_.getEffectors().size(); ++j) {
        const Eigen::MatrixXd r = component_.getEffectors()[j]->getPointRows();
        for (size_t k = 0; k < held_.effectorSlots[j].size(); ++k)
            he.block(row, 3 * held_.effectorSlots[j][k], r.rows(), 3) += r.middleCols<3>(3 * static_cast<Eigen::Index>(k));
        row += r.rows();
    }
}

// W_aa, W_ea and delta_free at x_free from the held factor's point compliance; returns h_a.
Eigen::MatrixXd FactorReuse::linearizeWithPointCompliance(const Eigen::VectorXd& x) {
    ConstraintSpace& space = step_.updSpace();
    if (held_.Jt.size() == 0) setUpPointCompliance(x.size());
    Eigen::MatrixXd ha, he;
    {
        PhaseTimer timer(space.timing.rows);
        calcPointRows(x, ha, he);
    }
    PhaseTimer timer(space.timing.compliance);
    Eigen::MatrixXd heldWea;  // the held factor's W_ea at this refresh's rows
    if (space.refactored || !held_.valid) {
        // complianceTolerance: how far the held W_ea had drifted, at this sample's rows.
        factorJump_ = std::numeric_limits<double>::quiet_NaN();
        if (held_.valid) heldWea = he * (held_.compliance.C * ha.transpose());
        held_.compliance = fem::calcPointCompliance(stepper_.updOperatorFactor(x), held_.Jt);
        held_.valid = true;
    }
    fem::calcPointW(held_.compliance.C, ha, he, space.Waa, space.Wea);
    if (space.refactored && heldWea.size()) factorJump_ = fem::relativeDifference(heldWea, space.Wea);
    space.deltaAFree = step_.calcShortening(x);
    space.deltaEFree = step_.calcEffectorValues(x);
    return ha;
}

// checkCompliance: ||W_ea - W_ea,exact|| / ||W_ea,exact|| (Frobenius), the exact W_ea with the
// operator of this sample's step, A(x_k), and the rows at x_free.
double FactorReuse::calcComplianceError(const Eigen::VectorXd& xStart, const Eigen::VectorXd& xFree) {
    fem::CholmodSolver& exact = checkStepper_->updOperatorFactor(xStart);
    const Eigen::MatrixXd Y = exact.solve(Eigen::MatrixXd(step_.calcActuatorRows(xFree).transpose()));
    const Eigen::MatrixXd W = step_.calcEffectorRows(xFree) * Y;
    return fem::relativeDifference(step_.getSpace().Wea, W);
}

}  // namespace soro
