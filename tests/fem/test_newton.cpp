// The globalized Newton of the static and implicit solvers (fem/Continuation.h, StaticNewton.h,
// ImplicitEuler.h): the continuation controller, re-solving an equilibrium, continuation against a
// single solve, the residual line search of a force field without a potential, the positive
// tangent of the implicit step, its Newton iterations and its classic linearized step.
#include "fem/BoxMesh.h"
#include "fem/CavityVolume.h"
#include "fem/Continuation.h"
#include "fem/CorotationalTetrahedronFEM.h"
#include "fem/HyperelasticTetrahedronFEM.h"
#include "fem/ImplicitEuler.h"
#include "fem/LinearTetrahedronFEM.h"
#include "fem/StaticNewton.h"
#include "fem/TetForceField.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

namespace soro::fem::test {
namespace {

// A cantilever 100 x 10 x 10 mm (10 x 2 x 2 cells), E = 150 kPa, nu = 0.45, clamped at x = 0,
// a tip load along -z spread over the tip nodes.
constexpr double kLength = 100, kSide = 10, kYoung = 150, kPoisson = 0.45;

struct Beam {
    TetMesh mesh = makeBoxMesh(Vec3(kLength, kSide, kSide), 10, 2, 2);
    Eigen::VectorXd rest;
    std::unique_ptr<ForceField> field;
    SoftBodyModel model;

