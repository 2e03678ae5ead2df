// The stability check of a quasi-static equilibrium (ConstraintSolver stabilityCheck, fem/Stability.h)
// against an analytic buckling load: a column standing on its clamped base under its own weight
// buckles when its weight exceeds Greenhill's critical load (self-weight buckling of a clamped-free
// column), q L^3 = 7.837 E I, i.e. a mass m_cr = 7.837 E I / (g L^2). A Newton solve from the
// straight column converges to the straight (upright) equilibrium above that load too: the check
// must then report it unstable, with two unstable directions for a square section (one per
// bending plane).
#include "../core/SceneTestUtil.h"

#include "constraint/ConstraintSolver.h"
#include "solver/Simulation.h"

#include <gtest/gtest.h>

using namespace soro;
using namespace soro::test;

namespace {

constexpr double kSide = 10, kLength = 100, kYoung = 100, kGravity = 9810;  // mm, mm, kPa, mm/s^2

// Greenhill's critical mass (kg): q_cr L^3 = 7.837 E I with q = m g / L (kPa = kg/(mm s^2)).
double greenhillMass() {
    const double I = kSide * kSide * kSide * kSide / 12;
    return 7.837 * kYoung * I / (kGravity * kLength * kLength);
}

std::string column(double mass) {
    return R"(<Node name="root" gravity="0 0 -)" + formatValue(kGravity) + R"(" dt="0.01">
    <Node name="Column">
        <GridMesh name="grid" min="-5 -5 0" max="5 5 100" n="4 4 40"/>
        <MeshTopology name="topology" src="@grid"/>
        <MechanicalObject name="dofs" src="@grid"/>
        <TetrahedronFEMForceField name="fem" method="large" youngModulus=")" + formatValue(kYoung) + R"(" poissonRatio="0.3"/>
        <UniformMass name="mass" totalMass=")" + formatValue(mass) + R"("/>
        <BoxROI name="base" box="-6 -6 -0.001 6 6 0.001"/>
        <FixedConstraint name="fixed" indices="@base.indices"/>
        <StaticSolver name="solver"/>
        <ConstraintSolver name="constraints" stabilityCheck="every"/>
        <Node name="Top">
            <MechanicalObject name="points" position="0 0 100"/>
            <PositionEffector name="tip" effectorGoal="0 0 100"/>
            <BarycentricMapping/>
        </Node>
    </Node>
</Node>)";
}

ConstraintSpace solve(double mass) {
    auto scene = Scene::loadText(column(mass), "column.xml");
    Simulation simulation(*scene);
    RunOptions options;
    options.samples = 1;
    options.outputDirectory = freshDirectory("buckling").string();
    simulation.run(options);
    const auto& task = dynamic_cast<const ConstraintSolverTask&>(*simulation.findTask(*scene->findComponent("Column/constraints")));
    return task.getConstraintSpace();
}

}  // namespace

// The FEM column is stiffer than the beam (linear tetrahedra, 4 x 4 cells across: its critical mass
// is 1.1-1.2 m_cr), so the two loads bracket m_cr with room for that.
TEST(Buckling, ASelfWeightColumnBelowGreenhillsLoadIsStable) {
    const ConstraintSpace space = solve(0.75 * greenhillMass());
    EXPECT_EQ(space.stability, 1);
    EXPECT_EQ(space.unstableDirections, 0);
    EXPECT_LT(space.deltaE.head<2>().norm(), 0.1) << "the column stands upright";
}

TEST(Buckling, TheUprightColumnAboveGreenhillsLoadIsReportedUnstable) {
    const ConstraintSpace space = solve(1.5 * greenhillMass());
    EXPECT_EQ(space.stability, 0);
    EXPECT_EQ(space.unstableDirections, 2) << "one per bending plane of the square section";
    EXPECT_LT(space.deltaE.head<2>().norm(), 1.0) << "the solve stayed near the straight state";
}
