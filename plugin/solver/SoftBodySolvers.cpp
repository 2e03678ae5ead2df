// The steppers of StaticSolver and EulerImplicitSolver, and the sample task that steps a soft
// body on its own (no ConstraintSolver in the node).
#include "core/Sample.h"
#include "core/Scene.h"
#include "fem/ImplicitEuler.h"
#include "fem/ScaledForceField.h"
#include "fem/StaticNewton.h"
#include "softbody/MechanicalObject.h"
#include "solver/EulerImplicitSolver.h"
#include "solver/StaticSolver.h"

namespace soro {

namespace {

// Quasi-static: Newton to equilibrium; the operator is K at the equilibrium reached. The stepper
// solves its own copy of the body's model whose force fields are wrapped with a stiffness scale
// (1 unless setStiffnessScale changes it during the run).
class StaticStepper : public QuasiStaticStepper {
public:
    explicit StaticStepper(const StaticSolver& solver) : solver_(solver), model_(scaledCopy(solver.getModel(), scaled_)), newton_(model_, settingsOf(solver)) {
        fem::setBlasThreads(solver.getBlasThreads());
    }
    void setStiffnessScale(const fem::ForceField& field, double scale) override {
        findScaled(field).setScale(scale);
        newton_.forgetLastSolution();
    }
    void calcUnitScaleForce(const fem::ForceField& field, const Eigen::VectorXd& x, Eigen::VectorXd& f) const override {
        f = Eigen::VectorXd::Zero(x.size());
        findScaled(field).getField().addForce(x, f);
        model_.zeroFixed(f);
    }
    void freeMotion(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& load) override {
        try {
            newton_.solve(x, load);
        } catch (const fem::NewtonError& e) {
            throw std::runtime_error(solver_.describe() + ": " + e.what());
        }
        v.setZero();
    }
    fem::CholmodSolver& updOperatorFactor(const Eigen::VectorXd& x) override {
        try {
            newton_.factorAt(x);
        } catch (const fem::NewtonError& e) {
            throw std::runtime_error(solver_.describe() + ": " + e.what());
        }
        return newton_.updFactor();
    }
    fem::CholmodSolver& updOperatorFactor(const Eigen::VectorXd& x, const std::function<void(fem::SparseAssembler&)>& addExtra,
                                          bool& included) override {
        try {
            included = newton_.factorAt(x, addExtra);
        } catch (const fem::NewtonError& e) {
            throw std::runtime_error(solver_.describe() + ": " + e.what());
        }
        return newton_.updFactor();
    }
    fem::CholmodSolver& updLastFactor() override { return newton_.updFactor(); }
    void correct(Eigen::VectorXd& x, Eigen::VectorXd&, const Eigen::VectorXd& dx) const override { x += dx; }
    void calcResidual(const Eigen::VectorXd& x, const Eigen::VectorXd& load, Eigen::VectorXd& r) const override {
        const fem::SoftBodyModel& model = newton_.getModel();
        model.calcInternalForce(x, r);
        r += load;
        model.zeroFixed(r);
    }
    void calcResidualDerivative(const Eigen::VectorXd& x, const Eigen::VectorXd& v, Eigen::VectorXd& dr) const override {
        const fem::SoftBodyModel& model = newton_.getModel();
        model.calcForceDerivative(x, v, dr);
        model.zeroFixed(dr);
    }
    void zeroFixed(Eigen::VectorXd& v) const override { newton_.getModel().zeroFixed(v); }
    bool hasPotential() const override { return newton_.getModel().hasPotential(); }
    fem::StabilityReport calcStability(const Eigen::VectorXd& x, const Eigen::MatrixXd& held, const Eigen::MatrixXd& U,
                                       const Eigen::VectorXd& d, const std::function<void(fem::SparseAssembler&)>& addExtra) override {
        fem::SparseAssembler K = newton_.updMatrix();  // a copy: the pattern shared, the values its own
        try {
            newton_.getModel().assembleNewtonStiffness(x, K);
            if (addExtra) addExtra(K);
        } catch (const std::exception& e) {
            throw std::runtime_error(solver_.describe() + ": the stability check: " + e.what());
        }
        return fem::calcConstrainedStability(K, held, U, d);
    }

private:
    static fem::NewtonSettings settingsOf(const StaticSolver& s) {
        fem::NewtonSettings settings;
        settings.maxIterations = s.newton_iterations.get();
        settings.residualTolerance = s.relative_residual_tolerance_threshold.get();
        settings.correctionTolerance = s.absolute_correction_tolerance_threshold.get();
        settings.lineSearch = s.lineSearch.get();
        settings.loadSteps = s.loadSteps.get();
        settings.maxLoadPieces = s.maxLoadPieces.get();
        settings.minLoadPiece = s.minLoadPiece.get();
        return settings;
    }
    // The model with each force field wrapped (into `scaled`).
    static fem::SoftBodyModel scaledCopy(const fem::SoftBodyModel& model, std::vector<std::unique_ptr<fem::ScaledForceField>>& scaled) {
        fem::SoftBodyModel copy = model;
        for (const fem::ForceField*& field : copy.forceFields) {
            scaled.push_back(std::make_unique<fem::ScaledForceField>(*field));
            field = scaled.back().get();
        }
        return copy;
    }
    fem::ScaledForceField& findScaled(const fem::ForceField& field) const {
        for (const auto& s : scaled_)
            if (&s->getField() == &field) return *s;
        throw std::invalid_argument(solver_.describe() + ": the force field to scale is not one of its body's");
    }
    const StaticSolver& solver_;
    std::vector<std::unique_ptr<fem::ScaledForceField>> scaled_;  // declared before model_, which points into it
    fem::SoftBodyModel model_;
    fem::StaticNewton newton_;
};

// Backward Euler, `substeps` steps per sample; the operator is the A of the last step (the
// linearized implicit step with the constraint force added is then exact in A).
class ImplicitEulerStepper : public DynamicStepper {
public:
    ImplicitEulerStepper(const EulerImplicitSolver& solver, double dt)
        : solver_(solver), euler_(solver.getModel(), settingsOf(solver)), h_(dt / solver.substeps.get()) {
        fem::setBlasThreads(solver.getBlasThreads());
    }
    void freeMotion(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& load) override {
        try {
            for (int s = 0; s < solver_.substeps.get(); ++s) euler_.step(x, v, load, h_);
        } catch (const fem::NewtonError& e) {
            throw std::runtime_error(solver_.describe() + ": " + e.what());
        }
        stepFactorIsCurrent_ = true;
    }
    int getSubsteps() const override { return solver_.substeps.get(); }
    void freeMotionSubstep(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& load) override {
        try {
            euler_.step(x, v, load, h_);
        } catch (const fem::NewtonError& e) {
            throw std::runtime_error(solver_.describe() + ": " + e.what());
        }
        stepFactorIsCurrent_ = true;
    }
    // After a step: the A of that step (the linearized step is exact in it); otherwise A at x.
    fem::CholmodSolver& updOperatorFactor(const Eigen::VectorXd& x) override {
        if (!stepFactorIsCurrent_) {
            try {
                euler_.factorAt(x, h_);
            } catch (const fem::NewtonError& e) {
                throw std::runtime_error(solver_.describe() + ": " + e.what());
            }
        }
        stepFactorIsCurrent_ = false;
        return euler_.updFactor();
    }
    fem::CholmodSolver& updLastFactor() override { return euler_.updFactor(); }
    void setPointMasses(const std::vector<fem::PointMass>& masses) override {
        euler_.setPointMasses(masses);
        stepFactorIsCurrent_ = false;
    }
    void setFollowerLoad(fem::FollowerLoad load) override { euler_.setFollowerLoad(std::move(load)); }
    bool canReuseFactor() const override { return solver_.substeps.get() == 1 && solver_.newtonIterations.get() == 1; }
    void refactorAt(const Eigen::VectorXd& x) override {
        try {
            euler_.factorAt(x, h_);
        } catch (const fem::NewtonError& e) {
            throw std::runtime_error(solver_.describe() + ": " + e.what());
        }
    }
    void stepWithHeldFactor(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& load) override {
        try {
            euler_.stepWithHeldFactor(x, v, load, h_);
        } catch (const fem::NewtonError& e) {
            throw std::runtime_error(solver_.describe() + ": " + e.what());
        }
        stepFactorIsCurrent_ = true;
    }
    void correct(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& dx) const override {
        x += dx;
        v += dx / h_;
    }

private:
    static fem::ImplicitEulerSettings settingsOf(const EulerImplicitSolver& s) {
        fem::ImplicitEulerSettings settings;
        settings.rayleighMass = s.rayleighMass.get();
        settings.rayleighStiffness = s.rayleighStiffness.get();
        settings.newtonIterations = s.newtonIterations.get();
        settings.positiveDamping = s.dampingStiffness.get() == "positive";
        return settings;
    }
    const EulerImplicitSolver& solver_;
    fem::ImplicitEuler euler_;
    double h_;
    bool stepFactorIsCurrent_ = false;
};

// A soft body alone: free motion under f_ext at every sample k >= 1.
class SoftBodyTask : public SampleTask {
public:
    SoftBodyTask(const SoftBodySolver& solver, double dt) : solver_(solver), stepper_(solver.makeStepper(dt)) {}
    Phase getPhase() const override { return Phase::Solve; }
    void atSample(const SampleInfo& sample, SimTK::State& state) override {
        if (sample.index == 0) return;
        SoftBodyState& body = solver_.getBody().updState(state);
        stepper_->freeMotion(body.x, body.v, solver_.getExternalForce());
        // A failure stops the run here (Simulation then goes back to the last completed sample).
        solver_.checkSolvedState(body.x, body.v, solver_);
    }

private:
    const SoftBodySolver& solver_;
    std::unique_ptr<SoftBodyStepper> stepper_;
};

}  // namespace

std::unique_ptr<SampleTask> SoftBodySolver::makeSampleTask(const RunContext&) const {
    if (drivenByConstraints_) return nullptr;
    return std::make_unique<SoftBodyTask>(*this, getNode()->getDt());
}

std::unique_ptr<SoftBodyStepper> StaticSolver::makeStepper(double) const { return std::make_unique<StaticStepper>(*this); }

void EulerImplicitSolver::init(Scene& scene) {
    SoftBodySolver::init(scene);
    if (!getModel().hasMass()) fail("a dynamic soft body needs a mass in its node (UniformMass or MeshMatrixMass)");
    if (dampingStiffness.isSet() && rayleighStiffness.get() == 0) fail(dampingStiffness, "has no effect unless rayleighStiffness > 0");
}

std::unique_ptr<SoftBodyStepper> EulerImplicitSolver::makeStepper(double dt) const {
    return std::make_unique<ImplicitEulerStepper>(*this, dt);
}

}  // namespace soro
