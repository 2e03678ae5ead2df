#include "constraint/ConstraintSolver.h"

#include "constraint/ConstraintStep.h"
#include "constraint/CoupledNewton.h"
#include "constraint/FactorReuse.h"
#include "constraint/PositionEffector.h"
#include "core/DiscreteState.h"
#include "core/Sample.h"
#include "core/Scene.h"
#include "softbody/MechanicalObject.h"
#include "solver/EulerImplicitSolver.h"
#include "solver/SoftBodySolver.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cstdio>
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
    heldCompliance_ = heldCompliance.get() == "points" ? HeldCompliance::Points
                      : heldCompliance.get() == "solve" ? HeldCompliance::Solve
                                                        : HeldCompliance::Auto;
    stabilityCheck_ = stabilityCheck.get() == "every" ? StabilityCheck::Every
                      : stabilityCheck.get() == "none"  ? StabilityCheck::None
                                                        : StabilityCheck::End;
    if (stabilityCheck.isSet() && dynamic_cast<const EulerImplicitSolver*>(solver_))
        fail(stabilityCheck, "checks quasi-static equilibria: has no effect with " + solver_->describe() +
                                 " (a dynamic simulation shows an unstable state by leaving it)");
    if (refactorEvery.get() == 1) {
        if (refactorDisplacement.get() > 0) fail(refactorDisplacement, "has no effect unless refactorEvery > 1");
        if (checkCompliance.get()) fail(checkCompliance, "has no effect unless refactorEvery > 1");
        if (complianceTolerance.get() > 0) fail(complianceTolerance, "has no effect unless refactorEvery > 1");
        if (heldCompliance_ != HeldCompliance::Auto) fail(heldCompliance, "has no effect unless refactorEvery > 1");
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
        auto* actuator = dynamic_cast<Actuator*>(c);
        auto* effector = dynamic_cast<PositionEffector*>(c);
        if (!actuator && !effector) continue;
        scene.requireInitialized(*c);
        const ConstraintPoints& points = actuator ? actuator->getPoints() : effector->getPoints();
        if (&points.getBody() != &solver_->getBody())
            c->fail("acts on " + points.getBody().describe() + ", not on the body of " + describe() + " (" +
                    solver_->getBody().describe() + ")");
        if (actuator) actuators_.push_back(actuator);
        else effectors_.push_back(effector);
    }
    if (actuators_.empty() && effectors_.empty())
        fail("found no CableConstraint, CableActuator, SurfacePressureConstraint or PositionEffector in " + getNode()->getPath() + " or below");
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
        const fem::ActuatorLimits limits = actuators_[i]->getLimits();
        if (c.kind == ActuatorCommand::Kind::Force) initial.lambda[i] = std::clamp(c.value, limits.minForce, limits.maxForce);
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

