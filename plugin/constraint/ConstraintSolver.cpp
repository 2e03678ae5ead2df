#include "constraint/ConstraintSolver.h"

#include "constraint/PositionEffector.h"
#include "core/DiscreteState.h"
#include "core/Sample.h"
#include "core/Scene.h"
#include "fem/BoxQP.h"
#include "fem/TetElements.h"
#include "softbody/MechanicalObject.h"
#include "solver/EulerImplicitSolver.h"
#include "solver/SoftBodySolver.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <ostream>
#include <stdexcept>

namespace soro {

std::ostream& operator<<(std::ostream& out, const ConstraintState& s) {
    return out << "ConstraintState(" << s.lambda.size() << " actuators)";
}

namespace {

void collect(const Node& node, std::vector<Component*>& out) {
    for (const auto& c : node.getComponents()) out.push_back(c.get());
    for (const auto& child : node.getChildren()) collect(*child, out);
}

}  // namespace

void ConstraintSolver::init(Scene& scene) {
    // The soft-body solver of this node drives the free motion.
    for (const auto& c : getNode()->getComponents())
        if (auto* s = dynamic_cast<SoftBodySolver*>(c.get())) {
            scene.requireInitialized(*s);
            solver_ = s;
        }
    if (!solver_) fail("needs a StaticSolver or EulerImplicitSolver in its node (" + getNode()->getPath() + ")");
    if (refactorEvery.get() == 1) {
        if (refactorDisplacement.get() > 0) fail(refactorDisplacement, "has no effect unless refactorEvery > 1");
        if (checkCompliance.get()) fail(checkCompliance, "has no effect unless refactorEvery > 1");
        if (complianceTolerance.get() > 0) fail(complianceTolerance, "has no effect unless refactorEvery > 1");
        if (heldCompliance.get() != "auto") fail(heldCompliance, "has no effect unless refactorEvery > 1");
    } else {
        const auto* euler = dynamic_cast<const EulerImplicitSolver*>(solver_);
        if (!euler)
            fail(refactorEvery, "factor reuse needs an EulerImplicitSolver in the node; " + solver_->describe() +
                                    " is quasi-static (its Newton iterations refactor at every iteration)");
        if (euler->newtonIterations.get() != 1 || euler->substeps.get() != 1)
            fail(refactorEvery, "factor reuse needs one linearized implicit step per sample, but " + euler->describe() +
                                    " has newtonIterations=" + std::to_string(euler->newtonIterations.get()) +
                                    " and substeps=" + std::to_string(euler->substeps.get()));
    }

    // Actuators and effectors of this node and below, on this body.
    std::vector<Component*> components;
    collect(*getNode(), components);
    for (Component* c : components) {
        auto* cable = dynamic_cast<CableBase*>(c);
        auto* effector = dynamic_cast<PositionEffector*>(c);
        if (!cable && !effector) continue;
        scene.requireInitialized(*c);
        const ConstraintPoints& points = cable ? cable->getPoints() : effector->getPoints();
        if (&points.getBody() != &solver_->getBody())
            c->fail("acts on " + points.getBody().describe() + ", not on the body of " + describe() + " (" +
                    solver_->getBody().describe() + ")");
        if (points.getMapping() &&
            std::find(mappedPoints_.begin(), mappedPoints_.end(), &points.getPointsObject()) == mappedPoints_.end())
            mappedPoints_.push_back(&points.getPointsObject());
        if (cable) actuators_.push_back(cable);
        else effectors_.push_back(effector);
    }
    if (actuators_.empty() && effectors_.empty())
        fail("found no CableConstraint, CableActuator or PositionEffector in " + getNode()->getPath() + " or below");
    if (checkCompliance.get() && (effectors_.empty() || actuators_.empty()))
        fail(checkCompliance, "compares W_ea: needs at least one actuator and one PositionEffector");
    if (complianceTolerance.get() > 0 && (effectors_.empty() || actuators_.empty()))
        fail(complianceTolerance, "measures the drift of W_ea: needs at least one actuator and one PositionEffector");
}

void ConstraintSolver::addToSystem(SystemBuilder& builder) {
    ConstraintState initial;
    initial.lambda = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(actuators_.size()));
    initial.deltaA = Eigen::VectorXd::Zero(initial.lambda.size());
    for (size_t i = 0; i < actuators_.size(); ++i) {
        ActuatorCommand c = actuators_[i]->getInitialCommand();
        if (c.kind == ActuatorCommand::Kind::Force)
            initial.lambda[i] = std::clamp(c.value, actuators_[i]->minForce.get(), actuators_[i]->maxForce.get());
    }
    variable_ = DiscreteState<ConstraintState>::add(builder, initial);
}

const ConstraintState& ConstraintSolver::getState(const SimTK::State& state) const { return variable_->get(state); }

int ConstraintSolver::getEffectorRowCount() const {
    int rows = 0;
    for (const PositionEffector* e : effectors_) rows += e->getRowCount();
    return rows;
}

ConstraintState& ConstraintSolver::updState(SimTK::State& state) const { return variable_->upd(state); }

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

