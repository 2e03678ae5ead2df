// Static solves that keep converging on what they reached (fem/StaticNewton.h, docs/solvers.md):
// the Neo-Hookean cantilever re-solved with unchanged loads, and the SoftRobots Trunk drooping
// under its own weight (a large rotation). Figures are printed (ctest -V).
#include "BeamUtil.h"

#include "fem/StaticNewton.h"
#include "solver/StaticSolver.h"

#include <cstdio>
#include <filesystem>

using namespace soro;
using namespace soro::test;

namespace {

// The large tip load of CantileverValidation.LargeDeflectionStiffensRelativeToLinear: the one whose
// Timoshenko (linear) deflection is L/3.
double largeTipLoad() { return (kLength / 3.0) / timoshenkoTipDeflection(1.0); }

std::vector<AttributeOverride> neoHookeanLarge() {
    return {{"Beam/load.totalForce", "0 0 " + formatValue(-largeTipLoad())}, {"Beam/solver.loadSteps", "10"}};
}

// A force field seen as having no potential (its force and stiffness unchanged): the line search
// of a non-conservative field (the natural monotonicity test) on the same problem.
class WithoutPotential : public fem::ForceField {
public:
    explicit WithoutPotential(const fem::ForceField& field) : field_(field) {}
    bool hasPotential() const override { return false; }
    double calcEnergy(const Eigen::Ref<const Eigen::VectorXd>& x) const override { return field_.calcEnergy(x); }
    void addForce(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f) const override { field_.addForce(x, f); }
    void addStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, fem::ElementMatrixSink& K) const override { field_.addStiffness(x, K); }
    void addPositiveStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, fem::ElementMatrixSink& K) const override {
        field_.addPositiveStiffness(x, K);
    }
    void addNewtonStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, fem::ElementMatrixSink& K) const override {
        field_.addNewtonStiffness(x, K);
    }

private:
    const fem::ForceField& field_;
};

}  // namespace

// Reference: sample 1 of the same scene. The loads do not change between samples, so every later
// sample starts in the equilibrium of its loads: it converges at iteration 0 and leaves the state
// bit for bit as it was (the ramp used to restart from zero at every sample, and with loadSteps=10
// sample 3 failed in load step 4/10).
TEST(StaticNewtonValidation, CantileverResolvedWithUnchangedLoadsStaysAtItsEquilibrium) {
    auto one = loadBeam("cantilever_neohookean_static.xml", neoHookeanLarge());
    const Eigen::VectorXd rest = beamBody(*one).getRestPositions();
    const Eigen::VectorXd sample1 = runBeam(*one, 1, "validation/resolve-1");
    auto hundred = loadBeam("cantilever_neohookean_static.xml", neoHookeanLarge());
    const Eigen::VectorXd sample100 = runBeam(*hundred, 100, "validation/resolve-100");
    std::printf("NeoHookean cantilever, tip load %.4f mN, loadSteps 10: tip dz %.6f mm at sample 1, %.6f mm at sample 100\n",
                largeTipLoad(), tipDisplacementZ(rest, sample1), tipDisplacementZ(rest, sample100));
    EXPECT_EQ(sample100, sample1);

    // The solver itself: sample 2 and later take no iteration and no load piece.
    auto scene = loadBeam("cantilever_neohookean_static.xml", neoHookeanLarge());
    const auto* solver = dynamic_cast<const StaticSolver*>(scene->findComponent("Beam/solver"));
    ASSERT_NE(solver, nullptr);
    fem::NewtonSettings settings;
    settings.loadSteps = 10;
    fem::StaticNewton newton(solver->getModel(), settings);
    Eigen::VectorXd x = rest;
    const fem::NewtonReport first = newton.solve(x, solver->getExternalForce());
    std::printf("  sample 1: %d Newton iterations, %d load pieces (%d retried)\n", first.iterations, first.pieces, first.rejectedPieces);
    EXPECT_EQ(x, sample1);
    for (int sample = 2; sample <= 100; ++sample) {
        const fem::NewtonReport report = newton.solve(x, solver->getExternalForce());
        ASSERT_EQ(report.iterations, 0) << "sample " << sample;
        ASSERT_EQ(report.pieces, 0) << "sample " << sample;
    }
    EXPECT_EQ(x, sample1);
    // A new solver (no memory of the last solve) started at the equilibrium: converged at iteration 0
    // by the residual test.
    fem::StaticNewton fresh(solver->getModel(), settings);
    const fem::NewtonReport again = fresh.solve(x, solver->getExternalForce());
    std::printf("  a fresh solver from that equilibrium: %d iterations, %d pieces, residual history (mN) %s\n", again.iterations, again.pieces,
                fem::formatResidualHistory(again.residualHistory).c_str());
    EXPECT_LE(again.iterations, 1);
}

