// Dynamic validation: the free-vibration period of the cantilever scene against the first
// eigenfrequency of (K, M), and the energy behaviour of undamped backward Euler.
#include "BeamUtil.h"

#include "fem/BoxMesh.h"
#include "fem/CorotationalTetrahedronFEM.h"
#include "fem/ImplicitEuler.h"
#include "fem/LinearTetrahedronFEM.h"
#include "fem/SoftBodyModel.h"
#include "softbody/MeshSource.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cstdio>

using namespace soro;
using namespace soro::test;

namespace {

struct DenseSink : fem::ElementMatrixSink {
    Eigen::MatrixXd K;
    void addElementMatrix(const fem::Tet& t, const fem::Mat12& Ke) override {
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) K.block<3, 3>(3 * t[a], 3 * t[b]) += Ke.block<3, 3>(3 * a, 3 * b);
    }
};

// Linear interpolation of the times where the sampled signal changes sign.
std::vector<double> zeroCrossings(const std::vector<double>& t, const std::vector<double>& u) {
    std::vector<double> crossings;
    for (size_t k = 1; k < u.size(); ++k)
        if ((u[k - 1] < 0) != (u[k] < 0)) crossings.push_back(t[k - 1] + (t[k] - t[k - 1]) * u[k - 1] / (u[k - 1] - u[k]));
    return crossings;
}

}  // namespace