// Adds the wall time of its scope to a counter (ms).
class PhaseTimer {
public:
    explicit PhaseTimer(double& counter) : counter_(counter), start_(Clock::now()) {}
    ~PhaseTimer() { counter_ += msSince(start_); }

private:
    double& counter_;
    Clock::time_point start_;
};

class Task : public ConstraintSolverTask {
public:
    Task(const ConstraintSolver& component, double dt)
        : component_(component), stepper_(component.getSolver().makeStepper(dt)) {
        for (const CableBase* a : component.getActuators()) commands_.push_back(a->getInitialCommand());
        space_.actuators = component.getActuators();
        space_.effectors = component.getEffectors();
        effectorRows_ = component.getEffectorRowCount();
        if (component.checkCompliance.get()) checkStepper_ = component.getSolver().makeStepper(dt);
    }
    Phase getPhase() const override { return Phase::Solve; }
    const ConstraintSpace& getConstraintSpace() const override { return space_; }
    void setCommand(int actuator, const ActuatorCommand& command) override { commands_.at(actuator) = command; }
    void setExternalLoad(const Eigen::VectorXd& f) override {
        if (f.size() != component_.getSolver().getExternalForce().size())
            throw std::invalid_argument(component_.describe() + ": an external load of " + std::to_string(f.size()) + " values for " +
                                        std::to_string(component_.getSolver().getExternalForce().size()) + " DOFs");
        externalLoad_ = f;
    }
    void setPointMasses(const std::vector<fem::PointMass>& masses) override {
        try {
            stepper_->setPointMasses(masses);
            if (checkStepper_) checkStepper_->setPointMasses(masses);
        } catch (const std::exception& e) {
            throw std::runtime_error(component_.describe() + ": " + e.what());
        }
        xRefactored_.resize(0);  // a held factor has not the new inertia
    }
    void setHold(bool hold) override { hold_ = hold; }