// The SoftRobots Trunk (../shared/data/softrobots-trunk/README.md): 709 nodes, corotational
// "large", E = 450 kPa, nu = 0.45, 42 g, gravity (0, -9810, 0) across the trunk, fixed box
// (-20,-20,0)-(20,20,20). A linear solve gives a 630 mm tip deflection for a 195 mm trunk: the
// equilibrium is a large rotation. Checked: it converges, later samples stay at it, and the tip
// stays at about the trunk's length from the base (a rotation, not the linear stretch).
TEST(StaticNewtonValidation, TrunkDroopsUnderGravityQuasiStatically) {
    const std::string mesh = std::string(SORO_SHARED_DIR) + "/data/softrobots-trunk/trunk.vtk";
    if (!std::filesystem::exists(mesh)) GTEST_SKIP() << "Trunk mesh not present: " << mesh;
    const std::string xml = R"(<Node name="root" gravity="0 -9810 0" dt="0.01">
    <Node name="Trunk">
        <MeshVTKLoader name="loader" filename=")" + mesh + R"("/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronFEMForceField name="fem" method="large" youngModulus="450" poissonRatio="0.45"/>
        <UniformMass name="mass" totalMass="0.042"/>
        <BoxROI name="base" box="-20 -20 0 20 20 20"/>
        <FixedConstraint name="fixed" indices="@base.indices"/>
        <StaticSolver name="solver"/>
    </Node>
</Node>)";
    auto scene = Scene::loadText(xml, "trunk.xml");
    auto* body = dynamic_cast<MechanicalObject*>(scene->findComponent("Trunk/dofs"));
    ASSERT_NE(body, nullptr);
    ASSERT_EQ(body->getNodeCount(), 709);
    const Eigen::VectorXd rest = body->getRestPositions();
    // The tip: the node nearest to (0, 0, 195).
    int tip = 0;
    for (int i = 0; i < body->getNodeCount(); ++i)
        if ((rest.segment<3>(3 * i) - Eigen::Vector3d(0, 0, 195)).norm() < (rest.segment<3>(3 * tip) - Eigen::Vector3d(0, 0, 195)).norm()) tip = i;

    const auto* solver = dynamic_cast<const StaticSolver*>(scene->findComponent("Trunk/solver"));
    ASSERT_NE(solver, nullptr);
    fem::StaticNewton newton(solver->getModel(), fem::NewtonSettings{});
    Eigen::VectorXd x = rest;
    const fem::NewtonReport report = newton.solve(x, solver->getExternalForce());
    const Eigen::Vector3d p = x.segment<3>(3 * tip), p0 = rest.segment<3>(3 * tip);
    std::printf("Trunk under gravity, StaticSolver defaults (hasPotential %d): tip node %d (%.3f %.3f %.3f) -> (%.3f %.3f %.3f) mm; "
                "%d Newton iterations, %d load pieces (%d retried), %d positive-tangent factorizations\n",
                solver->getModel().hasPotential(), tip, p0.x(), p0.y(), p0.z(), p.x(), p.y(), p.z(), report.iterations, report.pieces,
                report.rejectedPieces, newton.getPositiveTangentFactorizations());
    EXPECT_EQ(report.loadFraction, 1.0);
    EXPECT_LT(p.y(), -50.0);                        // it droops along the gravity
    EXPECT_LT(std::abs(p.z()) + std::abs(p.y()), 1.5 * 195.0);  // rotated, not stretched to the linear 630 mm
    EXPECT_LT((p - Eigen::Vector3d(0, 0, 20)).norm(), 1.05 * 175.0);  // within the free length from the base box

    // The same problem with the line search of a field without potential reaches the same equilibrium.
    fem::SoftBodyModel nonConservative = solver->getModel();
    std::vector<std::unique_ptr<WithoutPotential>> wrapped;
    for (const fem::ForceField*& field : nonConservative.forceFields) {
        wrapped.push_back(std::make_unique<WithoutPotential>(*field));
        field = wrapped.back().get();
    }
    fem::StaticNewton natural(nonConservative, fem::NewtonSettings{});
    Eigen::VectorXd y = rest;
    const fem::NewtonReport naturalReport = natural.solve(y, solver->getExternalForce());
    std::printf("  without potential (natural monotonicity test): tip (%.3f %.3f %.3f) mm, %d Newton iterations, %d load pieces (%d retried)\n",
                y[3 * tip], y[3 * tip + 1], y[3 * tip + 2], naturalReport.iterations, naturalReport.pieces, naturalReport.rejectedPieces);
    EXPECT_LT((y - x).lpNorm<Eigen::Infinity>(), 1e-6 * 195.0);

    // The scene gives the same state, and keeps it at samples 2 and 3.
    for (long samples : {1L, 3L}) {
        auto run = Scene::loadText(xml, "trunk.xml");
        auto* runBody = dynamic_cast<MechanicalObject*>(run->findComponent("Trunk/dofs"));
        Simulation simulation(*run);
        RunOptions options;
        options.samples = samples;
        options.outputDirectory = freshDirectory("validation/trunk-" + std::to_string(samples)).string();
        simulation.run(options);
        EXPECT_EQ(runBody->getState(simulation.getState()).x, x) << samples << " samples";
    }
}
