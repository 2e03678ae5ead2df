// CholmodSolver: residuals and agreement with Eigen::SimplicialLDLT (an independent second
// method), refactorization in a fixed pattern, fixed DOFs, the not-positive-definite error, and
// independence of several solvers in one process; CHOLMOD's OpenMP regions run inline, others
// do not (CholmodOpenMP.h).
#include "fem/CholmodOpenMP.h"
#include "fem/CholmodSolver.h"
#include "test_sparse_helpers.h"

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <thread>

namespace soro::fem {
namespace {

using test::assembleBlocks;
using test::fullMatrix;
using test::randomSpdBlocks;

// A box mesh clamped at x = 0 with random SPD element blocks.
struct SpdCase {
    TetMesh mesh;
    std::vector<int> fixed;
    SparseAssembler A;
    SpdCase(int nx, int ny, int nz, unsigned seed)
        : mesh(makeBoxMesh(Vec3(10.0 * nx, 10.0 * ny, 10.0 * nz), nx, ny, nz)),
          fixed(test::clampedDofsAtXZero(mesh)),
          A(static_cast<int>(mesh.points.size()), mesh.tetrahedra, fixed) {
        assembleBlocks(A, mesh.tetrahedra, randomSpdBlocks(mesh.tetrahedra.size(), seed));
    }
};

double relativeResidual(const SparseAssembler& A, const Eigen::MatrixXd& X, const Eigen::MatrixXd& B) {
    return (fullMatrix(A) * X - B).norm() / B.norm();
}

// Right-hand sides that are zero on the fixed DOFs (the solver zeroes them anyway).
Eigen::MatrixXd freeRhs(const SparseAssembler& A, int columns, unsigned seed) {
    Eigen::MatrixXd B(A.size(), columns);
    for (int j = 0; j < columns; ++j) B.col(j) = test::randomVector(A.size(), seed + j);
    for (int d : A.getFixedDofs()) B.row(d).setZero();
    return B;
}

TEST(CholmodSolver, SolvesOneAndFourRightHandSides) {
    SpdCase c(5, 3, 3, 11);
    CholmodSolver solver;
    solver.factorize(c.A);
    ASSERT_TRUE(solver.isFactored());
    EXPECT_EQ(solver.size(), c.A.size());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> reference(fullMatrix(c.A));
    ASSERT_EQ(reference.info(), Eigen::Success);
    for (int m : {1, 4}) {
        const Eigen::MatrixXd B = freeRhs(c.A, m, 100);
        const Eigen::MatrixXd X = solver.solve(B);
        EXPECT_LT(relativeResidual(c.A, X, B), 1e-12) << m << " right-hand sides";
        const Eigen::MatrixXd Xref = reference.solve(B);
        EXPECT_LT((X - Xref).norm() / Xref.norm(), 1e-10) << m << " right-hand sides";
    }
    // A vector works through the same call, in place.
    Eigen::VectorXd x = freeRhs(c.A, 1, 200).col(0);
    const Eigen::VectorXd b = x;
    solver.solve(x, x);
    EXPECT_LT(relativeResidual(c.A, x, b), 1e-12);
}

TEST(CholmodSolver, FixedDofsGetZero) {
    SpdCase c(4, 2, 2, 12);
    CholmodSolver solver;
    solver.factorize(c.A);
    const Eigen::VectorXd b = test::randomVector(c.A.size(), 300);  // nonzero on fixed DOFs too
    const Eigen::VectorXd x = solver.solve(b);
    for (int d : c.fixed) EXPECT_EQ(x[d], 0.0) << "DOF " << d;
    Eigen::VectorXd bFree = b;
    for (int d : c.fixed) bFree[d] = 0.0;
    EXPECT_LT(relativeResidual(c.A, x, bFree), 1e-12);
}

TEST(CholmodSolver, RefactorizationReusesAnalysis) {
    SpdCase c(4, 3, 2, 13);
    CholmodSolver solver;
    solver.factorize(c.A);
    const Eigen::MatrixXd B = freeRhs(c.A, 2, 400);
    const Eigen::MatrixXd X1 = solver.solve(B);
    // New values, same pattern: no new analysis, new answer.
    assembleBlocks(c.A, c.mesh.tetrahedra, randomSpdBlocks(c.mesh.tetrahedra.size(), 14));
    c.A.addIdentity(0.5);
    solver.factorize(c.A);
    EXPECT_EQ(solver.getAnalysisCount(), 1);
    const Eigen::MatrixXd X2 = solver.solve(B);
    EXPECT_LT(relativeResidual(c.A, X2, B), 1e-12);
    EXPECT_GT((X2 - X1).norm(), 1e-3 * X1.norm());
    // A copy shares the pattern: still no analysis. Another pattern: a new one.
    SparseAssembler copy = c.A;
    solver.factorize(copy);
    EXPECT_EQ(solver.getAnalysisCount(), 1);
    SpdCase other(3, 3, 3, 15);
    solver.factorize(other.A);
    EXPECT_EQ(solver.getAnalysisCount(), 2);
    const Eigen::MatrixXd B3 = freeRhs(other.A, 3, 500);
    EXPECT_LT(relativeResidual(other.A, solver.solve(B3), B3), 1e-12);
    EXPECT_GT(solver.getFactorNonZeros(), 0.0);
    EXPECT_NE(solver.getOrderingName(), "none");
}

TEST(CholmodSolver, NotPositiveDefiniteNamesTheColumn) {
    SpdCase c(4, 2, 2, 16);
    const int bad = c.A.size() - 5;  // a free DOF
    ASSERT_FALSE(c.A.isFixed(bad));
    Eigen::VectorXd d = Eigen::VectorXd::Zero(c.A.size());
    d[bad] = -1e6;
    c.A.addDiagonal(d);
    CholmodSolver solver;
    try {
        solver.factorize(c.A);
        FAIL() << "expected NotPositiveDefiniteError";
    } catch (const NotPositiveDefiniteError& e) {
        EXPECT_EQ(e.getDof(), bad);
        EXPECT_NE(std::string(e.what()).find("column " + std::to_string(bad)), std::string::npos) << e.what();
    }
    EXPECT_FALSE(solver.isFactored());
    EXPECT_THROW(solver.solve(Eigen::VectorXd::Ones(c.A.size())), std::logic_error);
    // The same solver recovers once the values are SPD again.
    c.A.addDiagonal(d, -1.0);
    solver.factorize(c.A);
    EXPECT_TRUE(solver.isFactored());
    EXPECT_EQ(solver.getAnalysisCount(), 1);
}

TEST(CholmodSolver, UsageErrorsThrow) {
    CholmodSolver solver;
    EXPECT_THROW(solver.solve(Eigen::VectorXd::Ones(3)), std::logic_error);
    SpdCase c(2, 2, 2, 17);
    solver.factorize(c.A);
    EXPECT_THROW(solver.solve(Eigen::VectorXd::Ones(c.A.size() + 1)), std::invalid_argument);
}

TEST(CholmodSolver, TwoSolversDoNotInterfere) {
    SpdCase c1(4, 3, 3, 18), c2(6, 2, 2, 19);
    CholmodSolver s1, s2;
    s1.factorize(c1.A);
    s2.factorize(c2.A);
    const Eigen::MatrixXd B1 = freeRhs(c1.A, 4, 600), B2 = freeRhs(c2.A, 1, 700);
    // Interleaved in one thread.
    const Eigen::MatrixXd X1 = s1.solve(B1);
    const Eigen::MatrixXd X2 = s2.solve(B2);
    EXPECT_LT(relativeResidual(c1.A, X1, B1), 1e-12);
    EXPECT_LT(relativeResidual(c2.A, X2, B2), 1e-12);
    // Concurrently: each thread refactors and solves with its own solver many times.
    setBlasThreads(1);
    auto run = [](CholmodSolver& s, const SparseAssembler& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& X,
                  double& worst) {
        worst = 0.0;
        for (int k = 0; k < 20; ++k) {
            s.factorize(A);
            worst = std::max(worst, (s.solve(B) - X).norm() / X.norm());
        }
    };
    double worst1 = 1.0, worst2 = 1.0;
    std::thread t1(run, std::ref(s1), std::cref(c1.A), std::cref(B1), std::cref(X1), std::ref(worst1));
    std::thread t2(run, std::ref(s2), std::cref(c2.A), std::cref(B2), std::cref(X2), std::ref(worst2));
    t1.join();
    t2.join();
    EXPECT_LT(worst1, 1e-14);
    EXPECT_LT(worst2, 1e-14);
}

// Both kinds of factor (CHOLMOD picks by flops per factor entry), each handed P A P^T in its own
// triangle: solutions against Eigen's SimplicialLDLT, and a failing pivot named in A's numbering.
TEST(CholmodSolver, SupernodalAndSimplicialFactorsAgreeWithEigen) {
    for (const auto& [size, kind] : {std::pair{2, "simplicial"}, std::pair{9, "supernodal"}}) {
        SpdCase c(size, size, size, 20 + size);
        CholmodSolver solver;
        solver.factorize(c.A);
        ASSERT_EQ(solver.getFactorKind(), kind) << size << "^3 cells";
        Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> reference(fullMatrix(c.A));
        ASSERT_EQ(reference.info(), Eigen::Success);
        const Eigen::MatrixXd B = freeRhs(c.A, 5, 800);
        const Eigen::MatrixXd X = solver.solve(B);
        EXPECT_LT(relativeResidual(c.A, X, B), 1e-12) << kind;
        EXPECT_LT((X - reference.solve(B)).norm() / X.norm(), 1e-10) << kind;
        for (int d : c.fixed) EXPECT_EQ(X.row(d).norm(), 0.0) << kind << ", DOF " << d;

        const int bad = c.A.size() - 2;  // a node at x = max
        ASSERT_FALSE(c.A.isFixed(bad));
        Eigen::VectorXd d = Eigen::VectorXd::Zero(c.A.size());
        d[bad] = -1e9;
        c.A.addDiagonal(d);
        try {
            solver.factorize(c.A);
            ADD_FAILURE() << kind << ": expected NotPositiveDefiniteError";
        } catch (const NotPositiveDefiniteError& e) {
            EXPECT_EQ(e.getDof(), bad) << kind << ": " << e.what();
        }
    }
}

extern "C" void GOMP_parallel(void (*fn)(void*), void* data, unsigned numThreads, unsigned flags);
extern "C" int omp_get_level();

// CHOLMOD's supernodal factorization opens parallel regions; they run inline (no libgomp team:
// counted here). A region opened by anyone else still runs in a libgomp team (nesting level 1).
TEST(CholmodOpenMP, CholmodRegionsRunInlineOthersInLibgomp) {
    ASSERT_TRUE(cholmodRegionsRunInline());
    SpdCase c(9, 9, 9, 30);
    CholmodSolver solver;
    const long before = getInlineParallelRegionCount();
    solver.factorize(c.A);
    ASSERT_EQ(solver.getFactorKind(), "supernodal");
    EXPECT_GT(getInlineParallelRegionCount(), before);

    int level = -1;
    const long beforeOwn = getInlineParallelRegionCount();
    GOMP_parallel([](void* data) { *static_cast<int*>(data) = omp_get_level(); }, &level, 1, 0);
    EXPECT_EQ(level, 1);
    EXPECT_EQ(getInlineParallelRegionCount(), beforeOwn);
}

TEST(CholmodSolver, SetBlasThreadsFindsOpenBlas) {
    if (!setBlasThreads(1)) GTEST_SKIP() << "BLAS is not OpenBLAS";
    SUCCEED();
}

}  // namespace
}  // namespace soro::fem
