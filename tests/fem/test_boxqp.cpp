// solveBoxQP against a brute-force enumeration of all 3^m active sets (random SPD problems with
// finite, infinite and fixed bounds), closed-form cases (unbounded, everything at a bound, fixed
// components), warm starts, and the singular-W error.
#include "fem/BoxQP.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <limits>
#include <optional>
#include <random>
#include <string>

namespace soro::fem::test {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Problem {
    Eigen::MatrixXd W;
    Eigen::VectorXd b, lo, hi;
};

// W = A A^T + 0.05 m I (condition up to ~1e3), b ~ U(-2, 2), bounds drawn from
// [0, inf), (-inf, inf), [-0.5, 0.7], (-inf, 0.3], and (with allowFixed) lo = hi.
Problem randomProblem(int m, bool allowFixed, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    std::uniform_int_distribution<int> kind(0, allowFixed ? 4 : 3);
    Problem p;
    Eigen::MatrixXd A(m, m);
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) A(i, j) = u(rng);
    p.W = A * A.transpose() + 0.05 * m * Eigen::MatrixXd::Identity(m, m);
    p.b.resize(m);
    p.lo.resize(m);
    p.hi.resize(m);
    for (int i = 0; i < m; ++i) {
        p.b[i] = 2 * u(rng);
        switch (kind(rng)) {
            case 0: p.lo[i] = 0, p.hi[i] = kInf; break;
            case 1: p.lo[i] = -kInf, p.hi[i] = kInf; break;
            case 2: p.lo[i] = -0.5, p.hi[i] = 0.7; break;
            case 3: p.lo[i] = -kInf, p.hi[i] = 0.3; break;
            default: p.lo[i] = p.hi[i] = 0.4 * u(rng); break;
        }
    }
    return p;
}

// Every assignment of each component to lower / upper / free (fixed ones stay fixed): solve the
// free components with the others on their bound, keep the assignment satisfying all the KKT
// conditions (to 1e-9 relative). Returns the solution and how many assignments satisfied them.
std::pair<std::optional<Eigen::VectorXd>, int> bruteForce(const Problem& p) {
    const int m = static_cast<int>(p.b.size());
    std::optional<Eigen::VectorXd> solution;
    int found = 0;
    int total = 1;
    for (int i = 0; i < m; ++i) total *= 3;
    for (int code = 0; code < total; ++code) {
        std::vector<int> state(m), free;  // 0 lower, 1 upper, 2 free
        Eigen::VectorXd lambda = Eigen::VectorXd::Zero(m);
        bool possible = true;
        for (int i = 0, c = code; i < m; ++i, c /= 3) {
            state[i] = c % 3;
            if (p.lo[i] == p.hi[i] && state[i] != 0) possible = false;
            if (state[i] == 0) lambda[i] = p.lo[i];
            if (state[i] == 1) lambda[i] = p.hi[i];
            if (state[i] == 2) free.push_back(i);
            if (!std::isfinite(lambda[i])) possible = false;
        }
        if (!possible) continue;
        const int k = static_cast<int>(free.size());
        if (k > 0) {
            Eigen::MatrixXd Wff(k, k);
            Eigen::VectorXd rhs(k);
            for (int r = 0; r < k; ++r) {
                rhs[r] = p.b[free[r]];
                for (int j = 0; j < m; ++j)
                    if (state[j] != 2) rhs[r] -= p.W(free[r], j) * lambda[j];
                for (int c = 0; c < k; ++c) Wff(r, c) = p.W(free[r], free[c]);
            }
            const Eigen::VectorXd lf = Wff.ldlt().solve(rhs);
            for (int r = 0; r < k; ++r) lambda[free[r]] = lf[r];
        }
        const Eigen::VectorXd w = p.W * lambda - p.b;
        const double tol = 1e-9 * (1 + p.b.cwiseAbs().maxCoeff() + p.W.cwiseAbs().maxCoeff() * lambda.cwiseAbs().maxCoeff());
        bool kkt = true;
        for (int i = 0; i < m; ++i) {
            if (p.lo[i] == p.hi[i]) continue;
            if (state[i] == 0 && w[i] < -tol) kkt = false;
            if (state[i] == 1 && w[i] > tol) kkt = false;
            if (state[i] == 2 && (lambda[i] < p.lo[i] - tol || lambda[i] > p.hi[i] + tol)) kkt = false;
        }
        if (!kkt) continue;
        ++found;
        if (!solution) solution = lambda;
    }
    return {solution, found};
}

