// The SoftRobots Trunk quasi-static (scenes/softrobots/trunk_static.xml) against its damped
// dynamic run (trunk_dynamic.xml, the tutorial's solvers): the same equilibrium, a second method.
// Label "experiment" (tests/softrobots/CMakeLists.txt): about two minutes in Release, outside the
// sanitizer build. The mesh is reference data outside the repository: skipped when absent.
// Units: mm, kg, s, mN.
#include "RobotRun.h"

using namespace soro;
using namespace soro::test;

namespace {

TEST(SoftRobotsTrunk, QuasiStaticEquilibriumWithL0At20mmIsTheSettledDynamicOne) {
    // Cable L0 shortened 20 mm at 1 mm per sample, the others held at their length: quasi-static,
    // every sample converged (the constrained Newton on SOFA's "large" force, with its exact
    // Jacobian by GMRES) to an equilibrium the stability check finds stable; the last one (one
    // sample after the stroke) is where the dynamic run settles after 15 s, within 0.05 mm.
    SKIP_WITHOUT("softrobots-trunk/trunk.vtk");
    RobotRun quasiStatic("trunk_static.xml", "Trunk/constraints", 21, {{"Trunk/constraints.stabilityCheck", "every"}});
    RobotRun dynamic("trunk_dynamic.xml", "Trunk/constraints", 1500);
    const ConstraintSpace& s = quasiStatic.last();
    const ConstraintSpace& d = dynamic.last();
    std::printf("trunk: quasi-static tip %s (L0 %.4f mm, tensions %s mN), dynamic tip %s after 15 s (moving %.3g mm over the last second)\n",
                format(s.deltaE).c_str(), s.deltaA[0], format(s.lambda).c_str(), format(d.deltaE).c_str(), dynamic.effectorMotionOverLast(100));
    EXPECT_NEAR(s.deltaA[0], 20, 1e-6);
    EXPECT_EQ(s.stability, 1);
    EXPECT_EQ(s.unstableDirections, 0);
    ASSERT_LT(dynamic.effectorMotionOverLast(100), 0.05);
    EXPECT_LT((s.deltaE - d.deltaE).cwiseAbs().maxCoeff(), 0.05);
    for (Eigen::Index i = 0; i < s.lambda.size(); ++i) EXPECT_NEAR(s.lambda[i], d.lambda[i], 0.01 * s.lambda.cwiseAbs().maxCoeff()) << i;
}

}  // namespace