    void atSample(const SampleInfo& sample, SimTK::State& state) override {
        if (hold_ && sample.index > 0) return;
        const MechanicalObject& body = component_.getSolver().getBody();
        SoftBodyState& bodyState = body.updState(state);
        ConstraintState& constraints = component_.updState(state);
        Eigen::VectorXd x = bodyState.x, v = bodyState.v;
        const Eigen::VectorXd lambdaPrev = constraints.lambda;
        const int m = static_cast<int>(commands_.size());
        Eigen::VectorXd lambda = lambdaPrev;
        space_.saturated.assign(m, false);
        space_.newtonIterations = 0;
        space_.timing = {};
        space_.refactored = false;
        space_.complianceError = std::numeric_limits<double>::quiet_NaN();
        sampleIndex_ = sample.index;
        const Clock::time_point start = Clock::now();
        double checkMs = 0;

        Eigen::VectorXd r;
        if (sample.index == 0) {
            // The initial sample: the constraint space at rest, no motion.
            linearize(x, nullptr);
            if (stepper_->canReuseFactor()) {
                // That factor is A(x_0), the operator of the first step.
                xRefactored_ = x;
                keepDeformationAtFactor(x);
                samplesOnFactor_ = 0;
                space_.refactored = true;
            }
        } else if (stepper_->calcResidual(x, calcExternalForce(), r)) {
            // Quasi-static: Newton on the coupled problem f_ext + f(x) + H(x)^T lambda = 0 with the
            // actuator conditions; its first iteration is the free motion of design.md with the
            // tensions held, each one solves the box QP on the linearization (Eq. 4-5, 9).
            solveWithContinuation(x, lambda, constraints.deltaA, sample);
        } else if (stepper_->canReuseFactor()) {
            // Dynamic, one linearized implicit step with the tensions held on the factor held
            // (refreshed at x_k when refactorEvery / refactorDisplacement / complianceTolerance say
            // so), then the correction with that same A (Eq. 9).
            Eigen::VectorXd load = calcExternalForce();
            if (m > 0) load += calcActuatorRows(x).transpose() * lambdaPrev;
            const Eigen::VectorXd xStart = x;
            const double strain = calcDeformationChangeSinceFactor(x);
            if (needsRefactor(x, strain)) {
                // complianceTolerance without the point compliance: the held and the new factor's
                // W_ea at the rows of x_k (two m-column solves, at refreshes only).
                const bool measureByRows = component_.complianceTolerance.get() > 0 && !usesPointCompliance() && xRefactored_.size();
                auto calcWea = [&] {
                    PhaseTimer timer(space_.timing.compliance);
                    return Eigen::MatrixXd(calcEffectorRows(x) * stepper_->updLastFactor().solve(Eigen::MatrixXd(calcActuatorRows(x).transpose())));
                };
                const Eigen::MatrixXd heldWea = measureByRows ? calcWea() : Eigen::MatrixXd();
                {
                    PhaseTimer timer(space_.timing.factorization);
                    stepper_->refactorAt(x);
                }
                if (measureByRows) factorJump_ = relativeDifference(heldWea, calcWea());
                xRefactored_ = x;
                keepDeformationAtFactor(x);
                samplesOnFactor_ = 0;
                space_.refactored = true;
            }
            ++samplesOnFactor_;
            {
                PhaseTimer timer(space_.timing.freeMotion);
                stepper_->stepWithHeldFactor(x, v, load);
            }
            // Exact mode: Y by a multi-column solve; reuse: from the held compliance (same W).
            Eigen::MatrixXd Y, ha;
            if (usesPointCompliance()) ha = linearizeWithPointCompliance(x);
            else Y = linearize(x, nullptr);  // with the factor held (the step's)
            if (space_.refactored) adaptAllowedDeformationChange(strain);
            if (checkStepper_) {
                const Clock::time_point checkStart = Clock::now();
                space_.complianceError = calcComplianceError(xStart, x);
                checkMs = msSince(checkStart);
            }
            if (m > 0) {
                PhaseTimer timer(space_.timing.actuation);
                lambda = solveTensions(lambdaPrev, constraints.deltaA);
                const Eigen::VectorXd dLambda = lambda - lambdaPrev;
                stepper_->correct(x, v, Y.size() ? Eigen::VectorXd(Y * dLambda) : Eigen::VectorXd(held_.Z * (ha.transpose() * dLambda)));
            }
        } else {
            // Dynamic: per substep (one unless the solver sub-steps), an implicit step with the
            // current tensions held, W with that step's A, the actuation, the correction in A
            // (Eq. 9), so the tensions act on every substep; the commands and the rate limit (from
            // delta_a,k) are the sample's. Holding the tensions over all substeps and correcting
            // only in the last one applies the correcting tension substeps times over and diverges
            // with displacement targets.
            for (int s = 0; s < stepper_->getSubsteps(); ++s) {
                const Eigen::VectorXd lambdaStart = lambda;
                Eigen::VectorXd load = calcExternalForce();
                if (m > 0) load += calcActuatorRows(x).transpose() * lambdaStart;
                {
                    PhaseTimer timer(space_.timing.freeMotion);
                    stepper_->freeMotionSubstep(x, v, load);
                }
                Eigen::MatrixXd Y = linearize(x, nullptr);
                if (m > 0) {
                    PhaseTimer timer(space_.timing.actuation);
                    lambda = solveTensions(lambdaStart, constraints.deltaA);
                    stepper_->correct(x, v, Y * (lambda - lambdaStart));
                }
            }
        }

        // The solved state checked (finite, no inverted element; finite tensions) before it is used.
        if (sample.index > 0) {
            component_.getSolver().checkSolvedState(x, v, component_);
            for (int i = 0; i < m; ++i)
                if (!std::isfinite(lambda[i]))
                    throw std::runtime_error(component_.describe() + ": the tension of " + component_.getActuators()[i]->describe() +
                                             " is not finite (" + formatValue(lambda[i]) + " mN)");
        }

        // The measured results at x_{k+1}.
        space_.lambda = lambda;
        space_.deltaA = calcShortening(x);
        space_.deltaE = calcEffectorValues(x);
        space_.cableLength.resize(m);
        for (int i = 0; i < m; ++i) space_.cableLength[i] = component_.getActuators()[i]->calcLength(x);
        space_.effectorGoal.resize(effectorRows_);
        int row = 0;
        for (const PositionEffector* e : component_.getEffectors()) {
            space_.effectorGoal.segment(row, e->getRowCount()) = e->getGoalValues();
            row += e->getRowCount();
        }
        space_.sample = sample.index;
        space_.time = sample.time;
        // Back into the State: the body, the tensions, the mapped points.
        bodyState.x = x;
        if (sample.index > 0 && !r.size()) bodyState.v = v;
        if (r.size()) bodyState.v.setZero();
        constraints.lambda = lambda;
        constraints.deltaA = space_.deltaA;
        updateMappedPoints(state, x);
        space_.timing.total = msSince(start) - checkMs;
    }

private:
    // f_ext of the solver (gravity, constant loads) plus the run's external load, if any.
    Eigen::VectorXd calcExternalForce() const {
        const Eigen::VectorXd& fixed = component_.getSolver().getExternalForce();
        return externalLoad_.size() ? Eigen::VectorXd(fixed + externalLoad_) : fixed;
    }
    Eigen::VectorXd externalLoad_;  // setExternalLoad (3n, mN); empty: none
    bool hold_ = false;             // setHold

    // ||A - B||_F / ||B||_F, how far A is from B (not finite when B is zero).
    static double relativeDifference(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) { return (A - B).norm() / B.norm(); }

    // Factor reuse: the largest node motion since the held factor was made (mm).
    double calcMotionSinceFactor(const Eigen::VectorXd& x) const {
        double largest = 0;
        for (Eigen::Index i = 0; i + 2 < x.size(); i += 3)
            largest = std::max(largest, (x.segment<3>(i) - xRefactored_.segment<3>(i)).squaredNorm());
        return std::sqrt(largest);
    }