void expectSolves(const Problem& p, const BoxQPResult& r) {
    EXPECT_TRUE(r.converged);
    EXPECT_LE(r.kktResidual, 1e-12 * r.scale);
    const int m = static_cast<int>(p.b.size());
    for (int i = 0; i < m; ++i) {
        EXPECT_GE(r.lambda[i], p.lo[i]);
        EXPECT_LE(r.lambda[i], p.hi[i]);
        switch (r.bounds[i]) {
            case BoxQPBound::Lower: EXPECT_EQ(r.lambda[i], p.lo[i]); break;
            case BoxQPBound::Upper: EXPECT_EQ(r.lambda[i], p.hi[i]); break;
            case BoxQPBound::Fixed: EXPECT_EQ(p.lo[i], p.hi[i]); break;
            case BoxQPBound::Free: EXPECT_TRUE(p.lo[i] < r.lambda[i] && r.lambda[i] < p.hi[i]); break;
        }
    }
    EXPECT_LT((r.w - (p.W * r.lambda - p.b)).cwiseAbs().maxCoeff(), 1e-14 * (1 + r.scale));
}

TEST(BoxQP, MatchesBruteForceEnumeration) {
    std::mt19937 rng(21);
    int maxIterations = 0;
    for (int m = 1; m <= 6; ++m)
        for (int trial = 0; trial < 150; ++trial) {
            const Problem p = randomProblem(m, trial % 2 == 1, rng);
            const auto [reference, found] = bruteForce(p);
            ASSERT_TRUE(reference) << "m " << m << " trial " << trial;
            EXPECT_GE(found, 1);
            const BoxQPResult r = solveBoxQP(p.W, p.b, p.lo, p.hi);
            expectSolves(p, r);
            EXPECT_LT((r.lambda - *reference).cwiseAbs().maxCoeff(), 1e-9 * (1 + reference->cwiseAbs().maxCoeff()))
                << "m " << m << " trial " << trial;
            maxIterations = std::max(maxIterations, r.iterations);
        }
    RecordProperty("max_iterations", maxIterations);
    EXPECT_LE(maxIterations, 3 * 6 + 1);
}

TEST(BoxQP, UnboundedIsTheLinearSolve) {
    std::mt19937 rng(22);
    for (int m : {1, 3, 8, 20}) {
        Problem p = randomProblem(m, false, rng);
        p.lo.setConstant(-kInf);
        p.hi.setConstant(kInf);
        const BoxQPResult r = solveBoxQP(p.W, p.b, p.lo, p.hi);
        expectSolves(p, r);
        const Eigen::VectorXd exact = p.W.ldlt().solve(p.b);
        EXPECT_LT((r.lambda - exact).cwiseAbs().maxCoeff(), 1e-10 * exact.cwiseAbs().maxCoeff());
        for (auto s : r.bounds) EXPECT_EQ(s, BoxQPBound::Free);
    }
}

TEST(BoxQP, EverythingAtABound) {
    std::mt19937 rng(23);
    Problem p = randomProblem(5, false, rng);
    p.W = p.W.cwiseAbs();  // nonnegative couplings, strongly diagonal
    p.W.diagonal().array() += 10;
    // Slack cables: b < 0 pushes every tension below 0.
    p.b.setConstant(-1);
    p.lo.setZero();
    p.hi.setConstant(kInf);
    BoxQPResult r = solveBoxQP(p.W, p.b, p.lo, p.hi);
    expectSolves(p, r);
    EXPECT_EQ(r.lambda, Eigen::VectorXd::Zero(5));
    for (auto s : r.bounds) EXPECT_EQ(s, BoxQPBound::Lower);
    EXPECT_EQ(r.iterations, 1);
    // Saturated: b large, every tension at its upper bound (mixed with an infinite lower bound).
    p.b.setConstant(1e3);
    p.lo << 0, -kInf, 0, -kInf, 0;
    p.hi.setConstant(2);
    r = solveBoxQP(p.W, p.b, p.lo, p.hi);
    expectSolves(p, r);
    EXPECT_EQ(r.lambda, Eigen::VectorXd::Constant(5, 2));
    for (auto s : r.bounds) EXPECT_EQ(s, BoxQPBound::Upper);
}

TEST(BoxQP, FixedComponentsEnterTheOthersThroughW) {
    std::mt19937 rng(24);
    for (int trial = 0; trial < 20; ++trial) {
        Problem p = randomProblem(6, false, rng);
        p.lo.setConstant(-kInf);
        p.hi.setConstant(kInf);
        // Components 1 and 4 imposed: the others solve W_oo l_o = b_o - W_of l_f.
        p.lo[1] = p.hi[1] = 0.8;
        p.lo[4] = p.hi[4] = -0.3;
        const BoxQPResult r = solveBoxQP(p.W, p.b, p.lo, p.hi);
        expectSolves(p, r);
        EXPECT_EQ(r.bounds[1], BoxQPBound::Fixed);
        EXPECT_EQ(r.lambda[4], -0.3);
        const std::vector<int> o = {0, 2, 3, 5};
        Eigen::MatrixXd Woo(4, 4);
        Eigen::VectorXd rhs(4);
        for (int i = 0; i < 4; ++i) {
            rhs[i] = p.b[o[i]] - p.W(o[i], 1) * 0.8 - p.W(o[i], 4) * -0.3;
            for (int j = 0; j < 4; ++j) Woo(i, j) = p.W(o[i], o[j]);
        }
        const Eigen::VectorXd lo = Woo.ldlt().solve(rhs);
        for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.lambda[o[i]], lo[i], 1e-10 * (1 + lo.cwiseAbs().maxCoeff()));
    }
    // A fixed component's row need not be definite (here it is zero).
    Eigen::MatrixXd W = Eigen::MatrixXd::Identity(2, 2);
    W(1, 1) = 0;
    const BoxQPResult r = solveBoxQP(W, Eigen::Vector2d(3, 1), Eigen::Vector2d(0, 5), Eigen::Vector2d(kInf, 5));
    EXPECT_EQ(r.lambda, Eigen::Vector2d(3, 5));
    EXPECT_EQ(r.kktResidual, 0);
}

