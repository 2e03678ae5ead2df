#include "constraint/ConstraintSolver.h"

#include "constraint/PositionEffector.h"
#include "core/DiscreteState.h"
#include "core/Sample.h"
#include "core/Scene.h"
#include "fem/BoxQP.h"
#include "softbody/MechanicalObject.h"
#include "solver/SoftBodySolver.h"

#include <algorithm>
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
        const int m = static_cast<int>(commands_.size()), n3 = static_cast<int>(x.size());

        // 1. Free motion with the current tensions held (skipped at k = 0: report the rest state).
        if (sample.index > 0) {
            Eigen::VectorXd load = component_.getSolver().getExternalForce();
            if (m > 0) load += calcActuatorRows(x).transpose() * lambdaPrev;
            stepper_->freeMotion(x, v, load);
        }
        // 2. Rows and free values at x_free.
        Eigen::MatrixXd Ha = calcActuatorRows(x), He = calcEffectorRows(x);
        space_.deltaAFree = calcShortening(x);
        space_.deltaEFree = calcEffectorValues(x);
        // 3. Compliance: Y = A^-1 H_a^T, one multi-column solve.
        fem::CholmodSolver& factor = stepper_->updOperatorFactor(x);
        Eigen::MatrixXd Y = m > 0 ? factor.solve(Ha.transpose()) : Eigen::MatrixXd(n3, 0);
        space_.Waa = Ha * Y;
        space_.Wea = He * Y;
        // 4. Tensions.
        Eigen::VectorXd lambda = lambdaPrev;
        space_.saturated.assign(m, false);
        if (m > 0 && sample.index > 0) lambda = solveTensions(lambdaPrev, constraints.deltaA);
        // 5. Correction (Eq. 9) and the measured results.
        if (m > 0 && sample.index > 0) stepper_->correct(x, v, Y * (lambda - lambdaPrev));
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
        bodyState.v = v;
        constraints.lambda = lambda;
        constraints.deltaA = space_.deltaA;
        updateMappedPoints(state, x);
    }

private:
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