    // complianceTolerance: the largest change of an element's deformation gradient since the held
    // factor was made, max_e max_ij |F_e(x) - F_e(x_factor)| (infinite if none; 0 without the
    // tolerance). It measures what the operator depends on, rotations and strains element by
    // element, where the node motion is dominated by rigid swinging.
    double calcDeformationChangeSinceFactor(const Eigen::VectorXd& x) const {
        if (component_.complianceTolerance.get() <= 0) return 0;
        if (deformationAtFactor_.empty()) return std::numeric_limits<double>::infinity();
        return elements_->calcLargestDeformationChange(x, deformationAtFactor_);
    }
    void keepDeformationAtFactor(const Eigen::VectorXd& x) {
        if (component_.complianceTolerance.get() <= 0) return;
        if (!elements_) {
            const fem::SoftBodyModel& model = component_.getSolver().getModel();
            elements_ = std::make_unique<fem::TetElements>(component_.getSolver().getBody().getRestPositions(), model.tetrahedra);
        }
        deformationAtFactor_.resize(static_cast<size_t>(elements_->getNumElements()));
        for (int e = 0; e < elements_->getNumElements(); ++e) deformationAtFactor_[e] = elements_->calcDeformationGradient(x, e);
    }

    // Factor reuse: refactor before this sample's step from x, the elements' deformation
    // gradients having changed this much?
    bool needsRefactor(const Eigen::VectorXd& x, double deformationChange) const {
        if (xRefactored_.size() != x.size() || samplesOnFactor_ >= component_.refactorEvery.get()) return true;
        const double limit = component_.refactorDisplacement.get();
        if (limit > 0 && calcMotionSinceFactor(x) > limit) return true;
        return component_.complianceTolerance.get() > 0 && deformationChange > allowedChange_;
    }

    // complianceTolerance: after a factorization made once the deformation gradients had changed
    // by d, with the held W_ea and the new one at this sample's rows (factorJump_, the relative
    // difference the held factor had reached): the drift rate r = factorJump_ / d sets the change
    // allowed until the next factorization, 0.8 tolerance / r, at most twice d (so that a rate
    // that grows is measured again soon).
    void adaptAllowedDeformationChange(double deformationChange) {
        const double tolerance = component_.complianceTolerance.get();
        if (tolerance <= 0 || !std::isfinite(deformationChange) || deformationChange <= 0 || !std::isfinite(factorJump_)) return;
        const double rate = factorJump_ / deformationChange;
        allowedChange_ = rate > 0 ? std::min(0.8 * tolerance / rate, 2 * deformationChange) : 2 * deformationChange;
    }

    // Factor reuse: the compliance of the held factor on the constraint points. Every row is
    // h J with h on the points the cables and effectors use (changing with x) and J the fixed
    // map from the body DOFs to those points (barycentric, or the identity on body nodes), so
    //   Z = A^-1 J^T (3n x 3P),  C = J Z (3P x 3P),  W = h C h^T,  Y dlambda = Z (h_a^T dlambda)
    // equal H A^-1 H^T and A^-1 H_a^T dlambda with that factor. Z and C are made once per
    // factorization (one 3P-column solve); a sample then needs no solve beyond its step's.
    struct PointCompliance {
        std::vector<std::pair<const ConstraintPoints*, int>> points;  // P distinct (point set, index)
        std::vector<std::vector<int>> cableSlots, effectorSlots;      // each one's points -> slots
        Eigen::MatrixXd Jt;                                           // 3n x 3P
        Eigen::MatrixXd Z, C;
        bool valid = false;
    };

    // Factor reuse with the point compliance: its refresh costs a solve with 3P columns, the other
    // way one with m columns at every sample.
    bool usesPointCompliance() {
        if (component_.refactorEvery.get() == 1 || component_.heldCompliance.get() == "solve") return false;
        if (component_.heldCompliance.get() == "points") return true;
        if (held_.Jt.size() == 0) setUpPointCompliance(component_.getSolver().getBody().getRestPositions().size());
        return held_.Jt.cols() <= 4 * static_cast<Eigen::Index>(component_.getActuators().size());
    }

    int pointSlot(const ConstraintPoints& points, int index) {
        for (size_t k = 0; k < held_.points.size(); ++k)
            if (&held_.points[k].first->getPointsObject() == &points.getPointsObject() && held_.points[k].second == index)
                return static_cast<int>(k);
        held_.points.push_back({&points, index});
        return static_cast<int>(held_.points.size()) - 1;
    }