// Reference: the generalized eigenproblem K phi = omega^2 M phi of the clamped mesh, assembled
// here into dense matrices (K from fem::LinearTetrahedronFEM, the consistent mass
// rho V / 20 (1 + d_ab) I3 written out below, as the scene's MeshMatrixMass) with the clamped DOFs
// removed, solved by Eigen's GeneralizedSelfAdjointEigenSolver. The scene
// (cantilever_linear_dynamic.xml, coarse mesh, undamped EulerImplicitSolver) is released from the
// static shape under the 2 mN tip load (computed by cantilever_linear_static.xml) with the load
// removed; the period is measured from the zero crossings of the tip deflection.
// Backward Euler on a mode of frequency omega has the amplification 1/(1 -+ i omega h), i.e. a
// phase atan(omega h) per step: its period is T_h = T omega h / atan(omega h) = T (1 + (omega h)^2/3
// + ...). With h = T/400 that is +8e-5, far below the 2% tolerance; the printed "BE-predicted"
// period includes it.
TEST(DynamicsValidation, FreeVibrationPeriodMatchesFirstEigenfrequency) {
    const std::string mesh = beamFile("beam_coarse.msh");
    // The scene's mesh, read back from its topology; clamped DOFs as the scene's BoxROI (x <= 0.001).
    auto probe = loadBeam("cantilever_linear_dynamic.xml");
    const Eigen::VectorXd rest = beamBody(*probe).getRestPositions();
    const auto& tets = dynamic_cast<const MeshSource*>(probe->findComponent("Beam/topology"))->getTetrahedra();
    const int n = static_cast<int>(rest.size() / 3);

    // K: linear elasticity at rest; M: consistent mass by hand.
    fem::LinearTetrahedronFEM linear(rest, tets, kYoung, kPoisson);
    DenseSink K;
    K.K = Eigen::MatrixXd::Zero(3 * n, 3 * n);
    linear.addStiffness(rest, K);
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(3 * n, 3 * n);
    for (const auto& t : tets) {
        Eigen::Matrix3d D;
        for (int c = 0; c < 3; ++c) D.col(c) = rest.segment<3>(3 * t[c + 1]) - rest.segment<3>(3 * t[0]);
        const double volume = D.determinant() / 6.0;
        ASSERT_GT(volume, 0.0);
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b)
                M.block<3, 3>(3 * t[a], 3 * t[b]) += kDensity * volume / 20.0 * (a == b ? 2.0 : 1.0) * Eigen::Matrix3d::Identity();
    }
    std::vector<int> freeDofs;
    for (int i = 0; i < n; ++i)
        if (rest[3 * i] > 1e-3)
            for (int a = 0; a < 3; ++a) freeDofs.push_back(3 * i + a);
    const int m = static_cast<int>(freeDofs.size());
    Eigen::MatrixXd Kff(m, m), Mff(m, m);
    for (int r = 0; r < m; ++r)
        for (int c = 0; c < m; ++c) Kff(r, c) = K.K(freeDofs[r], freeDofs[c]), Mff(r, c) = M(freeDofs[r], freeDofs[c]);
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(Kff, Mff);
    ASSERT_EQ(eig.info(), Eigen::Success);

    // The first bending mode in z: the lowest mode whose tip moves more along z than along y
    // (the square section makes the y and z bending modes nearly equal).
    double omegaZ = 0, omegaY = 0;
    for (int k = 0; k < m && (omegaZ == 0 || omegaY == 0); ++k) {
        Eigen::VectorXd phi = Eigen::VectorXd::Zero(3 * n);
        for (int r = 0; r < m; ++r) phi[freeDofs[r]] = eig.eigenvectors()(r, k);
        double tipY = 0, tipZ = 0;
        for (int i = 0; i < n; ++i)
            if (rest[3 * i] > kLength - 1e-3) tipY += phi[3 * i + 1], tipZ += phi[3 * i + 2];
        double omega = std::sqrt(eig.eigenvalues()[k]);
        if (std::abs(tipZ) > std::abs(tipY) && omegaZ == 0) omegaZ = omega;
        if (std::abs(tipY) > std::abs(tipZ) && omegaY == 0) omegaY = omega;
    }
    ASSERT_GT(omegaZ, 0.0);
    // For information: the lumped (row-sum) mass would give the lowest bending frequency
    Eigen::MatrixXd Mlumped = Mff.rowwise().sum().asDiagonal();
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eigLumped(Kff, Mlumped, Eigen::EigenvaluesOnly);
    const double omegaLumped = std::sqrt(eigLumped.eigenvalues()[0]);
    const double period = 2 * M_PI / omegaZ;
    const double dt = period / 400;
    const double periodBE = period * omegaZ * dt / std::atan(omegaZ * dt);

    // Static shape under the tip load, by the static scene on the same mesh.
    auto statics = loadBeam("cantilever_linear_static.xml", {{"Beam/loader.filename", mesh}});
    Eigen::VectorXd x0 = runBeam(*statics, 1, "validation/period-static");
    ASSERT_EQ(x0.size(), rest.size());

    // Release: the dynamic scene without load, started from the static shape at rest.
    auto scene = loadBeam("cantilever_linear_dynamic.xml", {{"root.dt", formatValue(dt)}, {"Beam/load.totalForce", "0 0 0"}});
    MechanicalObject& body = beamBody(*scene);
    Simulation simulation(*scene);
    SimTK::State start = simulation.getState();
    body.updState(start).x = x0;
    simulation.setState(start);
    RunOptions options;
    options.samples = 2;  // read the tip every 2 samples (zero crossings interpolated linearly)
    options.outputDirectory = freshDirectory("validation/period").string();
    std::vector<double> times{0.0}, tip{tipDisplacementZ(rest, x0)};
    const double duration = 3.3 * period;
    while (times.back() < duration) {
        simulation.run(options);
        times.push_back(simulation.getState().getTime());
        tip.push_back(tipDisplacementZ(rest, body.getState(simulation.getState()).x));
    }
    std::vector<double> crossings = zeroCrossings(times, tip);

    // Second prediction, from the same eigen-solution: modal superposition of the release, each
    // mode advanced by exact backward Euler (x1 = (x0 + h v0)/(1 + omega^2 h^2), v1 = (x1 - x0)/h),
    // sampled like the scene. It accounts for the second, nearly degenerate bending mode: on this
    // unstructured mesh the two lowest modes are tilted from the y and z axes, so the release under
    // a z load excites both and the tip-z signal beats slightly.
    Eigen::VectorXd u0(m);
    for (int r = 0; r < m; ++r) u0[r] = x0[freeDofs[r]] - rest[freeDofs[r]];
    Eigen::VectorXd q = eig.eigenvectors().transpose() * (Mff * u0), qd = Eigen::VectorXd::Zero(m);  // phi^T M phi = 1
    Eigen::VectorXd tipOfMode = Eigen::VectorXd::Zero(m);  // mean tip z of each mode
    {
        std::vector<int> tipRows;
        for (int r = 0; r < m; ++r)
            if (freeDofs[r] % 3 == 2 && rest[freeDofs[r] - 2] > kLength - 1e-3) tipRows.push_back(r);
        for (int r : tipRows) tipOfMode += eig.eigenvectors().row(r).transpose() / double(tipRows.size());
    }
    std::vector<double> modalTip{tipOfMode.dot(q)};
    for (size_t k = 1; k < times.size(); ++k) {
        for (int s = 0; s < 2; ++s)
            for (int j = 0; j < m; ++j) {
                const double w2h2 = eig.eigenvalues()[j] * dt * dt;
                const double qNew = (q[j] + dt * qd[j]) / (1 + w2h2);
                qd[j] = (qNew - q[j]) / dt;
                q[j] = qNew;
            }
        modalTip.push_back(tipOfMode.dot(q));
    }
    std::vector<double> modalCrossings = zeroCrossings(times, modalTip);
    ASSERT_EQ(modalCrossings.size(), crossings.size());
    const double modalPeriod = 2 * (modalCrossings.back() - modalCrossings[1]) / (modalCrossings.size() - 2);
    double modalTipError = 0;
    for (size_t k = 0; k < tip.size(); ++k) modalTipError = std::max(modalTipError, std::abs(tip[k] - modalTip[k]));
    ASSERT_GE(crossings.size(), 5u);
    // Skip the first crossing (higher modes have not yet decayed); half a period between crossings.
    const double measured = 2 * (crossings.back() - crossings[1]) / (crossings.size() - 2);
    double lastAmplitude = 0;
    for (size_t k = 0; k < tip.size(); ++k)
        if (times[k] > times.back() - period) lastAmplitude = std::max(lastAmplitude, std::abs(tip[k]));

    std::printf("free vibration, coarse mesh (%d nodes, %zu tets, %d free DOFs), consistent mass:\n", n, tets.size(), m);
    std::printf("  eigen: f_z = %.5f Hz (T = %.6f s), f_y = %.5f Hz; lowest with the lumped mass %.5f Hz\n", omegaZ / (2 * M_PI), period,
                omegaY / (2 * M_PI), omegaLumped / (2 * M_PI));
    std::printf("  scene: dt = %.4e s (%.0f samples/period), static tip %.4f mm\n", dt, period / dt, tip[0]);
    std::printf("  measured T = %.6f s over %zu crossings; rel. error vs eigen %.3e; BE-predicted T = %.6f s (rel. %.1e), "
                "measured vs BE-predicted %.3e\n",
                measured, crossings.size() - 1, measured / period - 1, periodBE, periodBE / period - 1, measured / periodBE - 1);
    std::printf("  modal superposition + BE per mode: T = %.6f s; measured vs modal %.3e; max |tip - modal tip| %.3e mm\n", modalPeriod,
                measured / modalPeriod - 1, modalTipError);
    std::printf("  half periods between crossings (s):");
    for (size_t k = 1; k < crossings.size(); ++k) std::printf(" %.6f", crossings[k] - crossings[k - 1]);
    std::printf("\n");
    std::printf("  amplitude in the last period %.4f mm (%.1f%% of the initial, backward Euler dissipation)\n", lastAmplitude,
                100 * lastAmplitude / std::abs(tip[0]));
    EXPECT_LT(std::abs(measured / period - 1), 0.02);
    // The scene against the modal prediction: the same linear recurrence computed two ways, equal up
    // to round-off (1e-6 is a wide margin).
    EXPECT_LT(std::abs(measured / modalPeriod - 1), 1e-6);
    EXPECT_LT(modalTipError, 1e-6 * std::abs(tip[0]));
}

