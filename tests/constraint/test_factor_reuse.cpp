// The ConstraintSolver's fast mode (factor reuse, refactorEvery > 1) on the cable beam of
// CableBeam.h, dynamic: the step with a held factor against the soft-body solver's own linearized
// implicit step, the held compliance (W from (A^-1)_SS) against the exact W at the samples where
// the factor is fresh, the refactorization schedule, configuration errors, and a singular W_aa.
#include "CableBeam.h"

#include "constraint/ConstraintSolver.h"
#include "softbody/MechanicalObject.h"
#include "solver/Simulation.h"

using namespace soro;
using namespace soro::test;

namespace {

const std::string kSolver = "<EulerImplicitSolver rayleighStiffness=\"0.05\" rayleighMass=\"0.1\"/>";

std::string replaced(std::string xml, const std::string& from, const std::string& to) {
    const size_t at = xml.find(from);
    EXPECT_NE(at, std::string::npos) << "not in the scene: " << from;
    if (at != std::string::npos) xml.replace(at, from.size(), to);
    return xml;
}

// The beam under gravity (so it moves), with the given ConstraintSolver attributes.
std::string fallingBeam(const std::vector<BeamCable>& cables, const std::string& solverAttributes) {
    std::string xml = cableBeamScene("large", cables, kSolver);
    xml = replaced(xml, "gravity=\"0 0 0\"", "gravity=\"0 0 -9810\"");
    return replaced(xml, "<ConstraintSolver name=\"constraints\"/>", "<ConstraintSolver name=\"constraints\" " + solverAttributes + "/>");
}

const std::vector<BeamCable> kTwoCables = {{"North", "north", "50 5 9  99 5 9", "-10 5 9", "value=\"0.3\" maxDispVariation=\"0.05\""},
                                           {"East", "east", "50 9 5  99 9 5", "-10 9 5", "value=\"0\" minForce=\"-1e9\""}};

struct SampleRecord {
    long index;
    bool refactored;
    double complianceError;
    Eigen::MatrixXd Wea;
};

struct Recorded {
    std::vector<SampleRecord> samples;
    Eigen::VectorXd x;
};

Recorded run(const std::string& xml, long samples, bool withConstraints = true) {
    auto scene = Scene::loadText(xml, "reuse.xml");
    Simulation simulation(*scene);
    Recorded out;
    RunOptions options;
    options.samples = samples;
    options.outputDirectory = freshDirectory("factor-reuse-run").string();
    const Component* solver = withConstraints ? scene->findComponent("Beam/constraints") : nullptr;
    options.progress = [&](const SampleInfo& s, long) {
        if (!solver) return;
        auto* task = dynamic_cast<ConstraintSolverTask*>(simulation.findTask(*solver));
        const ConstraintSpace& space = task->getConstraintSpace();
        out.samples.push_back({s.index, space.refactored, space.complianceError, space.Wea});
    };
    simulation.run(options);
    auto* body = dynamic_cast<MechanicalObject*>(scene->findComponent("Beam/dofs"));
    out.x = body->getState(simulation.getState()).x;
    return out;
}

}  // namespace

TEST(FactorReuse, FreshFactorStepEqualsTheSolversLinearizedStep) {
    // Reference: the same falling beam without a ConstraintSolver, stepped by EulerImplicitSolver
    // itself (assemble, factor and solve in one linearized step). With refactorEvery = 1 the
    // ConstraintSolver factors A(x_k) and steps with it: the same scheme, another code path.
    std::string withSolver = fallingBeam({}, "");
    std::string alone = cableBeamScene("large", {}, kSolver);
    alone = replaced(alone, "gravity=\"0 0 0\"", "gravity=\"0 0 -9810\"");
    alone = replaced(alone, "<ConstraintSolver name=\"constraints\"/>", "");
    alone = alone.substr(0, alone.find("        <Node name=\"Tip\">")) + "    </Node>\n</Node>";
    const Recorded a = run(withSolver, 30), b = run(alone, 30, false);
    const double motion = (b.x - run(alone, 0, false).x).lpNorm<Eigen::Infinity>();
    ASSERT_GT(motion, 0.1);  // mm: the beam falls
    EXPECT_LE((a.x - b.x).lpNorm<Eigen::Infinity>(), 1e-9 * motion);
}

TEST(FactorReuse, HeldComplianceIsExactWhereTheFactorIsFresh) {
    // W from the held compliance (A^-1)_SS against W from a new factorization of A(x_k) at every
    // sample (checkCompliance): equal to round-off where the factor was just made, different in
    // between (the beam moved; how much is bounded by refreshing: next test).
    for (const std::string way : {"points", "solve"}) {
        SCOPED_TRACE(way);
        const Recorded r = run(fallingBeam(kTwoCables, "refactorEvery=\"4\" checkCompliance=\"true\" heldCompliance=\"" + way + "\""), 24);
        int fresh = 0, held = 0;
        for (const SampleRecord& s : r.samples) {
            if (s.index == 0) continue;
            ASSERT_FALSE(std::isnan(s.complianceError)) << "sample " << s.index;
            // Sample 1 steps from x_0 with the factor of A(x_0) made at sample 0: fresh too.
            if (s.refactored || s.index == 1) {
                ++fresh;
                EXPECT_LE(s.complianceError, 1e-12) << "sample " << s.index;
            } else {
                ++held;
                EXPECT_GT(s.complianceError, 1e-12) << "sample " << s.index;
            }
        }
        EXPECT_GT(fresh, 3);
        EXPECT_GT(held, 10);
    }
}