// The run's side of the ConstraintSolver: the regime of its body (quasi-static coupled Newton,
// dynamic with a held factor, dynamic sub-stepped) and the bookkeeping around it.
class Task : public ConstraintSolverTask {
public:
    Task(const ConstraintSolver& component, double dt)
        : component_(component), step_(component), stepper_(component.getSolver().makeStepper(dt)) {
        // The regime of the body, once: quasi-static or dynamic (and then whether it can hold a factor).
        quasiStatic_ = stepper_->asQuasiStatic();
        dynamic_ = stepper_->asDynamic();
        if (component.checkCompliance.get()) checkStepper_ = component.getSolver().makeStepper(dt);
        if (dynamic_ && dynamic_->canReuseFactor())
            reuse_ = std::make_unique<FactorReuse>(step_, *dynamic_, checkStepper_ ? checkStepper_->asDynamic() : nullptr);
    }
    Phase getPhase() const override { return Phase::Solve; }
    const ConstraintSpace& getConstraintSpace() const override { return step_.getSpace(); }
    std::shared_ptr<const ConstraintSpace> shareConstraintSpace() const override { return step_.shareSpace(); }
    void setCommand(int actuator, const ActuatorCommand& command) override { step_.updCommands().at(actuator) = command; }
    void setExternalLoad(const Eigen::VectorXd& f) override { step_.setExternalLoad(f); }
    void setPointMasses(const std::vector<fem::PointMass>& masses) override {
        if (!dynamic_)
            throw std::runtime_error(component_.describe() + ": a point mass needs a dynamic soft-body solver (EulerImplicitSolver), not " +
                                     component_.getSolver().describe());
        try {
            dynamic_->setPointMasses(masses);
            if (checkStepper_) checkStepper_->asDynamic()->setPointMasses(masses);
        } catch (const std::exception& e) {
            throw std::runtime_error(component_.describe() + ": " + e.what());
        }
        if (reuse_) reuse_->dropFactor();  // a held factor has not the new inertia
    }
    void setHold(bool hold) override { hold_ = hold; }
    void setStiffnessScale(const fem::ForceField& field, double scale) override {
        requireQuasiStatic("a stiffness scale");
        quasiStatic_->setStiffnessScale(field, scale);
    }
    void setEffectorLoad(const Eigen::VectorXd& rows) override {
        requireQuasiStatic("an effector load");
        step_.checkEffectorLoadRows(rows);  // now, where the caller is, not at the next sample
        pendingEffectorLoad_ = rows;  // mapped at the next sample's x_k
    }
    Eigen::MatrixXd calcParameterSensitivity(const std::vector<const fem::ForceField*>& fields, bool effectorLoads) override {
        requireQuasiStatic("a parameter sensitivity");
        if (lastX_.size() == 0) throw std::runtime_error(component_.describe() + ": a parameter sensitivity before the first sample");
        const Eigen::Index p = static_cast<Eigen::Index>(fields.size());
        const Eigen::MatrixXd He = effectorLoads ? step_.calcEffectorRows(lastX_) : Eigen::MatrixXd();
        Eigen::MatrixXd B(lastX_.size(), p + He.rows());
        Eigen::VectorXd f;
        for (Eigen::Index j = 0; j < p; ++j) {
            quasiStatic_->calcUnitScaleForce(*fields[static_cast<size_t>(j)], lastX_, f);
            B.col(j) = f;
        }
        if (He.rows() > 0) {
            B.rightCols(He.rows()) = He.transpose();
            for (Eigen::Index j = p; j < B.cols(); ++j) {
                Eigen::VectorXd column = B.col(j);
                quasiStatic_->zeroFixed(column);
                B.col(j) = column;
            }
        }
        return step_.calcSensitivity(stepper_->updLastFactor(), lastX_, lastLambda_, B);
    }

    void atSample(const SampleInfo& sample, SimTK::State& state) override {
        if (hold_ && sample.index > 0) return;
        const MechanicalObject& body = component_.getSolver().getBody();
        SoftBodyState& bodyState = body.updState(state);
        ConstraintState& constraints = component_.updState(state);
        Eigen::VectorXd x = bodyState.x, v = bodyState.v;
        const Eigen::VectorXd lambdaPrev = constraints.lambda;
        const int m = step_.getActuatorCount();
        Eigen::VectorXd lambda = lambdaPrev;
        ConstraintSpace& space = step_.updSpace();
        space.saturated.assign(m, false);
        space.newtonIterations = 0;
        space.newtonCorrections.clear();
        space.jacobianProducts = 0;
        space.timing = {};
        space.refactored = false;
        space.complianceError = std::numeric_limits<double>::quiet_NaN();
        step_.setSampleIndex(sample.index);
        if (pendingEffectorLoad_.size()) {
            step_.setEffectorLoad(pendingEffectorLoad_, x);
            pendingEffectorLoad_.resize(0);
        }
        const Clock::time_point start = Clock::now();
        double checkMs = 0;

        if (sample.index == 0) {
            // The initial sample: the constraint space at rest, no motion (a dynamic operator with
            // the initial pressures' stiffness in it).
            if (dynamic_) step_.setUpDynamicStep(*dynamic_, x, lambdaPrev);
            if (dynamic_ && checkStepper_) step_.setUpDynamicStep(*checkStepper_->asDynamic(), x, lambdaPrev);
            if (reuse_) reuse_->atInitialSample(x);
            else step_.linearize(*stepper_, x);
        } else if (quasiStatic_) {
            // Quasi-static: Newton on the coupled problem f_ext + f(x) + H(x)^T lambda = 0 with the
            // actuator conditions (CoupledNewton.h).
            try {
                CoupledNewton(step_, *quasiStatic_).solveWithContinuation(x, lambda, constraints.deltaA, sample);
            } catch (const StepFailure& failure) {
                // x: the last converged piece. A collapsed cable segment is a likely cause: say so.
                const std::string collapsed = describeCollapsedSegments(x, lambda);
                if (collapsed.empty()) throw;
                throw StepFailure(std::string(failure.what()) + "; " + collapsed + kCollapsedConsequence);
            }
            space.stability = -1;
            if (component_.getStabilityCheck() == ConstraintSolver::StabilityCheck::Every) checkStability(x, lambda);
        } else if (reuse_) {
            // Dynamic, one linearized implicit step on a factor that may be held (FactorReuse.h).
            lambda = reuse_->solveSample(x, v, lambdaPrev, constraints.deltaA, checkMs);
        } else {
            // Dynamic, sub-stepped or with Newton iterations per step.
            lambda = solveSubsteps(x, v, lambdaPrev, constraints.deltaA);
        }

        // The solved state checked (finite, no inverted element; finite tensions) before it is used.
        if (sample.index > 0) {
            component_.getSolver().checkSolvedState(x, v, component_);
            for (int i = 0; i < m; ++i)
                if (!std::isfinite(lambda[i]))
                    throw std::runtime_error(component_.describe() + ": the tension of " + component_.getActuators()[i]->describe() +
                                             " is not finite (" + formatValue(lambda[i]) + " mN)");
        }

        // The measured results at x_{k+1}; back into the State: the body and the tensions (the mapped
        // points follow in Phase::Map: BarycentricMapping).
        step_.setResults(x, lambda, sample);
        bodyState.x = x;
        if (sample.index > 0) {
            if (quasiStatic_) bodyState.v.setZero();  // at rest at each equilibrium
            else bodyState.v = v;
        }
        constraints.lambda = lambda;
        constraints.deltaA = space.deltaA;
        if (quasiStatic_) {
            lastX_ = x;
            lastLambda_ = lambda;
        }
        space.timing.total = msSince(start) - checkMs;
        if (sample.index > 0) warnOfCollapsedSegments(x, lambda, sample);
    }