namespace {

// A BoxMesh cantilever (100 x 10 x 10 mm, 10 x 2 x 2 cells) as a fem::SoftBodyModel.
struct BoxBeam {
    fem::TetMesh mesh = fem::makeBoxMesh(fem::Vec3(kLength, kWidth, kHeight), 10, 2, 2);
    std::unique_ptr<fem::ForceField> field;
    fem::SoftBodyModel model;
    Eigen::VectorXd rest, tipLoad;

    explicit BoxBeam(bool corotational, double force) {
        const int n = static_cast<int>(mesh.points.size());
        rest.resize(3 * n);
        for (int i = 0; i < n; ++i) rest.segment<3>(3 * i) = mesh.points[i];
        if (corotational)
            field = std::make_unique<fem::CorotationalTetrahedronFEM>(rest, mesh.tetrahedra, kYoung, kPoisson,
                                                                      fem::CorotationalTetrahedronFEM::Method::Polar);
        else
            field = std::make_unique<fem::LinearTetrahedronFEM>(rest, mesh.tetrahedra, kYoung, kPoisson);
        model.nodeCount = n;
        model.tetrahedra = mesh.tetrahedra;
        model.forceFields = {field.get()};
        model.restPositions = rest;
        model.lumpedMass = Eigen::VectorXd::Constant(3 * n, kDensity * kLength * kWidth * kHeight / n);
        tipLoad = Eigen::VectorXd::Zero(3 * n);
        int tipNodes = 0;
        for (int i = 0; i < n; ++i) tipNodes += mesh.points[i].x() > kLength - 1e-9;
        for (int i = 0; i < n; ++i) {
            if (mesh.points[i].x() < 1e-9)
                for (int a = 0; a < 3; ++a) model.fixedDofs.push_back(3 * i + a);
            if (mesh.points[i].x() > kLength - 1e-9) tipLoad[3 * i + 2] = -force / tipNodes;
        }
    }
};

// Runs `steps` undamped backward-Euler steps from rest under the tip load; returns the total
// energies E_k = 1/2 v.M v + W(x) - f_ext.x, k = 0..steps, and the largest kinetic energy.
std::vector<double> runEnergies(BoxBeam& beam, int newtonIterations, double h, int steps, double& maxKinetic) {
    fem::ImplicitEulerSettings settings;
    settings.newtonIterations = newtonIterations;
    settings.residualTolerance = 1e-9;  // relative to max(||f_ext||, 1 mN)
    fem::ImplicitEuler euler(beam.model, settings);
    Eigen::VectorXd x = beam.rest, v = Eigen::VectorXd::Zero(x.size());
    std::vector<double> energies{euler.calcTotalEnergy(x, v, beam.tipLoad)};
    maxKinetic = 0;
    for (int k = 0; k < steps; ++k) {
        euler.step(x, v, beam.tipLoad, h);
        energies.push_back(euler.calcTotalEnergy(x, v, beam.tipLoad));
        maxKinetic = std::max(maxKinetic, 0.5 * v.dot(euler.applyMass(v)));
    }
    return energies;
}

void checkNonIncreasing(const char* label, const std::vector<double>& energies, double maxKinetic) {
    // Round-off allowance: 1e-10 of the energy scale (the largest kinetic energy reached).
    const double tolerance = 1e-10 * maxKinetic;
    double worstIncrease = -INFINITY;
    int increases = 0;
    for (size_t k = 1; k < energies.size(); ++k) {
        worstIncrease = std::max(worstIncrease, energies[k] - energies[k - 1]);
        increases += energies[k] > energies[k - 1] + tolerance;
    }
    std::printf("  %-28s E_0 = %.6e, E_end = %.6e nJ, max kinetic %.4e nJ, largest step change %+.3e nJ\n", label, energies.front(),
                energies.back(), maxKinetic, worstIncrease);
    EXPECT_GT(maxKinetic, 0.0) << label;
    EXPECT_EQ(increases, 0) << label << ": energy increased in " << increases << " steps (largest +" << worstIncrease << ")";
    EXPECT_LT(energies.back(), energies.front()) << label;
}

}  // namespace