TEST(FactorReuse, CavityPressureStiffnessIsInTheHeldAndTheCheckingFactor) {
    // A cavity under pressure with a cable: its stiffness -p d2V/dx2 is in A (fem::FollowerLoad)
    // both in the held factor and in the checking one (checkCompliance), so W from the held factor
    // equals the exact W to round-off where the factor is fresh (were it in one only, they would
    // differ by the stiffness's share of A).
    const std::string cavity = R"(        <Node name="Cavity">
            <MechanicalObject name="points" position="50 4 4  52 4 4  50 6 4  50 4 7"/>
            <SurfacePressureConstraint name="cavity" triangles="0 2 1  0 1 3  0 3 2  1 2 3" valueType="pressure" value="20"/>
            <BarycentricMapping/>
        </Node>
)";
    auto withCavity = [&](const std::string& attributes) {
        std::string xml = fallingBeam({kTwoCables[0]}, attributes);
        return xml.insert(xml.find("        <Node name=\"Tip\">"), cavity);
    };
    const Recorded held = run(withCavity("refactorEvery=\"4\" checkCompliance=\"true\""), 16);
    int fresh = 0;
    for (const SampleRecord& s : held.samples) {
        if (s.index == 0) continue;
        ASSERT_EQ(s.Wea.cols(), 2);
        if (s.refactored || s.index == 1) {
            ++fresh;
            EXPECT_LE(s.complianceError, 1e-12) << "sample " << s.index;
        }
    }
    EXPECT_GE(fresh, 4);
    // The pressure grew the chamber on the held factor too.
    EXPECT_GT(held.samples.back().Wea.col(1).norm(), 0);
}

TEST(FactorReuse, BothHeldCompliancesGiveTheSameMotion) {
    // The point compliance (C = J A^-1 J^T made at each factorization) and the per-sample solve
    // A^-1 H_a^T with the same held factor are two computations of the same W and Y.
    const std::string attributes = "refactorEvery=\"4\" heldCompliance=";
    const Recorded a = run(fallingBeam(kTwoCables, attributes + "\"points\""), 20);
    const Recorded b = run(fallingBeam(kTwoCables, attributes + "\"solve\""), 20);
    const double motion = (a.x - run(fallingBeam(kTwoCables, attributes + "\"points\""), 0).x).lpNorm<Eigen::Infinity>();
    ASSERT_GT(motion, 0.1);
    EXPECT_LE((a.x - b.x).lpNorm<Eigen::Infinity>(), 1e-9 * motion);
    EXPECT_LE((a.samples.back().Wea - b.samples.back().Wea).norm(), 1e-10 * b.samples.back().Wea.norm());
}

TEST(FactorReuse, RefactorizationSchedule) {
    // A factor serves refactorEvery steps: made at sample 0 (A(x_0) serves samples 1-4), then at
    // samples 5, 9, 13, ...
    const Recorded r = run(fallingBeam(kTwoCables, "refactorEvery=\"4\""), 20);
    for (const SampleRecord& s : r.samples) {
        const bool expected = s.index == 0 || (s.index >= 5 && (s.index - 1) % 4 == 0);
        EXPECT_EQ(s.refactored, expected) << "sample " << s.index;
    }
}

TEST(FactorReuse, DisplacementCriterionRefreshesOnMotionAndBoundsTheError) {
    // With a refactorEvery too large to matter, only motion triggers a refactorization: a small
    // refactorDisplacement refactors more often and keeps W_ea closer to the exact one.
    auto maxError = [](const Recorded& r, int& refactorizations) {
        double worst = 0;
        refactorizations = 0;
        for (const SampleRecord& s : r.samples) {
            if (s.index == 0) continue;
            refactorizations += s.refactored;
            worst = std::max(worst, s.complianceError);
        }
        return worst;
    };
    int coarse = 0, fine = 0;
    const double coarseError = maxError(run(fallingBeam(kTwoCables, "refactorEvery=\"1000\" checkCompliance=\"true\""), 30), coarse);
    const double fineError = maxError(
        run(fallingBeam(kTwoCables, "refactorEvery=\"1000\" refactorDisplacement=\"0.2\" checkCompliance=\"true\""), 30), fine);
    EXPECT_EQ(coarse, 0);
    EXPECT_GT(fine, 1);
    EXPECT_LT(fineError, 0.5 * coarseError);
}