    void setUpPointCompliance(Eigen::Index dofs) {
        for (const CableBase* a : component_.getActuators()) {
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
    void calcPointRows(const Eigen::VectorXd& x, Eigen::MatrixXd& ha, Eigen::MatrixXd& he) const {
        const auto& actuators = component_.getActuators();
        ha = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(actuators.size()), held_.Jt.cols());
        for (size_t i = 0; i < actuators.size(); ++i) {
            const Eigen::VectorXd r = actuators[i]->calcPointRow(x);
            for (size_t k = 0; k < held_.cableSlots[i].size(); ++k)
                ha.block<1, 3>(static_cast<Eigen::Index>(i), 3 * held_.cableSlots[i][k]) += r.segment<3>(3 * static_cast<Eigen::Index>(k)).transpose();
        }
        he = Eigen::MatrixXd::Zero(effectorRows_, held_.Jt.cols());
        Eigen::Index row = 0;
        for (size_t j = 0; j < component_.getEffectors().size(); ++j) {
            const Eigen::MatrixXd r = component_.getEffectors()[j]->getPointRows();
            for (size_t k = 0; k < held_.effectorSlots[j].size(); ++k)
                he.block(row, 3 * held_.effectorSlots[j][k], r.rows(), 3) += r.middleCols<3>(3 * static_cast<Eigen::Index>(k));
            row += r.rows();
        }
    }

    // W_aa, W_ea and delta_free at x_free from the held factor's point compliance; returns h_a.
    Eigen::MatrixXd linearizeWithPointCompliance(const Eigen::VectorXd& x) {
        if (held_.Jt.size() == 0) setUpPointCompliance(x.size());
        Eigen::MatrixXd ha, he;
        {
            PhaseTimer timer(space_.timing.rows);
            calcPointRows(x, ha, he);
        }
        PhaseTimer timer(space_.timing.compliance);
        Eigen::MatrixXd heldWea;  // the held factor's W_ea at this refresh's rows
        if (space_.refactored || !held_.valid) {
            // complianceTolerance: how far the held W_ea had drifted, at this sample's rows.
            factorJump_ = std::numeric_limits<double>::quiet_NaN();
            if (held_.valid) heldWea = he * (held_.C * ha.transpose());
            held_.Z = stepper_->updOperatorFactor(x).solve(held_.Jt);
            held_.C = held_.Jt.transpose() * held_.Z;
            held_.C = 0.5 * (held_.C + held_.C.transpose()).eval();  // symmetric to round-off
            held_.valid = true;
        }
        const Eigen::MatrixXd ChaT = held_.C * ha.transpose();
        space_.Waa = ha * ChaT;
        space_.Wea = he * ChaT;
        if (space_.refactored && heldWea.size()) factorJump_ = relativeDifference(heldWea, space_.Wea);
        space_.deltaAFree = calcShortening(x);
        space_.deltaEFree = calcEffectorValues(x);
        return ha;
    }

    // checkCompliance: ||W_ea - W_ea,exact|| / ||W_ea,exact|| (Frobenius), the exact W_ea with the
    // operator of this sample's step, A(x_k), and the rows at x_free.
    double calcComplianceError(const Eigen::VectorXd& xStart, const Eigen::VectorXd& xFree) {
        fem::CholmodSolver& exact = checkStepper_->updOperatorFactor(xStart);
        const Eigen::MatrixXd Y = exact.solve(Eigen::MatrixXd(calcActuatorRows(xFree).transpose()));
        const Eigen::MatrixXd W = calcEffectorRows(xFree) * Y;
        return relativeDifference(space_.Wea, W);
    }

    // Rows, operator factor and compliance at x (Eq. 4-5): Y = A^-1 H_a^T (returned), W_aa, W_ea,
    // and delta_free = delta(x) + H z where z = A^-1 r is the Newton correction of a residual r
    // (none: z = 0). All right-hand sides in one multi-column solve.
    Eigen::MatrixXd linearize(const Eigen::VectorXd& x, const Eigen::VectorXd* residual, Eigen::VectorXd* z = nullptr,
                              const Eigen::VectorXd* tensions = nullptr, bool refactor = true) {
        const int m = static_cast<int>(commands_.size());
        Eigen::MatrixXd Ha, He, J, G;
        {
            PhaseTimer timer(space_.timing.rows);
            Ha = calcActuatorRows(x);
            He = calcEffectorRows(x);
            if (tensions) calcGeometricStiffness(x, *tensions, J, G);
        }
        fem::CholmodSolver* factorPointer;
        {
            PhaseTimer timer(space_.timing.factorization);
            factorPointer = refactor ? &stepper_->updOperatorFactor(x) : &stepper_->updLastFactor();
        }
        fem::CholmodSolver& factor = *factorPointer;
        PhaseTimer timer(space_.timing.compliance);
        // The cables' geometric stiffness J^T G J (quasi-static Newton), applied by Woodbury:
        // (K + J^T G J)^-1 B = K^-1 B - K^-1 J^T (I + G J K^-1 J^T)^-1 G J K^-1 B.
        const Eigen::Index p = J.rows();
        Eigen::MatrixXd rhs(x.size(), m + (residual ? 1 : 0) + p);
        rhs.leftCols(m) = Ha.transpose();
        if (residual) rhs.col(m) = *residual;
        if (p > 0) rhs.rightCols(p) = J.transpose();
        Eigen::MatrixXd solved = rhs.cols() > 0 ? factor.solve(rhs) : rhs;
        if (p > 0) {
            Eigen::MatrixXd KinvJt = solved.rightCols(p);
            Eigen::MatrixXd S = Eigen::MatrixXd::Identity(p, p) + G * (J * KinvJt);
            Eigen::MatrixXd B = solved.leftCols(solved.cols() - p);
            solved.leftCols(B.cols()) = B - KinvJt * S.partialPivLu().solve(G * (J * B));
        }
        Eigen::MatrixXd Y = solved.leftCols(m);
        space_.Waa = Ha * Y;
        space_.Wea = He * Y;
        space_.deltaAFree = calcShortening(x);
        space_.deltaEFree = calcEffectorValues(x);
        if (residual) {
            *z = solved.col(m);
            space_.deltaAFree += Ha * *z;
            space_.deltaEFree += He * *z;
        }
        return Y;
    }

    // All cables' J (stacked) and G (block diagonal) at tensions lambda.
    void calcGeometricStiffness(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, Eigen::MatrixXd& J, Eigen::MatrixXd& G) const {
        const auto& actuators = component_.getActuators();
        Eigen::Index points = 0;
        for (const CableBase* a : actuators) points += 3 * a->getCablePointCount();
        J = Eigen::MatrixXd::Zero(points, x.size());
        G = Eigen::MatrixXd::Zero(points, points);
        Eigen::Index at = 0;
        for (size_t i = 0; i < actuators.size(); ++i) {
            const Eigen::Index k = 3 * actuators[i]->getCablePointCount();
            actuators[i]->calcGeometricStiffness(x, lambda[static_cast<Eigen::Index>(i)], J.middleRows(at, k), G.block(at, at, k, k));
            at += k;
        }
    }

    // A failure that smaller steps may avoid: Newton not converging on a quasi-static sample, or
    // W_aa not positive definite at an iterate (solveWithContinuation retries those; a singular
    // W_aa, dependent cables, is not retried: no step size changes it).
    struct StepFailure : std::runtime_error {
        using std::runtime_error::runtime_error;
    };

    // A displacement target within the cable's limits and its per-sample variation from delta_a,k.
    static double clampDisplacementTarget(const CableBase& cable, double value, double deltaAPrev) {
        const double target = std::clamp(value, -cable.maxNegativeDisp.get(), cable.maxPositiveDisp.get());
        return std::clamp(target, deltaAPrev - cable.maxDispVariation.get(), deltaAPrev + cable.maxDispVariation.get());
    }

    // Quasi-static, with continuation: when Newton does not converge on the sample's commands, the
    // sample is solved again from x_k in 2, 4, ... 2^newtonSubdivisions pieces, the commands
    // interpolated from the actuators' state at x_k (displacement targets, within their limits,
    // from delta_a,k; forces from lambda_k), each piece a Newton solve from the previous one's
    // equilibrium. The equilibrium is the same (it depends on the final commands only); the path
    // to it is shorter per piece, where the approximate corotational tangent still converges.
    void solveWithContinuation(Eigen::VectorXd& x, Eigen::VectorXd& lambda, const Eigen::VectorXd& deltaAPrev, const SampleInfo& sample) {
        const Eigen::VectorXd xStart = x, lambdaStart = lambda;
        const std::vector<ActuatorCommand> commands = commands_;
        const auto& actuators = component_.getActuators();
        for (int pieces = 1;; pieces *= 2) {
            try {
                x = xStart;
                lambda = lambdaStart;
                for (int piece = 1; piece <= pieces; ++piece) {
                    const double s = static_cast<double>(piece) / pieces;
                    for (size_t i = 0; i < commands.size(); ++i) {
                        const CableBase& cable = *actuators[i];
                        const ActuatorCommand& c = commands[i];
                        const Eigen::Index k = static_cast<Eigen::Index>(i);
                        if (c.kind == ActuatorCommand::Kind::Displacement) {
                            const double target = clampDisplacementTarget(cable, c.value, deltaAPrev[k]);
                            // The last piece keeps the command itself (its clamping is reported as usual).
                            commands_[i].value = piece == pieces ? c.value : deltaAPrev[k] + s * (target - deltaAPrev[k]);
                        } else if (c.kind == ActuatorCommand::Kind::Force) {
                            commands_[i].value = piece == pieces ? c.value : lambdaStart[k] + s * (c.value - lambdaStart[k]);
                        }
                    }
                    solveCoupled(x, lambda, deltaAPrev, sample);
                }
                commands_ = commands;
                return;
            } catch (const StepFailure&) {
                commands_ = commands;
                if (pieces >= (1 << component_.newtonSubdivisions.get())) throw;
            }
        }
    }

    // Newton iterations on the coupled static problem: at each, the correction z of the force
    // residual and the compliance Y at x, the tensions from the box QP on
    // delta_a_free + W_aa (lambda_new - lambda) (targets, bounds), then dx = z + Y dlambda.
    // Converged when ||dx||_inf <= tolerance; W and delta_free are those of the last iteration.
    void solveCoupled(Eigen::VectorXd& x, Eigen::VectorXd& lambda, const Eigen::VectorXd& deltaAPrev, const SampleInfo& sample) {
        const int m = static_cast<int>(commands_.size());
        const Eigen::VectorXd& fext = calcExternalForce();
        std::vector<double> history;
        Eigen::VectorXd r, z;
        for (int iteration = 1; iteration <= component_.newtonIterations.get(); ++iteration) {
            {
                PhaseTimer timer(space_.timing.freeMotion);
                Eigen::VectorXd load = fext;
                if (m > 0) load += calcActuatorRows(x).transpose() * lambda;
                stepper_->calcResidual(x, load, r);
            }
            const bool refactor = (iteration - 1) % component_.newtonRefactorEvery.get() == 0;
            Eigen::MatrixXd Y = linearize(x, &r, &z, &lambda, refactor);
            Eigen::VectorXd lambdaNew = lambda;
            if (m > 0) {
                PhaseTimer timer(space_.timing.actuation);
                lambdaNew = solveTensions(lambda, deltaAPrev);
            }
            Eigen::VectorXd dx = z + Y * (lambdaNew - lambda);
            // Damping: a correction larger than the previous one (the approximate corotational
            // tangent overshooting: corrections alternating instead of shrinking) is halved, the
            // tension change with it.
            double step = 1.0;
            if (!history.empty() && dx.lpNorm<Eigen::Infinity>() > history.back()) step = 0.5;
            x += step * dx;
            lambda += step * (lambdaNew - lambda);
            dx *= step;
            ++space_.newtonIterations;
            history.push_back(dx.lpNorm<Eigen::Infinity>());
            if (!std::isfinite(history.back())) break;
            // Diverging (corrections 100x the first): stop early and report it.
            if (history.size() > 1 && history.back() > 100 * history.front()) break;
            if (history.back() <= component_.tolerance.get()) return;
        }
        std::string text;
        for (double h : history) text += (text.empty() ? "" : ", ") + formatValue(h);
        throw StepFailure(component_.describe() + ": the constrained Newton iterations did not converge at sample " +
                            std::to_string(sample.index) + (component_.newtonSubdivisions.get() > 0
                                                                 ? ", also in " + std::to_string(1 << component_.newtonSubdivisions.get()) + " pieces"
                                                                 : std::string()) +
                            " (corrections, mm: " + text + ")");
    }

    Eigen::MatrixXd calcActuatorRows(const Eigen::VectorXd& x) const {
        const auto& actuators = component_.getActuators();
        Eigen::MatrixXd H = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(actuators.size()), x.size());
        for (size_t i = 0; i < actuators.size(); ++i) actuators[i]->addRow(x, H.middleRows(static_cast<Eigen::Index>(i), 1));
        return H;
    }
    Eigen::MatrixXd calcEffectorRows(const Eigen::VectorXd& x) const {
        Eigen::MatrixXd H = Eigen::MatrixXd::Zero(effectorRows_, x.size());
        int row = 0;
        for (const PositionEffector* e : component_.getEffectors()) {
            e->addRows(x, H.middleRows(row, e->getRowCount()));
            row += e->getRowCount();
        }
        return H;
    }
    Eigen::VectorXd calcShortening(const Eigen::VectorXd& x) const {
        const auto& actuators = component_.getActuators();
        Eigen::VectorXd d(static_cast<Eigen::Index>(actuators.size()));
        for (size_t i = 0; i < actuators.size(); ++i) d[i] = actuators[i]->getRestLength() - actuators[i]->calcLength(x);
        return d;
    }
    Eigen::VectorXd calcEffectorValues(const Eigen::VectorXd& x) const {
        Eigen::VectorXd values(effectorRows_);
        int row = 0;
        for (const PositionEffector* e : component_.getEffectors()) {
            values.segment(row, e->getRowCount()) = e->calcValues(x);
            row += e->getRowCount();
        }
        return values;
    }