// Reference: the discrete energy balance of backward Euler. For a step x1 = x0 + h v1,
// M (v1 - v0) = h (f_ext - grad W(x1)):
//   E1 - E0 = -1/2 |v1 - v0|_M^2 - [W(x0) - W(x1) - grad W(x1).(x0 - x1)] <= 0
// whenever W is convex along the step (always for the linear model; for the corotational one while
// the tangent stays positive definite, as in this bending motion). Undamped, from rest under a
// suddenly applied tip load; the corotational run with converged Newton steps.
TEST(DynamicsValidation, UndampedBackwardEulerNeverGainsEnergy) {
    std::printf("undamped backward Euler, BoxMesh 10x2x2 cantilever, h = 2 ms, 300 steps:\n");
    double maxKinetic = 0;
    BoxBeam linear(false, 2.0);
    std::vector<double> energies = runEnergies(linear, 1, 0.002, 300, maxKinetic);
    checkNonIncreasing("linear, 2 mN, 1 Newton it.", energies, maxKinetic);
    BoxBeam polar(true, 10.0);
    energies = runEnergies(polar, 8, 0.002, 300, maxKinetic);
    checkNonIncreasing("polar, 10 mN, converged", energies, maxKinetic);
}

// Reference: a second model. A fem::PointMass m along z at a node (weights 1, 0, 0, 0 of one of
// its tetrahedra) is the same inertia as m added to that node's lumped z mass; and in a tetrahedron
// with general weights w, a point mass along z in the step equals that extra mass lumped at a node
// when all four weights sit on that node. Trajectories under a tip load, with Rayleigh damping
// on K only (the point mass takes none of the mass-proportional part), by step()
// (converged Newton) and by stepWithHeldFactor (the linearized step).
TEST(DynamicsValidation, PointMassEqualsALumpedMassAlongItsDirection) {
    const double h = 0.005, pointMass = 2e-4;  // s, kg (three times a node's mass)
    for (const bool held : {false, true}) {
        BoxBeam withPoint(true, 20.0), lumped(true, 20.0);
        // A tip node and a tetrahedron holding it.
        const int n = static_cast<int>(withPoint.mesh.points.size());
        int node = -1;
        for (int i = 0; i < n && node < 0; ++i)
            if (withPoint.mesh.points[i].x() > kLength - 1e-9) node = i;
        fem::PointMass p;
        for (const fem::Tet& t : withPoint.mesh.tetrahedra) {
            const auto at = std::find(t.begin(), t.end(), node);
            if (at == t.end()) continue;
            p.nodes = t;
            p.weights = Eigen::Vector4d::Zero();
            p.weights[at - t.begin()] = 1;
            break;
        }
        p.direction = fem::Vec3::UnitZ();
        p.mass = pointMass;
        lumped.model.lumpedMass[3 * node + 2] += pointMass;

        fem::ImplicitEulerSettings settings;
        settings.rayleighStiffness = 0.01;
        settings.newtonIterations = held ? 1 : 4;
        fem::ImplicitEuler a(withPoint.model, settings), b(lumped.model, settings);
        a.setPointMasses({p});
        Eigen::VectorXd xa = withPoint.rest, va = Eigen::VectorXd::Zero(xa.size()), xb = xa, vb = va;
        double largest = 0, motion = 0;
        for (int k = 0; k < 40; ++k) {
            if (held) {
                a.factorAt(xa, h);
                b.factorAt(xb, h);
                a.stepWithHeldFactor(xa, va, withPoint.tipLoad, h);
                b.stepWithHeldFactor(xb, vb, lumped.tipLoad, h);
            } else {
                a.step(xa, va, withPoint.tipLoad, h);
                b.step(xb, vb, lumped.tipLoad, h);
            }
            largest = std::max(largest, (xa - xb).cwiseAbs().maxCoeff());
            motion = std::max(motion, (xa - withPoint.rest).cwiseAbs().maxCoeff());
        }
        std::printf("  point mass vs lumped (%s): largest difference %.3e mm over a motion of %.3f mm\n", held ? "held factor" : "step",
                    largest, motion);
        EXPECT_GT(motion, 0.1);
        EXPECT_LT(largest, 1e-9 * motion) << (held ? "held factor" : "step");
    }
    // Bad point masses.
    BoxBeam beam(false, 1.0);
    fem::ImplicitEuler euler(beam.model, {});
    fem::PointMass bad;
    bad.nodes = beam.mesh.tetrahedra.front();
    bad.weights = Eigen::Vector4d::Constant(0.25);
    bad.mass = -1;
    EXPECT_THROW(euler.setPointMasses({bad}), std::invalid_argument);
    bad.mass = 1e-4;
    bad.direction = fem::Vec3(0, 0, 2);
    EXPECT_THROW(euler.setPointMasses({bad}), std::invalid_argument);
}

