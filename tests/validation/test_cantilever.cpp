// Static cantilever validation on the scenes of scenes/beam/ (loaded from their files, with
// --set-style overrides). Figures are printed (ctest -V) and collected in docs/validation.md.
#include "BeamUtil.h"

#include "softbody/MeshSource.h"

#include <cstdio>

using namespace soro;
using namespace soro::test;

namespace {

AttributeOverride meshOverride(const std::string& mesh) { return {"Beam/loader.filename", beamFile(mesh)}; }
AttributeOverride loadOverride(double forceZ) { return {"Beam/load.totalForce", "0 0 " + formatValue(forceZ)}; }

struct StaticResult {
    Eigen::VectorXd rest, x;
    double tipZ = 0;  // mm
    // Mean axial displacement of the tip face (mm; the bent beam shortens along x).
    double tipX() const {
        double dx = 0;
        int count = 0;
        for (int i = 0; i < rest.size() / 3; ++i)
            if (rest[3 * i] > kLength - 1e-3) dx += x[3 * i] - rest[3 * i], ++count;
        return dx / count;
    }
};

StaticResult solveStatic(const std::string& scene, std::vector<AttributeOverride> overrides, const std::string& tag) {
    auto s = loadBeam(scene, std::move(overrides));
    StaticResult r;
    r.rest = beamBody(*s).getRestPositions();
    r.x = runBeam(*s, 1, "validation/" + tag);
    r.tipZ = tipDisplacementZ(r.rest, r.x);
    return r;
}

}  // namespace

// Reference: Timoshenko beam theory (BeamUtil.h). Linear tetrahedra lock in bending, the more so
// as nu -> 0.5, so the FEM tip deflection is below the beam value and approaches it from below
// under refinement (a conforming displacement FEM underestimates the compliance). We report the
// three ratios and assert only monotone convergence and a band for the finest mesh, stated before
// measuring: 0.75 <= ratio <= 1.02 (with h = 1.6 mm, about six elements through the thickness; the
// upper bound allows for the difference between beam theory and the 3D clamped solid).
TEST(CantileverValidation, LinearMeshConvergenceTowardTimoshenko) {
    const double force = 2.0;  // mN, the scene's tip load
    const double reference = timoshenkoTipDeflection(force);
    const char* meshes[] = {"beam_coarse.msh", "beam_medium.msh", "beam_fine.msh"};
    const double h[] = {5.0, 2.5, 1.6};
    double ratios[3];
    std::printf("cantilever_linear_static.xml, tip load %g mN: Timoshenko delta = %.4f mm\n", force, reference);
    std::printf("  %-16s %6s %7s %8s %12s %10s\n", "mesh", "h(mm)", "nodes", "tets", "delta(mm)", "ratio");
    for (int m = 0; m < 3; ++m) {
        auto scene = loadBeam("cantilever_linear_static.xml", {meshOverride(meshes[m]), loadOverride(-force)});
        MechanicalObject& body = beamBody(*scene);
        Eigen::VectorXd x = runBeam(*scene, 1, "validation/convergence");
        double delta = -tipDisplacementZ(body.getRestPositions(), x);
        ratios[m] = delta / reference;
        auto* loader = scene->findComponent("Beam/loader");
        const auto& tets = dynamic_cast<const MeshSource*>(loader)->getTetrahedra();
        std::printf("  %-16s %6.2f %7d %8zu %12.4f %10.4f\n", meshes[m], h[m], body.getNodeCount(), tets.size(), delta, ratios[m]);
    }
    EXPECT_LT(ratios[0], ratios[1]);
    EXPECT_LT(ratios[1], ratios[2]);
    EXPECT_GE(ratios[2], 0.75);
    EXPECT_LE(ratios[2], 1.02);
}