    // delta_a(lambda) = delta_a_free + W_aa (lambda - lambda_prev); each actuator's command gives
    // its bounds and, for displacement targets, the equation W_aa lambda = b that the box QP meets
    // wherever the tension stays inside [minForce, maxForce].
    Eigen::VectorXd solveTensions(const Eigen::VectorXd& lambdaPrev, const Eigen::VectorXd& deltaAPrev) {
        const auto& actuators = component_.getActuators();
        const int m = static_cast<int>(actuators.size());
        Eigen::VectorXd b = Eigen::VectorXd::Zero(m), lo(m), hi(m);
        std::vector<bool> clampedTarget(m, false);
        for (int i = 0; i < m; ++i) {
            const CableBase& cable = *actuators[i];
            const ActuatorCommand& command = commands_[i];
            if (command.kind == ActuatorCommand::Kind::Displacement) {
                const double target = clampDisplacementTarget(cable, command.value, deltaAPrev[i]);
                clampedTarget[i] = target != command.value;
                b[i] = target - space_.deltaAFree[i] + space_.Waa.row(i).dot(lambdaPrev);
                lo[i] = cable.minForce.get();
                hi[i] = cable.maxForce.get();
            } else {
                double force = command.kind == ActuatorCommand::Kind::Force ? command.value : lambdaPrev[i];
                double clamped = std::clamp(force, cable.minForce.get(), cable.maxForce.get());
                clampedTarget[i] = clamped != force;
                lo[i] = hi[i] = clamped;
            }
        }
        requireIndependentTargets(lo, hi);
        fem::BoxQPOptions options;
        options.maxIterations = component_.maxIterations.get();
        options.initialGuess = lambdaPrev;
        fem::BoxQPResult result;
        try {
            result = fem::solveBoxQP(space_.Waa, b, lo, hi, options);
        } catch (const std::invalid_argument& e) {
            throw std::runtime_error(component_.describe() + ": " + e.what());
        }
        if (!result.converged)
            throw std::runtime_error(component_.describe() + ": the actuation QP did not converge in " +
                                     std::to_string(result.iterations) + " iterations (KKT residual " + formatValue(result.kktResidual) + ")");
        space_.solverIterations = result.iterations;
        space_.solverResidual = result.kktResidual;
        for (int i = 0; i < m; ++i) {
            bool atBound = result.bounds[i] == fem::BoxQPBound::Lower || result.bounds[i] == fem::BoxQPBound::Upper;
            space_.saturated[i] = clampedTarget[i] || (commands_[i].kind == ActuatorCommand::Kind::Displacement && atBound);
        }
        return result.lambda;
    }