namespace {

// K (tangent) or K+ (the force field's positive tangent) of the beam at x, dense.
Eigen::MatrixXd denseStiffness(const BoxBeam& beam, const Eigen::VectorXd& x, bool positive) {
    DenseSink sink;
    sink.K = Eigen::MatrixXd::Zero(x.size(), x.size());
    if (positive) beam.field->addPositiveStiffness(x, sink);
    else beam.field->addStiffness(x, sink);
    return sink.K;
}

}  // namespace

// Reference: the energy balance of a converged backward-Euler step (above) with the damping,
//   E1 - E0 = -1/2 |v1 - v0|_M^2 - [W(x0) - W(x1) - grad W(x1).(x0 - x1)] - h v1.D v1,
// so the damping's share, h v1.D v1 = (beta/h) u.K_D(x0) u (alpha = 0, u = x1 - x0), is measured
// from the energies and compared with K_D computed on its own: K(x0) by default, the positive
// tangent R K0 R^T with positiveDamping, whose share is never negative: that damping only takes
// energy out. A large bending under a tip load, polar corotational (formulation energy).
TEST(DynamicsValidation, DampingTakesItsShareOfTheEnergyWithTheStiffnessItNames) {
    const double h = 0.002, beta = 0.01;
    for (const bool positive : {false, true}) {
        BoxBeam beam(true, 20.0);
        fem::ImplicitEulerSettings settings;
        settings.newtonIterations = 20;
        settings.residualTolerance = 1e-11;
        settings.rayleighStiffness = beta;
        settings.positiveDamping = positive;
        fem::ImplicitEuler euler(beam.model, settings);
        Eigen::VectorXd x = beam.rest, v = Eigen::VectorXd::Zero(x.size());
        double worst = 0, largestShare = 0, smallestRelativeEigenvalue = INFINITY;
        for (int k = 0; k < 60; ++k) {
            const Eigen::VectorXd x0 = x, v0 = v;
            const double E0 = euler.calcTotalEnergy(x0, v0, beam.tipLoad);
            const Eigen::MatrixXd KD = denseStiffness(beam, x0, positive);
            euler.step(x, v, beam.tipLoad, h);
            const Eigen::VectorXd u = x - x0, dv = v - v0;
            Eigen::VectorXd f1 = Eigen::VectorXd::Zero(x.size());
            beam.model.calcInternalForce(x, f1);
            const double measured = -(euler.calcTotalEnergy(x, v, beam.tipLoad) - E0 + 0.5 * dv.dot(euler.applyMass(dv)) -
                                      (beam.model.calcStrainEnergy(x) - beam.model.calcStrainEnergy(x0) + f1.dot(u)));
            const double expected = beta / h * u.dot(KD * u);
            worst = std::max(worst, std::abs(measured - expected));
            largestShare = std::max(largestShare, std::abs(expected));
            if (positive && k % 20 == 0) {
                const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (KD + KD.transpose()));
                smallestRelativeEigenvalue = std::min(smallestRelativeEigenvalue, eigen.eigenvalues()[0] / eigen.eigenvalues().cwiseAbs().maxCoeff());
            }
            if (positive) EXPECT_GE(expected, 0) << "step " << k;
        }
        std::printf("  damping on %s: its share of the energy per step up to %.4e nJ, measured from the balance within %.2e\n",
                    positive ? "K+ (positive)" : "K (tangent)", largestShare, worst);
        EXPECT_GT(largestShare, 0.0);
        EXPECT_LT(worst, 1e-6 * largestShare);
        if (positive) EXPECT_GT(smallestRelativeEigenvalue, -1e-12);  // K+ positive semi-definite (relative)
    }
}