// Reference: the linear model (small-strain theory is the limit of every finite-strain model as
// the load goes to zero). Under a tip load of 1e-4 mN (deflection/length ~ 3e-6) the corotational
// (large, polar), Neo-Hookean and St Venant-Kirchhoff displacement fields agree with the linear
// one to 1e-4 relative (max norm over all nodes).
TEST(CantileverValidation, SmallLoadLimitMatchesLinear) {
    const double force = 1e-4;
    std::vector<AttributeOverride> base = {loadOverride(-force)};
    StaticResult linear = solveStatic("cantilever_linear_static.xml", base, "small-linear");
    const double scale = (linear.x - linear.rest).cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 0.0);
    std::printf("small-load limit, medium mesh, tip load %g mN: linear tip deflection %.6e mm\n", force, -linear.tipZ);
    struct Case {
        const char* label;
        const char* scene;
        std::vector<AttributeOverride> extra;
    } cases[] = {
        {"large", "cantilever_large_static.xml", {}},
        {"polar", "cantilever_polar_static.xml", {}},
        {"NeoHookean", "cantilever_neohookean_static.xml", {}},
        {"StVK", "cantilever_neohookean_static.xml", {{"Beam/fem.material", "StVenantKirchhoff"}}},
    };
    for (const auto& c : cases) {
        auto overrides = base;
        overrides.insert(overrides.end(), c.extra.begin(), c.extra.end());
        StaticResult r = solveStatic(c.scene, overrides, std::string("small-") + c.label);
        double fieldError = (r.x - linear.x).cwiseAbs().maxCoeff() / scale;
        double tipError = std::abs(r.tipZ - linear.tipZ) / std::abs(linear.tipZ);
        std::printf("  %-11s tip %.6e mm, tip rel. diff %.2e, field rel. diff (max) %.2e\n", c.label, -r.tipZ, tipError, fieldError);
        EXPECT_LT(fieldError, 1e-4) << c.label;
        EXPECT_LT(tipError, 1e-4) << c.label;
    }
}

// Large deflection: the tip load for which Timoshenko's (linear) deflection is L/3. Reported for a
// later comparison with an independent FEM code; checked only to be finite and smaller than the
// linear FEM deflection (geometric stiffening: the load turns towards the axis of the bent beam).
TEST(CantileverValidation, LargeDeflectionStiffensRelativeToLinear) {
    const double force = (kLength / 3.0) / timoshenkoTipDeflection(1.0);  // mN
    // The solver's residual tolerance is raised from 1e-10 to 1e-8 (relative to the load): at this
    // load the round-off floor of the residual is above 1e-10 ||f_ext|| and the default stalls
    // (reported as a StaticNewton issue in docs/validation.md); 1e-8 keeps the deflections exact to
    // far more digits than printed.
    std::vector<AttributeOverride> base = {loadOverride(-force),
                                           {"Beam/solver.loadSteps", "5"},
                                           {"Beam/solver.relative_residual_tolerance_threshold", "1e-8"}};
    StaticResult linear = solveStatic("cantilever_linear_static.xml", base, "large-linear");
    std::printf("large deflection, medium mesh (beam_medium.msh), tip load %.4f mN (Timoshenko linear delta = L/3):\n", force);
    std::printf("  %-11s tip dz %9.4f mm, tip dx %9.4f mm\n", "linear", linear.tipZ, linear.tipX());
    struct Case {
        const char* label;
        const char* scene;
        std::vector<AttributeOverride> extra;
    } cases[] = {
        {"large", "cantilever_large_static.xml", {}},
        {"polar", "cantilever_polar_static.xml", {}},
        {"NeoHookean", "cantilever_neohookean_static.xml", {}},
        {"StVK", "cantilever_neohookean_static.xml", {{"Beam/fem.material", "StVenantKirchhoff"}}},
    };
    for (const auto& c : cases) {
        auto overrides = base;
        overrides.insert(overrides.end(), c.extra.begin(), c.extra.end());
        StaticResult r = solveStatic(c.scene, overrides, std::string("large-") + c.label);
        std::printf("  %-11s tip dz %9.4f mm, tip dx %9.4f mm, |dz|/|dz_linear| %.4f\n", c.label, r.tipZ, r.tipX(), r.tipZ / linear.tipZ);
        EXPECT_TRUE(r.x.allFinite()) << c.label;
        EXPECT_LT(std::abs(r.tipZ), std::abs(linear.tipZ)) << c.label;
        EXPECT_GT(std::abs(r.tipZ), 0.0) << c.label;
    }
}