TEST(FactorReuse, ComplianceToleranceBoundsTheMeasuredError) {
    // complianceTolerance: each factorization measures how fast W_ea drifted per mm of motion
    // and sets the motion allowed until the next; the exact W_ea (checkCompliance, an independent
    // factorization at every sample) then stays within the tolerance, and a tighter tolerance
    // refactors more often.
    struct Outcome {
        double worst = 0;
        int refactorizations = 0;
    };
    auto runWith = [](double tolerance, const std::string& way) {
        const Recorded r = run(fallingBeam(kTwoCables, "refactorEvery=\"1000\" checkCompliance=\"true\" complianceTolerance=\"" +
                                                           std::to_string(tolerance) + "\" heldCompliance=\"" + way + "\""),
                               60);
        Outcome o;
        for (const SampleRecord& s : r.samples) {
            if (s.index == 0) continue;
            o.refactorizations += s.refactored;
            o.worst = std::max(o.worst, s.complianceError);
        }
        return o;
    };
    // Both ways of holding the compliance: the drift measured on the point compliance (points)
    // or by two solves at the rows of the refresh sample (solve).
    for (const std::string way : {"points", "solve"}) {
        SCOPED_TRACE(way);
        const Outcome loose = runWith(0.02, way), tight = runWith(0.005, way);
        std::printf("%s: tolerance 0.02: %d factorizations, worst %.3e; 0.005: %d, worst %.3e\n", way.c_str(), loose.refactorizations,
                    loose.worst, tight.refactorizations, tight.worst);
        EXPECT_LE(loose.worst, 0.02);
        EXPECT_LE(tight.worst, 0.005);
        EXPECT_LT(loose.refactorizations, tight.refactorizations);
        EXPECT_LT(tight.refactorizations, 59);  // the factor is reused at all
        EXPECT_GT(loose.worst, 0.1 * 0.02);     // and the tolerance is what bounds it, not refactoring at every sample
    }
}

TEST(FactorReuse, ConfigurationErrorsNameTheAttribute) {
    auto expectError = [](const std::string& xml, const std::string& attribute, const std::string& fragment) {
        try {
            Scene::loadText(xml, "reuse-bad.xml");
            ADD_FAILURE() << "expected an error about " << attribute;
        } catch (const SceneError& e) {
            const std::string what = e.what();
            EXPECT_EQ(what.rfind("reuse-bad.xml:", 0), 0u) << what;
            EXPECT_NE(what.find(attribute), std::string::npos) << what;
            EXPECT_NE(what.find(fragment), std::string::npos) << what;
        }
    };
    // Quasi-static bodies cannot reuse factors.
    std::string statics = cableBeam("large", "value=\"0.3\"", "value=\"0\" minForce=\"-1e9\"");
    expectError(replaced(statics, "<ConstraintSolver name=\"constraints\"/>", "<ConstraintSolver name=\"constraints\" refactorEvery=\"5\"/>"),
                "refactorEvery", "quasi-static");
    // Nor a step with several Newton iterations.
    std::string newton = replaced(fallingBeam(kTwoCables, "refactorEvery=\"5\""), "<EulerImplicitSolver ", "<EulerImplicitSolver newtonIterations=\"3\" ");
    expectError(newton, "refactorEvery", "newtonIterations=3");
    // Options of factor reuse without factor reuse are refused, not ignored.
    expectError(fallingBeam(kTwoCables, "checkCompliance=\"true\""), "checkCompliance", "refactorEvery > 1");
    expectError(fallingBeam(kTwoCables, "refactorDisplacement=\"1\""), "refactorDisplacement", "refactorEvery > 1");
    expectError(fallingBeam(kTwoCables, "heldCompliance=\"points\""), "heldCompliance", "refactorEvery > 1");
    expectError(fallingBeam(kTwoCables, "complianceTolerance=\"0.01\""), "complianceTolerance", "refactorEvery > 1");
    expectError(fallingBeam(kTwoCables, "refactorEvery=\"10\" complianceTolerance=\"1.5\""), "complianceTolerance", "1");
}

TEST(FactorReuse, SingularActuatorCompliance) {
    // Two displacement-driven cables along the same path: W_aa is singular, their tensions are
    // undetermined. A runtime error names the sample and both cables.
    const std::string xml = cableBeamScene("small", {{"North", "north", "50 5 9  99 5 9", "-10 5 9", "value=\"0.2\""},
                                                     {"Twin", "twin", "50 5 9  99 5 9", "-10 5 9", "value=\"0.1\""}});
    auto scene = Scene::loadText(xml, "twins.xml");
    Simulation simulation(*scene);
    RunOptions options;
    options.samples = 3;
    options.outputDirectory = freshDirectory("factor-reuse-twins").string();
    try {
        simulation.run(options);
        ADD_FAILURE() << "expected a singular W_aa";
    } catch (const std::exception& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("W_aa is singular at sample 1"), std::string::npos) << what;
        EXPECT_NE(what.find("'north'"), std::string::npos) << what;
        EXPECT_NE(what.find("'twin'"), std::string::npos) << what;
    }
}
