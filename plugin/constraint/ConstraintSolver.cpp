#include "constraint/ConstraintSolver.h"

#include "constraint/PositionEffector.h"
#include "core/DiscreteState.h"
#include "core/Sample.h"
#include "core/Scene.h"
#include "fem/BoxQP.h"
#include "softbody/MechanicalObject.h"
#include "solver/SoftBodySolver.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <ostream>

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

ConstraintState& ConstraintSolver::updState(SimTK::State& state) const { return variable_->upd(state); }

namespace {

class Task : public ConstraintSolverTask {
public:
    Task(const ConstraintSolver& component, double dt)
        : component_(component), stepper_(component.getSolver().makeStepper(dt)) {
        for (const CableBase* a : component.getActuators()) commands_.push_back(a->getInitialCommand());
        space_.actuators = component.getActuators();
        space_.effectors = component.getEffectors();
        for (const PositionEffector* e : component.getEffectors()) effectorRows_ += e->getRowCount();
    }
    Phase getPhase() const override { return Phase::Solve; }
    const ConstraintSpace& getConstraintSpace() const override { return space_; }
    void setCommand(int actuator, const ActuatorCommand& command) override { commands_.at(actuator) = command; }

    void atSample(const SampleInfo& sample, SimTK::State& state) override {
        const MechanicalObject& body = component_.getSolver().getBody();
        SoftBodyState& bodyState = body.updState(state);
        ConstraintState& constraints = component_.updState(state);
        Eigen::VectorXd x = bodyState.x, v = bodyState.v;
        const Eigen::VectorXd lambdaPrev = constraints.lambda;
        const int m = static_cast<int>(commands_.size());
        Eigen::VectorXd lambda = lambdaPrev;
        space_.saturated.assign(m, false);
        space_.newtonIterations = 0;

        Eigen::VectorXd r;
        if (sample.index == 0) {
            // The initial sample: the constraint space at rest, no motion.
            linearize(x, nullptr);
        } else if (stepper_->calcResidual(x, component_.getSolver().getExternalForce(), r)) {
            // Quasi-static: Newton on the coupled problem f_ext + f(x) + H(x)^T lambda = 0 with the
            // actuator conditions; its first iteration is the free motion of design.md with the
            // tensions held, each one solves the box QP on the linearization (Eq. 4-5, 9).
            solveCoupled(x, lambda, constraints.deltaA, sample);
        } else {
            // Dynamic: one implicit step with the tensions held, then the correction in A (Eq. 9).
            Eigen::VectorXd load = component_.getSolver().getExternalForce();
            if (m > 0) load += calcActuatorRows(x).transpose() * lambdaPrev;
            stepper_->freeMotion(x, v, load);
            Eigen::MatrixXd Y = linearize(x, nullptr);
            if (m > 0) {
                lambda = solveTensions(lambdaPrev, constraints.deltaA);
                stepper_->correct(x, v, Y * (lambda - lambdaPrev));
            }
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
    }

private:
    // Rows, operator factor and compliance at x (Eq. 4-5): Y = A^-1 H_a^T (returned), W_aa, W_ea,
    // and delta_free = delta(x) + H z where z = A^-1 r is the Newton correction of a residual r
    // (none: z = 0). All right-hand sides in one multi-column solve.
    Eigen::MatrixXd linearize(const Eigen::VectorXd& x, const Eigen::VectorXd* residual, Eigen::VectorXd* z = nullptr,
                              const Eigen::VectorXd* tensions = nullptr) {
        const int m = static_cast<int>(commands_.size());
        Eigen::MatrixXd Ha = calcActuatorRows(x), He = calcEffectorRows(x);
        fem::CholmodSolver& factor = stepper_->updOperatorFactor(x);
        // The cables' geometric stiffness J^T G J (quasi-static Newton), applied by Woodbury:
        // (K + J^T G J)^-1 B = K^-1 B - K^-1 J^T (I + G J K^-1 J^T)^-1 G J K^-1 B.
        Eigen::MatrixXd J, G;
        if (tensions) calcGeometricStiffness(x, *tensions, J, G);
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

    // Newton iterations on the coupled static problem: at each, the correction z of the force
    // residual and the compliance Y at x, the tensions from the box QP on
    // delta_a_free + W_aa (lambda_new - lambda) (targets, bounds), then dx = z + Y dlambda.
    // Converged when ||dx||_inf <= tolerance; W and delta_free are those of the last iteration.
    void solveCoupled(Eigen::VectorXd& x, Eigen::VectorXd& lambda, const Eigen::VectorXd& deltaAPrev, const SampleInfo& sample) {
        const int m = static_cast<int>(commands_.size());
        const Eigen::VectorXd& fext = component_.getSolver().getExternalForce();
        std::vector<double> history;
        Eigen::VectorXd r, z;
        for (int iteration = 1; iteration <= component_.newtonIterations.get(); ++iteration) {
            Eigen::VectorXd load = fext;
            if (m > 0) load += calcActuatorRows(x).transpose() * lambda;
            stepper_->calcResidual(x, load, r);
            Eigen::MatrixXd Y = linearize(x, &r, &z, &lambda);
            Eigen::VectorXd lambdaNew = m > 0 ? solveTensions(lambda, deltaAPrev) : lambda;
            Eigen::VectorXd dx = z + Y * (lambdaNew - lambda);
            x += dx;
            lambda = lambdaNew;
            space_.newtonIterations = iteration;
            history.push_back(dx.lpNorm<Eigen::Infinity>());
            if (!std::isfinite(history.back())) break;
            if (history.back() <= component_.tolerance.get()) return;
        }
        std::string text;
        for (double h : history) text += (text.empty() ? "" : ", ") + formatValue(h);
        throw std::runtime_error(component_.describe() + ": the constrained Newton iterations did not converge at sample " +
                                 std::to_string(sample.index) + " (corrections, mm: " + text + ")");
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
                // The target within the displacement limits and the per-sample variation.
                double target = std::clamp(command.value, -cable.maxNegativeDisp.get(), cable.maxPositiveDisp.get());
                target = std::clamp(target, deltaAPrev[i] - cable.maxDispVariation.get(), deltaAPrev[i] + cable.maxDispVariation.get());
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
    std::vector<ActuatorCommand> commands_;
    ConstraintSpace space_;
    int effectorRows_ = 0;
};

}  // namespace

std::unique_ptr<SampleTask> ConstraintSolver::makeSampleTask(const RunContext&) const {
    return std::make_unique<Task>(*this, getNode()->getDt());
}

}  // namespace soro