    // Displacement targets need W_aa nonsingular on the cables they drive (tension free between
    // its bounds): linearly dependent rows, e.g. two cables along the same path, leave their
    // tensions undetermined.
    void requireIndependentTargets(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const {
        std::vector<int> driven;
        for (int i = 0; i < static_cast<int>(commands_.size()); ++i)
            if (commands_[i].kind == ActuatorCommand::Kind::Displacement && lo[i] < hi[i]) driven.push_back(i);
        if (driven.empty()) return;
        const auto t = static_cast<Eigen::Index>(driven.size());
        Eigen::MatrixXd block(t, t);
        for (Eigen::Index r = 0; r < t; ++r)
            for (Eigen::Index c = 0; c < t; ++c) block(r, c) = space_.Waa(driven[r], driven[c]);
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(block);
        const Eigen::VectorXd values = eigen.eigenvalues();  // ascending
        const double largest = values.cwiseAbs().maxCoeff();
        if (values[0] > 1e-10 * largest) return;
        std::string names;
        const Eigen::VectorXd mode = eigen.eigenvectors().col(0);
        for (Eigen::Index r = 0; r < t; ++r)
            if (std::abs(mode[r]) > 0.1) names += (names.empty() ? "" : ", ") + component_.getActuators()[driven[r]]->describe();
        if (values[0] < -1e-10 * largest)
            throw StepFailure(component_.describe() + ": W_aa is not positive definite at sample " + std::to_string(sampleIndex_) +
                                " (smallest eigenvalue " + formatValue(values[0]) + ", largest " + formatValue(largest) + " mm/mN, along " +
                                names + "): the body's tangent with the cables' geometric stiffness is indefinite there (the "
                                "robot buckling or snapping through under the tensions?)");
        throw std::runtime_error(component_.describe() + ": W_aa is singular at sample " + std::to_string(sampleIndex_) +
                                 " (smallest eigenvalue " + formatValue(values[0]) + ", largest " + formatValue(largest) +
                                 " mm/mN): the rows of " + names +
                                 " are linearly dependent (for example two cables along the same path), so their tensions are undetermined");
    }

    void updateMappedPoints(SimTK::State& state, const Eigen::VectorXd& x) const {
        for (const CableBase* a : component_.getActuators()) updatePoints(state, a->getPoints(), x);
        for (const PositionEffector* e : component_.getEffectors()) updatePoints(state, e->getPoints(), x);
    }
    static void updatePoints(SimTK::State& state, const ConstraintPoints& points, const Eigen::VectorXd& x) {
        if (!points.getMapping()) return;
        std::vector<Vec3> p;
        points.calcPositions(x, p);
        SoftBodyState& s = points.getPointsObject().updState(state);
        for (size_t i = 0; i < p.size(); ++i) s.x.segment<3>(3 * i) = p[i];
    }

    const ConstraintSolver& component_;
    std::unique_ptr<SoftBodyStepper> stepper_;
    std::unique_ptr<SoftBodyStepper> checkStepper_;  // checkCompliance: exact factors at every sample
    Eigen::VectorXd xRefactored_;                    // factor reuse: where the held factor was made
    int samplesOnFactor_ = 0;                        // steps taken with it
    std::unique_ptr<fem::TetElements> elements_;     // complianceTolerance: the body's elements,
    std::vector<fem::Mat3> deformationAtFactor_;     // their F where the held factor was made,
    double allowedChange_ = 0;                       // and the change of F allowed on it
    double factorJump_ = std::numeric_limits<double>::quiet_NaN();  // at a refresh: |W_ea,held - W_ea| / |W_ea|
    PointCompliance held_;                           // and its compliance on the constraint points
    long sampleIndex_ = 0;
    std::vector<ActuatorCommand> commands_;
    ConstraintSpace space_;
    int effectorRows_ = 0;
};

}  // namespace

std::unique_ptr<SampleTask> ConstraintSolver::makeSampleTask(const RunContext&) const {
    return std::make_unique<Task>(*this, getNode()->getDt());
}

}  // namespace soro