    // stabilityCheck="end": the equilibrium of the last sample, reported on stderr.
    void finish(const SampleInfo& lastSample, const SimTK::State& state) override {
        if (!quasiStatic_ || lastSample.index == 0 || component_.getStabilityCheck() != ConstraintSolver::StabilityCheck::End) return;
        const Eigen::VectorXd& x = component_.getSolver().getBody().getState(state).x;
        const fem::StabilityReport report = checkStability(x, component_.getState(state).lambda);
        if (quiet_) return;
        if (report.stable)
            std::fprintf(stderr, "%s: the equilibrium at sample %ld (t = %g s) is stable\n", component_.describe().c_str(), lastSample.index,
                         lastSample.time);
        else
            std::fprintf(stderr,
                         "%s: warning: the equilibrium at sample %ld (t = %g s) is %s: the tangent on the motions that keep the held "
                         "cables' lengths has %d negative eigenvalue(s) (%s); a dynamic simulation would not stay there (docs/solvers.md)\n",
                         component_.describe().c_str(), lastSample.index, lastSample.time, report.singular ? "not decided (neutral)" : "UNSTABLE",
                         report.unstableDirections, report.singular ? "a zero eigenvalue to round-off" : "buckling, snapping through");
    }
    void setQuiet(bool quiet) { quiet_ = quiet; }

private:
    // Cable segments shorter than this fraction of their rest length (Actuator::describeCollapsedSegment).
    static constexpr double kCollapsedFraction = 0.05;
    static constexpr const char* kCollapsedConsequence =
        ": the tension pulls them through each other (the material between them compressed by more than 95 % along the cable), "
        "where the cable's direction and force flip, so the robot cannot settle there (docs/constraints.md)";
    // The taut cables (lambda != 0: a slack cable's force does not flip) with a collapsed segment at
    // x: their indices and "CableConstraint '/Trunk/S2/cable': points ... at rest".
    std::vector<std::pair<size_t, std::string>> findCollapsedSegments(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda) const {
        std::vector<std::pair<size_t, std::string>> found;
        const std::vector<const Actuator*>& cables = component_.getActuators();
        for (size_t i = 0; i < cables.size(); ++i) {
            if (lambda[static_cast<Eigen::Index>(i)] == 0) continue;
            const std::string segment = cables[i]->describeCollapsedSegment(x, kCollapsedFraction);
            if (!segment.empty()) found.emplace_back(i, cables[i]->getClassName() + " '" + cables[i]->getPath() + "': " + segment);
        }
        return found;
    }
    // Those joined by "; ", for a failure's message.
    std::string describeCollapsedSegments(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda) const {
        std::string text;
        for (const auto& [i, segment] : findCollapsedSegments(x, lambda)) text += (text.empty() ? "" : "; ") + segment;
        return text;
    }
    // A warning on stderr the first time a cable with a tension has a collapsed segment in this run
    // (the run goes on, as SOFA's would; its results past there are the cable model's artefact).
    void warnOfCollapsedSegments(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, const SampleInfo& sample) {
        collapsedWarned_.resize(component_.getActuators().size(), false);
        for (const auto& [i, segment] : findCollapsedSegments(x, lambda)) {
            if (collapsedWarned_[i]) continue;
            collapsedWarned_[i] = true;
            if (!quiet_)
                std::fprintf(stderr, "%s: warning: at sample %ld (t = %g s), %s%s\n", component_.describe().c_str(), sample.index, sample.time,
                             segment.c_str(), kCollapsedConsequence);
        }
    }
    std::vector<bool> collapsedWarned_;
    // Whether the equilibrium (x, lambda) is stable: the held cables are those with a displacement
    // target and a tension inside its bounds (their length is held); every taut or pushing cable
    // adds its geometric stiffness lambda d2L/dx2 = J^T G J, G = V diag(g) V^T, as U = J^T V, d = g.
    // Into the space's stability fields.
    fem::StabilityReport checkStability(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda) {
        const Eigen::MatrixXd rows = step_.calcActuatorRows(x);
        const std::vector<Eigen::Index> held = step_.findHeldActuators(lambda);
        Eigen::MatrixXd H(static_cast<Eigen::Index>(held.size()), x.size());
        for (size_t r = 0; r < held.size(); ++r) H.row(static_cast<Eigen::Index>(r)) = rows.row(held[r]);
        Eigen::MatrixXd U;
        Eigen::VectorXd d;
        Eigen::MatrixXd J, G;
        step_.calcGeometricStiffness(x, lambda, J, G, true);  // the cavities' stiffness goes into K below
        if (J.rows() > 0) {
            const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (G + G.transpose()));
            U = J.transpose() * eigen.eigenvectors();
            d = eigen.eigenvalues();
        }
        std::function<void(fem::SparseAssembler&)> addSparse;
        if (step_.hasSparseStiffness()) addSparse = [&](fem::SparseAssembler& K) { step_.addSparseStiffness(x, lambda, K); };
        const fem::StabilityReport report = quasiStatic_->calcStability(x, H, U, d, addSparse);
        ConstraintSpace& space = step_.updSpace();
        space.stability = report.stable ? 1 : 0;
        space.unstableDirections = report.unstableDirections;
        return report;
    }
    bool quiet_ = false;
    void requireQuasiStatic(const char* what) const {
        if (!quasiStatic_)
            throw std::runtime_error(component_.describe() + ": " + what + " needs a quasi-static observer (StaticSolver), not " +
                                     component_.getSolver().describe());
    }
    Eigen::VectorXd lastX_, lastLambda_;  // quasi-static: the equilibrium of the last sample
    Eigen::VectorXd pendingEffectorLoad_;  // setEffectorLoad's rows, not yet mapped (empty: none)

    // Dynamic: per substep (one unless the solver sub-steps), an implicit step with the current
    // tensions held, W with that step's A, the actuation, the correction in A (Eq. 9), so the
    // tensions act on every substep; the commands and the rate limit (from delta_a,k) are the
    // sample's. Holding the tensions over all substeps and correcting only in the last one applies
    // the correcting tension substeps times over and diverges with displacement targets.
    Eigen::VectorXd solveSubsteps(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& lambdaPrev, const Eigen::VectorXd& deltaAPrev) {
        ConstraintSpace& space = step_.updSpace();
        const int m = step_.getActuatorCount();
        Eigen::VectorXd lambda = lambdaPrev;
        for (int s = 0; s < dynamic_->getSubsteps(); ++s) {
            const Eigen::VectorXd lambdaStart = lambda;
            const Eigen::VectorXd load = step_.setUpDynamicStep(*dynamic_, x, lambdaStart);
            {
                PhaseTimer timer(space.timing.freeMotion);
                dynamic_->freeMotionSubstep(x, v, load);
            }
            Eigen::MatrixXd Y = step_.linearize(*stepper_, x).Y;
            if (m > 0) {
                PhaseTimer timer(space.timing.actuation);
                lambda = step_.solveTensions(lambdaStart, deltaAPrev);
                stepper_->correct(x, v, Y * (lambda - lambdaStart));
            }
        }
        return lambda;
    }

    const ConstraintSolver& component_;
    ConstraintStep step_;
    std::unique_ptr<SoftBodyStepper> stepper_;
    QuasiStaticStepper* quasiStatic_ = nullptr;      // the stepper in its regime: one of the two
    DynamicStepper* dynamic_ = nullptr;
    std::unique_ptr<SoftBodyStepper> checkStepper_;  // checkCompliance: exact factors at every sample
    std::unique_ptr<FactorReuse> reuse_;             // steppers that can hold a factor over samples
    bool hold_ = false;                              // setHold
};

}  // namespace

std::unique_ptr<SampleTask> ConstraintSolver::makeSampleTask(const RunContext& context) const {
    auto task = std::make_unique<Task>(*this, getNode()->getDt());
    task->setQuiet(context.quiet);
    return task;
}

}  // namespace soro
