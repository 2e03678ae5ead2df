#pragma once
// Sparse Cholesky solver of the numerics layer ("SparseLDLSolver" in scenes): A = L L^T with
// CHOLMOD, supernodal (BLAS-3 on dense supernodes, OpenBLAS on Debian) unless the factor is very
// sparse (flops / nnz(L) < 40: simplicial); ordering chosen by CHOLMOD (AMD, and METIS when AMD's
// fill is poor). CHOLMOD's OpenMP regions run on the calling thread (CholmodOpenMP.h), and it is
// handed P A P^T already permuted, so that a factorization copies A's values and nothing else.
//
// A is the symmetric positive definite matrix held by a SparseAssembler (upper triangle, CSC).
//   factorize(A): symbolic analysis (ordering + supernodes) when A's pattern differs from the
//                 last analyzed one, then the numeric factorization. Refactorizing with new values
//                 in the same pattern reuses the analysis.
//   solve(B, X):  X = A^-1 B for an n x m block of right-hand sides in one call (one pass over the
//                 factor for all m columns). Rows of B at fixed DOFs are read as 0, so X = 0 on
//                 every fixed DOF (see the fixed-DOF convention in SparseAssembler.h).
//
// Errors:
//   NotPositiveDefiniteError (std::runtime_error) from factorize() when a pivot is <= 0: the
//     message and getDof() name the failing column of A in the original DOF numbering (3*node +
//     component). The solver is then not factored.
//   std::logic_error from solve() before a successful factorize(); std::invalid_argument on a
//     size mismatch; std::runtime_error on any other CHOLMOD failure (out of memory, ...).
//
// Threads: each instance owns its cholmod_common, factor and solve workspaces (no global state),
// so different instances can be used concurrently from different threads; one instance must not
// be used by two threads at once. The BLAS thread count is process-wide: see setBlasThreads().
//
// cholmod.h is not included here: users of this header never see CHOLMOD.
#include "fem/SparseAssembler.h"

#include <Eigen/Core>
#include <memory>
#include <stdexcept>
#include <string>

namespace soro::fem {

class NotPositiveDefiniteError : public std::runtime_error {
public:
    NotPositiveDefiniteError(int dof, int factorColumn, const std::string& what)
        : std::runtime_error(what), dof_(dof), factorColumn_(factorColumn) {}
    // Failing column of A, original numbering (3*node + component).
    int getDof() const { return dof_; }
    // The same column in the permuted (factor) order, as CHOLMOD reports it (L->minor).
    int getFactorColumn() const { return factorColumn_; }

private:
    int dof_;
    int factorColumn_;
};

class CholmodSolver {
public:
    CholmodSolver();
    ~CholmodSolver();
    CholmodSolver(CholmodSolver&&) noexcept;
    CholmodSolver& operator=(CholmodSolver&&) noexcept;
    CholmodSolver(const CholmodSolver&) = delete;
    CholmodSolver& operator=(const CholmodSolver&) = delete;

    // Analyze A's pattern if it is new to this solver, then factor A = L L^T. Throws
    // NotPositiveDefiniteError or std::runtime_error (see above).
    void factorize(const SparseAssembler& A);
    // X = A^-1 B, B and X of size n x m (m >= 1; X may alias B). Throws std::logic_error if not
    // factored, std::invalid_argument on sizes.
    void solve(const Eigen::Ref<const Eigen::MatrixXd>& B, Eigen::Ref<Eigen::MatrixXd> X);
    Eigen::MatrixXd solve(const Eigen::Ref<const Eigen::MatrixXd>& B);

    bool isFactored() const;
    int size() const;  // n of the analyzed pattern, 0 before
    // Statistics of the current analysis/factor, for benchmarks and tests.
    int getAnalysisCount() const;  // symbolic analyses done by this instance
    double getFactorNonZeros() const;  // nnz(L)
    double getFactorFlops() const;  // flop count of the last numeric factorization
    // "supernodal" or "simplicial" (after the first factorize), "none" before.
    std::string getFactorKind() const;
    std::string getOrderingName() const;  // "AMD", "METIS", "natural", ...

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Sets the number of threads OpenBLAS uses (process-wide; CHOLMOD's supernodal factorization
// calls BLAS/LAPACK). One thread is fastest for small meshes (design.md: 3x at 1k nodes). Returns
// false and does nothing if the BLAS in use is not OpenBLAS (openblas_set_num_threads is looked up
// at run time). It cannot reach OpenMP: set OMP_THREAD_LIMIT=1 in the environment before start.
bool setBlasThreads(int threads);

}  // namespace soro::fem