// Reference: a second computation. One linearized step with positiveDamping is the dense solve of
//   [(1/h^2 + alpha/h) M + K(x0) + (beta/h) K+(x0)] dx = f_ext + f_int(x0) + M v0 / h
// on the free DOFs, with the factor held (stepWithHeldFactor after factorAt) and without.
TEST(DynamicsValidation, PositiveDampingLinearizedStepIsTheDenseSolve) {
    const double h = 0.005, alpha = 0.5, beta = 0.02;
    BoxBeam beam(true, 20.0);
    fem::ImplicitEulerSettings settings;
    settings.rayleighMass = alpha;
    settings.rayleighStiffness = beta;
    settings.positiveDamping = true;
    // A bent state with a velocity: 30 steps of the same scheme.
    fem::ImplicitEuler euler(beam.model, settings);
    Eigen::VectorXd x = beam.rest, v = Eigen::VectorXd::Zero(x.size());
    for (int k = 0; k < 30; ++k) euler.step(x, v, beam.tipLoad, h);
    const int n = static_cast<int>(x.size());
    Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
    beam.model.calcInternalForce(x, f);
    const Eigen::VectorXd M = beam.model.lumpedMass;
    Eigen::MatrixXd A = denseStiffness(beam, x, false) + beta / h * denseStiffness(beam, x, true);
    A.diagonal() += (1 / (h * h) + alpha / h) * M;
    Eigen::VectorXd R = beam.tipLoad + f + M.cwiseProduct(v) / h;
    std::vector<int> freeDofs;
    for (int i = 0; i < n; ++i)
        if (std::find(beam.model.fixedDofs.begin(), beam.model.fixedDofs.end(), i) == beam.model.fixedDofs.end()) freeDofs.push_back(i);
    const int m = static_cast<int>(freeDofs.size());
    Eigen::MatrixXd Af(m, m);
    Eigen::VectorXd Rf(m);
    for (int a = 0; a < m; ++a) {
        Rf[a] = R[freeDofs[a]];
        for (int b = 0; b < m; ++b) Af(a, b) = A(freeDofs[a], freeDofs[b]);
    }
    const Eigen::VectorXd dxf = Af.ldlt().solve(Rf);
    Eigen::VectorXd expected = x;
    for (int a = 0; a < m; ++a) expected[freeDofs[a]] += dxf[a];

    Eigen::VectorXd xStep = x, vStep = v, xHeld = x, vHeld = v;
    euler.step(xStep, vStep, beam.tipLoad, h);
    fem::ImplicitEuler held(beam.model, settings);
    held.factorAt(xHeld, h);
    held.stepWithHeldFactor(xHeld, vHeld, beam.tipLoad, h);
    const double scale = dxf.cwiseAbs().maxCoeff();
    std::printf("  linearized step with the positive damping: |dx| %.4e mm, against the dense solve %.2e (step), %.2e (held factor)\n", scale,
                (xStep - expected).cwiseAbs().maxCoeff(), (xHeld - expected).cwiseAbs().maxCoeff());
    EXPECT_GT(scale, 1e-3);
    EXPECT_LT((xStep - expected).cwiseAbs().maxCoeff(), 1e-9 * scale);
    EXPECT_LT((xHeld - expected).cwiseAbs().maxCoeff(), 1e-9 * scale);
}