TEST(BoxQP, WarmStartGivesTheSameSolution) {
    std::mt19937 rng(25);
    std::uniform_real_distribution<double> u(-3, 3);
    for (int trial = 0; trial < 50; ++trial) {
        const Problem p = randomProblem(8, trial % 2 == 0, rng);
        const BoxQPResult cold = solveBoxQP(p.W, p.b, p.lo, p.hi);
        BoxQPOptions warm;
        warm.initialGuess = Eigen::VectorXd::NullaryExpr(8, [&] { return u(rng); });
        const BoxQPResult r = solveBoxQP(p.W, p.b, p.lo, p.hi, warm);
        expectSolves(p, r);
        EXPECT_LT((r.lambda - cold.lambda).cwiseAbs().maxCoeff(), 1e-10 * (1 + cold.lambda.cwiseAbs().maxCoeff()));
        // Starting from the solution takes one iteration.
        warm.initialGuess = cold.lambda;
        EXPECT_EQ(solveBoxQP(p.W, p.b, p.lo, p.hi, warm).iterations, 1);
    }
}

TEST(BoxQP, IllConditionedStillMeetsTheResidual) {
    // Two nearly parallel actuators (condition ~1e8).
    Eigen::Matrix3d W;
    W << 1, 1 - 1e-8, 0.2, 1 - 1e-8, 1, 0.2, 0.2, 0.2, 2;
    const Problem p{W, Eigen::Vector3d(1, 0.5, -1), Eigen::Vector3d(0, 0, 0), Eigen::Vector3d::Constant(kInf)};
    const BoxQPResult r = solveBoxQP(p.W, p.b, p.lo, p.hi);
    expectSolves(p, r);
}

TEST(BoxQP, SingularWNamesTheComponent) {
    // Actuators 1 and 2 identical: W = h h^T blocks, rank 2 of 3.
    Eigen::Matrix3d W;
    W << 2, 1, 1, 1, 1, 1, 1, 1, 1;
    const Eigen::Vector3d b(1, 1, 1), lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Constant(kInf);
    try {
        solveBoxQP(W, b, lo, hi);
        FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("W_aa is singular or not positive definite (linearly dependent actuators?)"),
                  std::string::npos)
            << what;
        EXPECT_NE(what.find("component 2"), std::string::npos) << what;
    }
    // Indefinite.
    Eigen::Matrix2d Wi;
    Wi << 1, 2, 2, 1;
    EXPECT_THROW(solveBoxQP(Wi, Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)),
                 std::invalid_argument);
    // Fixing the dependent actuator makes the rest definite.
    const BoxQPResult r = solveBoxQP(W, b, lo, Eigen::Vector3d(kInf, kInf, 0));
    EXPECT_TRUE(r.converged);
}

TEST(BoxQP, RejectsBadInput) {
    const Eigen::Matrix2d W = Eigen::Matrix2d::Identity();
    const Eigen::Vector2d b(1, 1), lo(0, 0), hi(1, 1);
    EXPECT_THROW(solveBoxQP(W, Eigen::Vector3d(1, 1, 1), lo, hi), std::invalid_argument);
    EXPECT_THROW(solveBoxQP(W, b, Eigen::Vector2d(0, 2), hi), std::invalid_argument);
    EXPECT_THROW(solveBoxQP(W, b, Eigen::Vector2d(kInf, 0), Eigen::Vector2d(kInf, 1)), std::invalid_argument);
    Eigen::Matrix2d A = W;
    A(0, 1) = 0.5;
    EXPECT_THROW(solveBoxQP(A, b, lo, hi), std::invalid_argument);
    const BoxQPResult empty = solveBoxQP(Eigen::MatrixXd(0, 0), Eigen::VectorXd(0), Eigen::VectorXd(0), Eigen::VectorXd(0));
    EXPECT_TRUE(empty.converged);
}

}  // namespace
}  // namespace soro::fem::test