    explicit Beam(std::unique_ptr<ForceField> (*make)(const Eigen::VectorXd&, const std::vector<Tet>&)) {
        const int n = static_cast<int>(mesh.points.size());
        rest.resize(3 * n);
        for (int i = 0; i < n; ++i) rest.segment<3>(3 * i) = mesh.points[i];
        field = make(rest, mesh.tetrahedra);
        model.nodeCount = n;
        model.tetrahedra = mesh.tetrahedra;
        model.forceFields = {field.get()};
        model.restPositions = rest;
        model.lumpedMass = Eigen::VectorXd::Constant(3 * n, 1e-6 * kLength * kSide * kSide / n);  // 1e-6 kg/mm^3
        for (int i = 0; i < n; ++i)
            if (mesh.points[i].x() < 1e-9)
                for (int a = 0; a < 3; ++a) model.fixedDofs.push_back(3 * i + a);
    }
    Eigen::VectorXd tipLoad(double force) const {
        Eigen::VectorXd f = Eigen::VectorXd::Zero(rest.size());
        int tip = 0;
        for (const Vec3& p : mesh.points) tip += p.x() > kLength - 1e-9;
        for (size_t i = 0; i < mesh.points.size(); ++i)
            if (mesh.points[i].x() > kLength - 1e-9) f[3 * i + 2] = -force / tip;
        return f;
    }
    double tipZ(const Eigen::VectorXd& x) const {
        double sum = 0;
        int tip = 0;
        for (size_t i = 0; i < mesh.points.size(); ++i)
            if (mesh.points[i].x() > kLength - 1e-9) sum += x[3 * i + 2] - rest[3 * i + 2], ++tip;
        return sum / tip;
    }
    // ||f_ext + f_int(x)|| on the free DOFs.
    double residual(const Eigen::VectorXd& x, const Eigen::VectorXd& load) const {
        Eigen::VectorXd r;
        model.calcInternalForce(x, r);
        r += load;
        model.zeroFixed(r);
        return r.norm();
    }
};

std::unique_ptr<ForceField> neoHookean(const Eigen::VectorXd& rest, const std::vector<Tet>& tets) {
    return std::make_unique<HyperelasticTetrahedronFEM>(rest, tets, HyperelasticTetrahedronFEM::Material::NeoHookean, kYoung, kPoisson);
}
std::unique_ptr<ForceField> polar(const Eigen::VectorXd& rest, const std::vector<Tet>& tets) {
    return std::make_unique<CorotationalTetrahedronFEM>(rest, tets, kYoung, kPoisson, CorotationalTetrahedronFEM::Method::Polar);
}
std::unique_ptr<ForceField> large(const Eigen::VectorXd& rest, const std::vector<Tet>& tets) {
    return std::make_unique<CorotationalTetrahedronFEM>(rest, tets, kYoung, kPoisson, CorotationalTetrahedronFEM::Method::Large);
}

// The tip load whose linear (Euler-Bernoulli) deflection is the beam's length: far in the large
// deflection range (the beam bends through about 50 degrees).
double largeLoad() { return 3.0 * kYoung * (kSide * std::pow(kSide, 3) / 12.0) / std::pow(kLength, 2); }

// ---------------------------------------------------------------------------------------------
// AdaptiveContinuation

TEST(AdaptiveContinuation, HalvesOnFailureDoublesOnSuccessNeverPastTheEnd) {
    AdaptiveContinuation c({4, 256, 1e-6});
    EXPECT_DOUBLE_EQ(c.getNextFraction(), 0.25);
    c.reject();  // [0, 0.125] next
    EXPECT_DOUBLE_EQ(c.getFraction(), 0.0);
    EXPECT_DOUBLE_EQ(c.getNextFraction(), 0.125);
    c.accept();  // t = 0.125, piece 0.25
    EXPECT_DOUBLE_EQ(c.getFraction(), 0.125);
    EXPECT_DOUBLE_EQ(c.getNextFraction(), 0.375);
    c.accept();  // t = 0.375, piece 0.5
    EXPECT_DOUBLE_EQ(c.getNextFraction(), 0.875);
    c.accept();  // t = 0.875, piece min(1, 0.125)
    EXPECT_DOUBLE_EQ(c.getPiece(), 0.125);
    EXPECT_DOUBLE_EQ(c.getNextFraction(), 1.0);
    c.accept();
    EXPECT_TRUE(c.isDone());
    EXPECT_FALSE(c.isExhausted());
    EXPECT_EQ(c.getPiecesTaken(), 4);
    EXPECT_EQ(c.getPiecesRejected(), 1);
    EXPECT_DOUBLE_EQ(c.getSmallestPieceTried(), 0.125);
}

TEST(AdaptiveContinuation, TenthsEndExactlyAtOne) {
    AdaptiveContinuation c({10, 256, 1e-6});
    for (int k = 0; k < 10 && !c.isDone(); ++k) {
        c.accept();
        c.reject();  // keep the piece at 1/10
        c.accept();
    }
    // Not a sum that is exactly 1 in binary, yet the last piece ends at t = 1.
    EXPECT_TRUE(c.isDone());
    EXPECT_EQ(c.getFraction(), 1.0);
}

TEST(AdaptiveContinuation, ExhaustedByTheBudgetOrTheSmallestPiece) {
    AdaptiveContinuation budget({1, 3, 1e-6});
    budget.reject();
    budget.reject();
    EXPECT_FALSE(budget.isExhausted());
    budget.reject();
    EXPECT_TRUE(budget.isExhausted());
    EXPECT_EQ(budget.getPiecesTried(), 3);
    EXPECT_NE(budget.describe().find("the load reached 0 % (t = 0) after 3 pieces (0 converged, 3 failed, the smallest 0.25 of the way)"),
              std::string::npos)
        << budget.describe();

    AdaptiveContinuation smallest({2, 256, 0.1});
    smallest.reject();  // 0.25
    smallest.reject();  // 0.125
    EXPECT_FALSE(smallest.isExhausted());
    smallest.reject();  // 0.0625 < 0.1
    EXPECT_TRUE(smallest.isExhausted());
    EXPECT_THROW(AdaptiveContinuation({0, 1, 0.1}), std::invalid_argument);
    EXPECT_THROW(AdaptiveContinuation({1, 1, 0.0}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// iterateNewton

// G(x) = 1 - x^3 (Phi = x^4/4 - x), undefined for x >= 1.5 (an "inverted element"): from x = 0.3
// the full Newton step lands at 3.9 and a half step at 2.1; the line search backs off to 1/4.
class CubicSystem : public NewtonSystem {
public:
    explicit CubicSystem(bool potential) : potential_(potential) {}
    void calcResidual(const Eigen::VectorXd& x, Eigen::VectorXd& G) override {
        if (x[0] >= 1.5) {
            ++undefined;
            throw InvertedElementError(0, -1.0);
        }
        G = Eigen::VectorXd::Constant(1, 1 - std::pow(x[0], 3));
    }
    bool hasPotential() const override { return potential_; }
    double calcPotential(const Eigen::VectorXd& x, double& magnitude) override {
        magnitude = std::abs(std::pow(x[0], 4) / 4) + std::abs(x[0]);
        if (x[0] >= 1.5) {
            ++undefined;
            return INFINITY;
        }
        return std::pow(x[0], 4) / 4 - x[0];
    }
    void factorTangent(const Eigen::VectorXd& x, int) override { J_ = 3 * x[0] * x[0]; }
    void solveTangent(const Eigen::VectorXd& G, Eigen::VectorXd& dx) override { dx = G / J_; }
    int undefined = 0;

private:
    bool potential_;
    double J_ = 0;
};

TEST(NewtonIteration, UndefinedTrialsAreBackedOff) {
    for (bool potential : {true, false}) {
        SCOPED_TRACE(potential ? "potential" : "simplified correction");
        CubicSystem system(potential);
        NewtonIterationSettings settings;
        settings.tolerance = 1e-12;
        Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 0.3);
        const NewtonIterationResult result = iterateNewton(system, x, settings);
        EXPECT_TRUE(result.converged()) << result.message;
        EXPECT_NEAR(x[0], 1.0, 1e-12);
        EXPECT_EQ(system.undefined, 2);  // 3.9 and 2.1, at the first iteration
        NewtonIterationSettings plain = settings;
        plain.lineSearch = false;
        CubicSystem full(potential);
        x[0] = 0.3;
        const NewtonIterationResult fails = iterateNewton(full, x, plain);
        EXPECT_EQ(fails.outcome, NewtonOutcome::Undefined);
        EXPECT_EQ(fails.message, "Newton iteration 1: " + std::string(InvertedElementError(0, -1.0).what()));
    }
}

// ---------------------------------------------------------------------------------------------
// StaticNewton

// An equilibrium re-solved with the same loads converges at iteration 0 and stays bit for bit the
// same: the load ramp starts from the load that holds the start state, not from zero (with
// loadSteps = 10 the ramp from zero failed at the third sample).
TEST(StaticNewton, ResolvingAnEquilibriumConvergesAtIterationZero) {
    Beam beam(neoHookean);
    NewtonSettings settings;
    settings.loadSteps = 10;
    StaticNewton newton(beam.model, settings);
    const Eigen::VectorXd load = beam.tipLoad(largeLoad());
    Eigen::VectorXd x = beam.rest;
    const NewtonReport first = newton.solve(x, load);
    EXPECT_GT(first.iterations, 0);
    EXPECT_EQ(first.loadFraction, 1.0);
    EXPECT_GT(-beam.tipZ(x), 0.1 * kLength);  // a large deflection (this coarse mesh locks: about 23 mm)
    const Eigen::VectorXd sample1 = x;
    for (int sample = 2; sample <= 100; ++sample) {
        const NewtonReport report = newton.solve(x, load);
        ASSERT_EQ(report.iterations, 0) << "sample " << sample;
        ASSERT_EQ(report.pieces, 0) << "sample " << sample;
    }
    EXPECT_EQ(x, sample1);
}

// A change of load from an equilibrium is ramped from the load of that equilibrium: half the load,
// then the whole one, gives the equilibrium of the whole load.
TEST(StaticNewton, RampStartsFromTheLoadOfTheStartState) {
    Beam beam(neoHookean);
    NewtonSettings settings;
    settings.loadSteps = 4;
    StaticNewton newton(beam.model, settings);
    const Eigen::VectorXd load = beam.tipLoad(0.5 * largeLoad());
    Eigen::VectorXd direct = beam.rest, twoSamples = beam.rest;
    newton.solve(direct, load);
    newton.solve(twoSamples, 0.5 * load);
    const NewtonReport second = newton.solve(twoSamples, load);
    EXPECT_GT(second.pieces, 0);
    EXPECT_LT((twoSamples - direct).lpNorm<Eigen::Infinity>(), 1e-7 * kLength);
}

// Reference: the same equilibrium reached by 100 equal load increments, each solved from the last.
// A single Newton solve (maxLoadPieces = 1) does not reach it in 12 iterations; the adaptive
// continuation, from one piece, does.
TEST(StaticNewton, ContinuationReachesALoadASingleSolveCannot) {
    Beam beam(neoHookean);
    const Eigen::VectorXd load = beam.tipLoad(2.0 * largeLoad());
    NewtonSettings single;
    single.maxIterations = 12;
    single.maxLoadPieces = 1;
    Eigen::VectorXd x = beam.rest;
    {
        StaticNewton newton(beam.model, single);
        try {
            newton.solve(x, load);
            ADD_FAILURE() << "a single Newton solve converged";
        } catch (const NewtonError& e) {
            EXPECT_NE(std::string(e.what()).find("Newton did not converge: the load reached 0 % (t = 0) after 1 pieces"), std::string::npos)
                << e.what();
            EXPECT_EQ(e.getReport().loadFraction, 0.0);
        }
        EXPECT_EQ(x, beam.rest);  // left unchanged
    }
    NewtonSettings continued = single;
    continued.maxLoadPieces = 256;
    StaticNewton newton(beam.model, continued);
    const NewtonReport report = newton.solve(x, load);
    EXPECT_GT(report.rejectedPieces, 0);
    EXPECT_GT(report.pieces, 1);
    std::printf("continuation: %d pieces converged, %d retried, %d Newton iterations, tip dz %.4f mm\n", report.pieces,
                report.rejectedPieces, report.iterations, beam.tipZ(x));

    NewtonSettings fine;
    StaticNewton reference(beam.model, fine);
    Eigen::VectorXd xRef = beam.rest;
    for (int k = 1; k <= 100; ++k) reference.solve(xRef, load * (k / 100.0));
    EXPECT_LT((x - xRef).lpNorm<Eigen::Infinity>(), 1e-7 * kLength);
    EXPECT_LT(beam.residual(x, load), 1e-8 * load.norm());
}

// A force field without a potential: the NeoHookean force plus a circulatory force
// f_c = c (S (x - X)) at every node, S the rotation by 90 degrees about x (curl != 0: no energy),
// left out of the tangent (as SOFA's "large" force is not the derivative of its tangent). The line
// search is the natural monotonicity test and the energy is never evaluated; a single solve
// converges where full Newton steps do not.
class CirculatoryField : public ForceField {
public:
    CirculatoryField(const ForceField& base, Eigen::VectorXd rest, double c) : base_(base), rest_(std::move(rest)), c_(c) {}
    bool hasPotential() const override { return false; }
    double calcEnergy(const Eigen::Ref<const Eigen::VectorXd>& x) const override {
        ++energyCalls;
        return base_.calcEnergy(x);
    }
    void addForce(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f) const override {
        base_.addForce(x, f);
        for (Eigen::Index i = 0; i < x.size() / 3; ++i) {
            const Vec3 u = x.segment<3>(3 * i) - rest_.segment<3>(3 * i);
            f[3 * i + 1] -= c_ * u.z();
            f[3 * i + 2] += c_ * u.y();
        }
    }
    void addStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const override { base_.addStiffness(x, K); }
    // The exact derivative: the base field's and the circulatory term's (not in the tangent).
    void addForceDerivative(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& v,
                            Eigen::Ref<Eigen::VectorXd> df) const override {
        base_.addForceDerivative(x, v, df);
        for (Eigen::Index i = 0; i < x.size() / 3; ++i) {
            df[3 * i + 1] -= c_ * v[3 * i + 2];
            df[3 * i + 2] += c_ * v[3 * i + 1];
        }
    }
    mutable int energyCalls = 0;

private:
    const ForceField& base_;
    Eigen::VectorXd rest_;
    double c_;
};

TEST(StaticNewton, ResidualLineSearchOnAForceFieldWithoutPotential) {
    Beam beam(neoHookean);
    CirculatoryField field(*beam.field, beam.rest, 1e-3);  // mN/mm per node (the beam's tip stiffness is ~0.4 mN/mm)
    beam.model.forceFields = {&field};
    ASSERT_FALSE(beam.model.hasPotential());
    const Eigen::VectorXd load = beam.tipLoad(largeLoad());
    NewtonSettings settings;
    settings.maxLoadPieces = 1;  // one solve: the line search alone globalizes it
    StaticNewton newton(beam.model, settings);
    Eigen::VectorXd x = beam.rest;
    const NewtonReport report = newton.solve(x, load);
    EXPECT_EQ(field.energyCalls, 0);
    EXPECT_LT(beam.residual(x, load), 1e-9 * load.norm());
    EXPECT_GT(report.iterations, 3);
    // Full Newton steps on the exact Jacobian (GMRES with the circulatory term's derivative)
    // reach the same equilibrium without a line search (9 iterations against 13: the line
    // search only shortens steps here).
    NewtonSettings plain = settings;
    plain.lineSearch = false;
    StaticNewton withoutLineSearch(beam.model, plain);
    Eigen::VectorXd y = beam.rest;
    withoutLineSearch.solve(y, load);
    EXPECT_LT((y - x).lpNorm<Eigen::Infinity>(), 1e-8);
}

// ---------------------------------------------------------------------------------------------
// ImplicitEuler

// A field whose exact tangent is negative definite (-K0) while its positive approximation is K0:
// with a long step the exact A = M/h^2 - K0 is indefinite and the step is the one of
// A+ = M/h^2 + (1 + beta/h) K0, computed here densely.
class SofteningField : public ForceField {
public:
    explicit SofteningField(const LinearTetrahedronFEM& linear) : linear_(linear) {}
    double calcEnergy(const Eigen::Ref<const Eigen::VectorXd>& x) const override { return linear_.calcEnergy(x); }
    void addForce(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f) const override { linear_.addForce(x, f); }
    void addStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const override {
        struct Negated : ElementMatrixSink {
            ElementMatrixSink& sink;
            explicit Negated(ElementMatrixSink& s) : sink(s) {}
            void addElementMatrix(const Tet& nodes, const Mat12& Ke) override { sink.addElementMatrix(nodes, -Ke); }
        } negated(K);
        linear_.addStiffness(x, negated);
    }
    void addPositiveStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const override { linear_.addStiffness(x, K); }

private:
    const LinearTetrahedronFEM& linear_;
};

// Dense K of a field at x (3n x 3n).
Eigen::MatrixXd denseStiffness(const SoftBodyModel& model, const Eigen::VectorXd& x, bool positive) {
    SparseAssembler K = model.makeAssembler();
    model.assembleStiffness(x, 1.0, K, positive);
    Eigen::MatrixXd dense = K.getUpperView().selfadjointView<Eigen::Upper>() * Eigen::MatrixXd::Identity(K.size(), K.size());
    return dense;
}

TEST(ImplicitEuler, IndefiniteExactTangentStepsWithThePositiveTangent) {
    Beam beam([](const Eigen::VectorXd& rest, const std::vector<Tet>& tets) -> std::unique_ptr<ForceField> {
        return std::make_unique<LinearTetrahedronFEM>(rest, tets, kYoung, kPoisson);
    });
    SofteningField softening(dynamic_cast<const LinearTetrahedronFEM&>(*beam.field));
    beam.model.forceFields = {&softening};
    ImplicitEulerSettings settings;
    settings.rayleighStiffness = 0.01;
    ImplicitEuler euler(beam.model, settings);
    const double h = 1.0;  // s: M/h^2 is far below K0
    const Eigen::VectorXd load = beam.tipLoad(1.0);
    Eigen::VectorXd x = beam.rest, v = Eigen::VectorXd::Zero(x.size());
    v[3 * 50 + 2] = 0.3;  // some momentum too (node 50 is in the middle of the beam)
    const Eigen::VectorXd x0 = x, v0 = v;
    euler.step(x, v, load, h);
    EXPECT_EQ(euler.getPositiveTangentFactorizations(), 1);

    // Reference: A+ dx = f_ext + f(x_n) + M v_n / h on the free DOFs.
    const Eigen::MatrixXd K = denseStiffness(beam.model, x0, true);
    Eigen::MatrixXd A = (1.0 + settings.rayleighStiffness / h) * K;
    A.diagonal() += beam.model.lumpedMass / (h * h);
    Eigen::VectorXd f;
    beam.model.calcInternalForce(x0, f);
    Eigen::VectorXd R = load + f + beam.model.lumpedMass.cwiseProduct(v0) / h;
    std::vector<int> free;
    for (int i = 0; i < A.rows(); ++i)
        if (std::find(beam.model.fixedDofs.begin(), beam.model.fixedDofs.end(), i) == beam.model.fixedDofs.end()) free.push_back(i);
    Eigen::MatrixXd Af(free.size(), free.size());
    Eigen::VectorXd Rf(free.size());
    for (size_t a = 0; a < free.size(); ++a) {
        Rf[a] = R[free[a]];
        for (size_t b = 0; b < free.size(); ++b) Af(a, b) = A(free[a], free[b]);
    }
    const Eigen::VectorXd dxf = Af.ldlt().solve(Rf);
    Eigen::VectorXd dx = Eigen::VectorXd::Zero(x.size());
    for (size_t a = 0; a < free.size(); ++a) dx[free[a]] = dxf[a];
    EXPECT_LT((x - x0 - dx).lpNorm<Eigen::Infinity>(), 1e-10 * dx.lpNorm<Eigen::Infinity>());
    EXPECT_LT((v - dx / h).lpNorm<Eigen::Infinity>(), 1e-10 * dx.lpNorm<Eigen::Infinity>() / h);

    // factorAt falls back the same way.
    euler.factorAt(x, h);
    EXPECT_EQ(euler.getPositiveTangentFactorizations(), 2);
}

// R(x) of a backward-Euler step with the damping stiffness of the start (ImplicitEuler.h), by hand.
Eigen::VectorXd stepResidual(const Beam& beam, const ImplicitEulerSettings& s, const Eigen::VectorXd& xn, const Eigen::VectorXd& vn,
                             const Eigen::VectorXd& x, const Eigen::VectorXd& load, double h) {
    const Eigen::VectorXd u = x - xn;
    Eigen::VectorXd f;
    beam.model.calcInternalForce(x, f);
    const Eigen::MatrixXd Kn = denseStiffness(beam.model, xn, false);
    Eigen::VectorXd R = load + f - (s.rayleighStiffness / h) * (Kn * u) -
                        beam.model.lumpedMass.cwiseProduct((1.0 / (h * h) + s.rayleighMass / h) * u - vn / h);
    beam.model.zeroFixed(R);
    return R;
}

// newtonIterations > 1 converges the step: ||R|| below the tolerance, with a potential (line search
// on the incremental potential) or without (the natural monotonicity test).
TEST(ImplicitEuler, NewtonIterationsConvergeTheStep) {
    struct Case {
        const char* label;
        std::unique_ptr<ForceField> (*make)(const Eigen::VectorXd&, const std::vector<Tet>&);
        double circulation;  // mN/mm: CirculatoryField on top, no potential
    } cases[] = {{"NeoHookean", neoHookean, 0}, {"large", large, 0}, {"NeoHookean + circulatory force", neoHookean, 1e-3}};
    for (const Case& c : cases) {
        Beam beam(c.make);
        CirculatoryField circulatory(*beam.field, beam.rest, c.circulation);
        if (c.circulation != 0) beam.model.forceFields = {&circulatory};
        SCOPED_TRACE(std::string(c.label) + (beam.model.hasPotential() ? " (potential)" : " (no potential)"));
        ImplicitEulerSettings settings;
        settings.rayleighMass = 0.5;
        settings.rayleighStiffness = 0.02;
        settings.newtonIterations = 30;
        settings.residualTolerance = 1e-10;
        ImplicitEuler euler(beam.model, settings);
        const Eigen::VectorXd load = beam.tipLoad(largeLoad());
        const double h = 0.05;
        Eigen::VectorXd x = beam.rest, v = Eigen::VectorXd::Zero(x.size());
        for (int k = 0; k < 4; ++k) {
            const Eigen::VectorXd xn = x, vn = v;
            euler.step(x, v, load, h);
            const double r = stepResidual(beam, settings, xn, vn, x, load, h).norm();
            EXPECT_LT(r, settings.residualTolerance * load.norm()) << "step " << k;
            EXPECT_LT((v - (x - xn) / h).lpNorm<Eigen::Infinity>(), 1e-9 * v.lpNorm<Eigen::Infinity>());
        }
        EXPECT_LT(beam.tipZ(x), -1.0);  // it moved down
    }
}

// newtonIterations = 1 is the classic linearized step, bit for bit:
//   A dx = f_ext + f_int(x_n) + M v_n / h,  A = (1/h^2 + alpha/h) M + (1 + beta/h) K(x_n).
TEST(ImplicitEuler, OneIterationIsTheLinearizedStepBitForBit) {
    Beam beam(polar);
    ImplicitEulerSettings settings;
    settings.rayleighMass = 0.1;
    settings.rayleighStiffness = 0.1;
    ImplicitEuler euler(beam.model, settings);
    SparseAssembler A = beam.model.makeAssembler();
    CholmodSolver solver;
    const Eigen::VectorXd load = beam.tipLoad(largeLoad());
    const double h = 0.01;
    Eigen::VectorXd x = beam.rest, v = Eigen::VectorXd::Zero(x.size()), xHand = x, vHand = v, f;
    for (int k = 0; k < 20; ++k) {
        euler.step(x, v, load, h);
        beam.model.assembleStiffnessAndForce(xHand, A, f);
        A.scale(1.0 + settings.rayleighStiffness / h);
        A.addDiagonal(beam.model.lumpedMass, 1.0 / (h * h) + settings.rayleighMass / h);
        solver.factorize(A);
        Eigen::VectorXd R = load + f + beam.model.lumpedMass.cwiseProduct(vHand / h);
        beam.model.zeroFixed(R);
        const Eigen::VectorXd dx = solver.solve(R);
        vHand = dx / h;
        beam.model.zeroFixed(vHand);
        xHand += dx;
        ASSERT_EQ(x, xHand) << "step " << k;
        ASSERT_EQ(v, vHand) << "step " << k;
    }
    EXPECT_EQ(euler.getPositiveTangentFactorizations(), 0);
    EXPECT_LT(beam.tipZ(x), -1.0);
}

// ---------------------------------------------------------------------------------------------
// A follower load in the implicit step: a pressure p on the beam's whole boundary surface S (as if
// the beam were a balloon's wall), f(x) = p dV_S/dx (fem/CavityVolume.h), K_f = -p d2V_S/dx2.

// A stiffer beam (kPa) for these: under pressures of a few kPa its A stays positive definite with
// K_f in it (on the 150 kPa beam, an inflating 1 kPa already makes it indefinite in bending).
constexpr double kStiffYoung = 3000;

// The pressure p on S as a follower load; withStiffness = false leaves K_f out of the tangent.
FollowerLoad pressureOn(const std::vector<Triangle>& surface, double p, bool withStiffness) {
    FollowerLoad load;
    load.addForce = [surface, p](const Eigen::VectorXd& x, Eigen::VectorXd& f) { f += p * calcCavityVolumeGradient(surface, x); };
    if (withStiffness)
        load.forEachStiffnessBlock = [surface, p](const Eigen::VectorXd& x, const std::function<void(int, int, const Mat3&)>& add) {
            forEachCavityVolumeHessianBlock(surface, x, [&](int a, int b, const Mat3& B) { add(a, b, -p * B); });
        };
    load.calcPotential = [surface, p](const Eigen::VectorXd& x) { return -p * calcCavityVolume(surface, x); };
    return load;
}

// The step's residual with the follower, by hand (no damping): R = f_int(x) + p dV/dx(x) - M (u/h - v_n)/h.
Eigen::VectorXd followerStepResidual(const Beam& beam, const std::vector<Triangle>& surface, double p, const Eigen::VectorXd& xn,
                                     const Eigen::VectorXd& vn, const Eigen::VectorXd& x, double h) {
    Eigen::VectorXd R;
    beam.model.calcInternalForce(x, R);
    R += p * calcCavityVolumeGradient(surface, x) - beam.model.lumpedMass.cwiseProduct((x - xn) / (h * h) - vn / h);
    beam.model.zeroFixed(R);
    return R;
}

// One implicit step of size h from rest under the pressure p on S (no other load), with
// `iterations` Newton iterations (1: the linearized step); A stays positive definite.
Eigen::VectorXd stepFromRestUnderPressure(const Beam& beam, const std::vector<Triangle>& surface, double p, bool withStiffness,
                                          int iterations, double h) {
    ImplicitEulerSettings settings;
    settings.newtonIterations = iterations;
    settings.residualTolerance = 1e-16;
    ImplicitEuler euler(beam.model, settings);
    euler.setFollowerLoad(pressureOn(surface, p, withStiffness));
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(beam.rest.size());
    Eigen::VectorXd x = beam.rest, v = zero;
    euler.step(x, v, zero, h);
    EXPECT_EQ(euler.getPositiveTangentFactorizations(), 0);
    return x;
}

// From rest under a sudden pressure, one step of a linear material (K constant, so the follower is
// the only nonlinearity). Against the converged backward-Euler step (Newton, its residual checked
// by hand), the linearized step with K_f in A errs by the pressure's second-order term, O(p dx^2) =
// O(p^3); without K_f by the first-order one, O(p dx) = O(p^2). Measured by the order over p -> p/4.
TEST(ImplicitEuler, FollowerPressureStiffnessMakesTheLinearizedStepSecondOrder) {
    Beam beam([](const Eigen::VectorXd& rest, const std::vector<Tet>& tets) -> std::unique_ptr<ForceField> {
        return std::make_unique<LinearTetrahedronFEM>(rest, tets, kStiffYoung, kPoisson);
    });
    const std::vector<Triangle> surface = calcTetBoundary(beam.mesh.tetrahedra, beam.rest);
    ASSERT_TRUE(checkClosedSurface(surface).closed);
    ASSERT_GT(calcCavityVolume(surface, beam.rest), 0.99 * kLength * kSide * kSide);  // outward
    const double h = 0.05;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(beam.rest.size());
    auto stepWith = [&](double p, bool withStiffness, int iterations) {
        return stepFromRestUnderPressure(beam, surface, p, withStiffness, iterations, h);
    };
    double errorWith[2], errorWithout[2];
    const double pressures[2] = {1.0, 0.25};  // kPa (E = 3000 kPa)
    for (int k = 0; k < 2; ++k) {
        const double p = pressures[k];
        const Eigen::VectorXd reference = stepWith(p, true, 30);
        const double motion = (reference - beam.rest).lpNorm<Eigen::Infinity>();
        EXPECT_LT(followerStepResidual(beam, surface, p, beam.rest, zero, reference, h).norm(), 1e-9 * p * kSide * kSide);
        errorWith[k] = (stepWith(p, true, 1) - reference).lpNorm<Eigen::Infinity>() / motion;
        errorWithout[k] = (stepWith(p, false, 1) - reference).lpNorm<Eigen::Infinity>() / motion;
        std::printf("p %g kPa: motion %.4g mm, relative error of the linearized step with K_f %.3g, without %.3g\n", p, motion,
                    errorWith[k], errorWithout[k]);
    }
    // Relative errors: with K_f O(p^2), without O(p).
    const double orderWith = std::log(errorWith[0] / errorWith[1]) / std::log(4.0);
    const double orderWithout = std::log(errorWithout[0] / errorWithout[1]) / std::log(4.0);
    EXPECT_NEAR(orderWith, 2.0, 0.15);
    EXPECT_NEAR(orderWithout, 1.0, 0.15);
    EXPECT_LT(errorWith[0], 0.1 * errorWithout[0]);
}

// Newton on the step under the follower pressure: quadratic with K_f in the tangent (the ratio of
// successive residuals falls like the residual), linear without it (the ratio stays).
TEST(ImplicitEuler, NewtonUnderAFollowerPressureConvergesQuadratically) {
    Beam beam([](const Eigen::VectorXd& rest, const std::vector<Tet>& tets) -> std::unique_ptr<ForceField> {
        return std::make_unique<HyperelasticTetrahedronFEM>(rest, tets, HyperelasticTetrahedronFEM::Material::NeoHookean, kStiffYoung, kPoisson);
    });
    const std::vector<Triangle> surface = calcTetBoundary(beam.mesh.tetrahedra, beam.rest);
    const double h = 0.05, p = 4.0;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(beam.rest.size());
    for (bool withStiffness : {true, false}) {
        SCOPED_TRACE(withStiffness ? "with K_f" : "without K_f");
        std::vector<double> residuals;
        for (int iterations = 1; iterations <= 3; ++iterations) {
            const Eigen::VectorXd x = stepFromRestUnderPressure(beam, surface, p, withStiffness, iterations, h);
            residuals.push_back(followerStepResidual(beam, surface, p, beam.rest, zero, x, h).norm());
        }
        const double rate1 = residuals[1] / residuals[0], rate2 = residuals[2] / residuals[1];
        std::printf("%s: residuals %.3g %.3g %.3g mN\n", withStiffness ? "with K_f" : "without K_f", residuals[0], residuals[1], residuals[2]);
        if (withStiffness) EXPECT_LT(rate2, 0.1 * rate1);
        else EXPECT_GT(rate2, 0.3 * rate1);
        EXPECT_LT(rate1, 1.0);
    }
}

}  // namespace
}  // namespace soro::fem::test
