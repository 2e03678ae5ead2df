// The sample tasks of StaticSolver and EulerImplicitSolver: per-run workspaces (sparse pattern,
// CHOLMOD analysis and factor) that advance the node's MechanicalObject in the Simbody State.
#include "core/Sample.h"
#include "core/Scene.h"
#include "fem/ImplicitEuler.h"
#include "fem/StaticNewton.h"
#include "softbody/MechanicalObject.h"
#include "solver/EulerImplicitSolver.h"
#include "solver/StaticSolver.h"

namespace soro {

namespace {

class StaticSolverTask : public SampleTask {
public:
    explicit StaticSolverTask(const StaticSolver& solver) : solver_(solver), newton_(solver.getModel(), settingsOf(solver)) {
        fem::setBlasThreads(solver.getBlasThreads());
    }
    Phase getPhase() const override { return Phase::Solve; }
    void atSample(const SampleInfo& sample, SimTK::State& state) override {
        if (sample.index == 0) return;
        SoftBodyState& body = solver_.getBody().updState(state);
        try {
            newton_.solve(body.x, solver_.getExternalForce());
        } catch (const fem::NewtonError& e) {
            throw std::runtime_error(solver_.describe() + ": " + e.what() + "; the last converged state is kept");
        }
        body.v.setZero();
    }

private:
    static fem::NewtonSettings settingsOf(const StaticSolver& s) {
        fem::NewtonSettings settings;
        settings.maxIterations = s.newton_iterations.get();
        settings.residualTolerance = s.relative_residual_tolerance_threshold.get();
        settings.correctionTolerance = s.absolute_correction_tolerance_threshold.get();
        settings.lineSearch = s.lineSearch.get();
        settings.loadSteps = s.loadSteps.get();
        return settings;
    }
    const StaticSolver& solver_;
    fem::StaticNewton newton_;
};

class EulerImplicitTask : public SampleTask {
public:
    EulerImplicitTask(const EulerImplicitSolver& solver, double dt)
        : solver_(solver), euler_(solver.getModel(), settingsOf(solver)), h_(dt / solver.substeps.get()) {
        fem::setBlasThreads(solver.getBlasThreads());
    }
    Phase getPhase() const override { return Phase::Solve; }
    void atSample(const SampleInfo& sample, SimTK::State& state) override {
        if (sample.index == 0) return;
        SoftBodyState& body = solver_.getBody().updState(state);
        try {
            for (int s = 0; s < solver_.substeps.get(); ++s) euler_.step(body.x, body.v, solver_.getExternalForce(), h_);
        } catch (const fem::NewtonError& e) {
            throw std::runtime_error(solver_.describe() + ": " + e.what() + "; the last good state is kept");
        }
    }

private:
    static fem::ImplicitEulerSettings settingsOf(const EulerImplicitSolver& s) {
        fem::ImplicitEulerSettings settings;
        settings.rayleighMass = s.rayleighMass.get();
        settings.rayleighStiffness = s.rayleighStiffness.get();
        settings.newtonIterations = s.newtonIterations.get();
        return settings;
    }
    const EulerImplicitSolver& solver_;
    fem::ImplicitEuler euler_;
    double h_;
};

}  // namespace

std::unique_ptr<SampleTask> StaticSolver::makeSampleTask(const RunContext&) const {
    return std::make_unique<StaticSolverTask>(*this);
}

void EulerImplicitSolver::init(Scene& scene) {
    SoftBodySolver::init(scene);
    if (!getModel().hasMass()) fail("a dynamic soft body needs a mass in its node (UniformMass or MeshMatrixMass)");
}

std::unique_ptr<SampleTask> EulerImplicitSolver::makeSampleTask(const RunContext&) const {
    return std::make_unique<EulerImplicitTask>(*this, getNode()->getDt());
}

}  // namespace soro
