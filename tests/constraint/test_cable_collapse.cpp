// A cable segment collapsing (CableBase::describeCollapsedSegment, docs/constraints.md "Cables whose
// via points collapse"): the segment lengths against their rest lengths, measured on the cable
// beam with the cable's points on mesh nodes (so that a point is its node).
#include "CableBeam.h"

#include "constraint/CableConstraint.h"
#include "softbody/MechanicalObject.h"
#include "solver/Simulation.h"

#include <gtest/gtest.h>

using namespace soro;
using namespace soro::test;

namespace {

struct CableCollapse : ::testing::Test {
    // Pull point (-10 5 5), points on the nodes (50 5 5) and (60 5 5): segments of 60 and 10 mm.
    std::unique_ptr<Scene> scene =
        Scene::loadText(cableBeamScene("large", {{"Cable", "cable", "50 5 5  60 5 5", "-10 5 5", ""}}), "collapse.xml");
    Simulation simulation{*scene};
    const CableBase& cable = dynamic_cast<const CableBase&>(*scene->findComponent("Beam/Cable/cable"));
    Eigen::VectorXd x = dynamic_cast<const MechanicalObject&>(*scene->findComponent("Beam/dofs")).getState(simulation.getState()).x;

    // The DOFs of the node at p.
    Eigen::Index nodeAt(const fem::Vec3& p) const {
        for (Eigen::Index i = 0; i < x.size() / 3; ++i)
            if ((x.segment<3>(3 * i) - p).norm() < 1e-9) return 3 * i;
        throw std::runtime_error("no node at the point");
    }
};

}  // namespace

TEST_F(CableCollapse, NoSegmentIsCollapsedAtRest) { EXPECT_EQ(cable.describeCollapsedSegment(x, 0.05), ""); }

TEST_F(CableCollapse, ASegmentShorterThanTheFractionOfItsRestLengthIsNamed) {
    // Point 1 moved to 0.4 mm from point 0: 4 % of its 10 mm.
    x.segment<3>(nodeAt(fem::Vec3(60, 5, 5))) = fem::Vec3(50.4, 5, 5);
    EXPECT_EQ(cable.describeCollapsedSegment(x, 0.05), "points 0 and 1 of MechanicalObject 'points' are 0.4 mm apart, 10 mm at rest");
    // 6 %: not collapsed at 5 %, collapsed at 7 %.
    x.segment<3>(nodeAt(fem::Vec3(50.4, 5, 5))) = fem::Vec3(50.6, 5, 5);
    EXPECT_EQ(cable.describeCollapsedSegment(x, 0.05), "");
    EXPECT_NE(cable.describeCollapsedSegment(x, 0.07), "");
}

TEST_F(CableCollapse, TheSegmentFromThePullPointCounts) {
    // Point 0 moved to 0.3 mm from the pull point: 0.5 % of its 60 mm (point 1 stays: 70 mm away).
    x.segment<3>(nodeAt(fem::Vec3(50, 5, 5))) = fem::Vec3(-9.7, 5, 5);
    EXPECT_EQ(cable.describeCollapsedSegment(x, 0.05), "the pull point and point 0 of MechanicalObject 'points' are 0.3 mm apart, 60 mm at rest");
}

TEST_F(CableCollapse, PointsThatPassedEachOtherAreCollapsedOnlyWhileClose) {
    // The length, not the direction, is measured: point 1 just past point 0 is collapsed, far past
    // it (a segment reversed but long) is not.
    x.segment<3>(nodeAt(fem::Vec3(60, 5, 5))) = fem::Vec3(49.8, 5, 5);
    EXPECT_NE(cable.describeCollapsedSegment(x, 0.05), "");
    x.segment<3>(nodeAt(fem::Vec3(49.8, 5, 5))) = fem::Vec3(40, 5, 5);
    EXPECT_EQ(cable.describeCollapsedSegment(x, 0.05), "");
}
