#include "fem/CholmodSolver.h"

#include <cholmod.h>
#include <dlfcn.h>
#include <malloc.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <mutex>

namespace soro::fem {

namespace {

const char* statusName(int status) {
    switch (status) {
        case CHOLMOD_NOT_INSTALLED: return "method not installed";
        case CHOLMOD_OUT_OF_MEMORY: return "out of memory";
        case CHOLMOD_TOO_LARGE: return "integer overflow (matrix too large)";
        case CHOLMOD_INVALID: return "invalid input";
        case CHOLMOD_GPU_PROBLEM: return "GPU problem";
        case CHOLMOD_NOT_POSDEF: return "matrix not positive definite";
        case CHOLMOD_DSMALL: return "tiny pivot";
        default: return "unknown status";
    }
}

// A non-owning cholmod_sparse over the assembler's upper CSC arrays. CHOLMOD's API takes
// non-const pointers but analyze/factorize only read A.
cholmod_sparse wrapUpper(const SparseUpperView& A) {
    cholmod_sparse S{};
    S.nrow = S.ncol = static_cast<size_t>(A.rows());
    S.nzmax = static_cast<size_t>(A.nonZeros());
    S.p = const_cast<int*>(A.outerIndexPtr());
    S.i = const_cast<int*>(A.innerIndexPtr());
    S.x = const_cast<double*>(A.valuePtr());
    S.stype = 1;  // upper triangle stored
    S.itype = CHOLMOD_INT;
    S.xtype = CHOLMOD_REAL;
    S.dtype = CHOLMOD_DOUBLE;
    S.sorted = 1;
    S.packed = 1;
    return S;
}

}  // namespace

// glibc returns large freed blocks to the system (mmap above 128 KiB-32 MiB, heap trimming), so
// the workspaces that CHOLMOD and the step allocate and free at every sample come back as fresh
// zero-filled pages: measured, the Diamond observer sample took 19 ms instead of 9.5 ms. Raise
// both thresholds once per process, unless the environment sets them (MALLOC_MMAP_THRESHOLD_,
// MALLOC_TRIM_THRESHOLD_); freed memory is then kept for reuse.
static void keepFreedMemory() {
    static std::once_flag once;
    std::call_once(once, [] {
        if (!std::getenv("MALLOC_MMAP_THRESHOLD_")) mallopt(M_MMAP_THRESHOLD, 256 << 20);
        if (!std::getenv("MALLOC_TRIM_THRESHOLD_")) mallopt(M_TRIM_THRESHOLD, 1 << 30);
    });
}

struct CholmodSolver::Impl {
    cholmod_common common;
    cholmod_factor* L = nullptr;
    // Solve workspaces, one set per column count in use (CHOLMOD reallocates them when the
    // column count changes, and callers alternate, e.g. 1 column for a step, m for compliance).
    struct Workspace {
        cholmod_dense* B = nullptr;
        cholmod_dense* X = nullptr;
        cholmod_dense* Y = nullptr;
        cholmod_dense* E = nullptr;
    };
    std::map<int, Workspace> workspaces;
    std::shared_ptr<const void> pattern;  // pattern analyzed into L
    std::vector<int> fixedDofs;
    int n = 0;
    int analyses = 0;
    bool factored = false;

    Impl() {
        keepFreedMemory();
        cholmod_start(&common);
        common.print = 0;  // failures are reported by exceptions, not printed
        // Supernodal when the factor is dense enough for BLAS-3 to pay (flops / nnz(L) >= 100),
        // simplicial otherwise: on thin meshes such as the Diamond (60 flops per entry) the
        // supernodes are narrow and the simplicial code is faster (factor 5.7 against 7.8 ms,
        // solve 0.15 against 0.24 ms); on the boxes (280+) the supernodal one is 4-11x faster
        // (docs/solvers.md). CHOLMOD's default switch, 40, picks supernodal for both.
        common.supernodal = CHOLMOD_AUTO;
        common.supernodal_switch = 100;
        common.final_ll = 1;
    }
    ~Impl() {
        freeWorkspace();
        cholmod_free_factor(&L, &common);
        cholmod_finish(&common);
    }
    void freeWorkspace() {
        for (auto& [columns, w] : workspaces)
            for (cholmod_dense** d : {&w.B, &w.X, &w.Y, &w.E}) cholmod_free_dense(d, &common);
        workspaces.clear();
    }
    void check(const char* what) const {
        if (common.status < CHOLMOD_OK)
            throw std::runtime_error(std::string("CholmodSolver: ") + what + " failed: " + statusName(common.status));
    }
};

CholmodSolver::CholmodSolver() : impl_(std::make_unique<Impl>()) {}
CholmodSolver::~CholmodSolver() = default;
CholmodSolver::CholmodSolver(CholmodSolver&&) noexcept = default;
CholmodSolver& CholmodSolver::operator=(CholmodSolver&&) noexcept = default;

void CholmodSolver::factorize(const SparseAssembler& A) {
    Impl& s = *impl_;
    const SparseUpperView view = A.getUpperView();
    cholmod_sparse As = wrapUpper(view);
    s.factored = false;

    // Symbolic analysis only for a pattern this solver has not analyzed.
    if (s.pattern != A.getPatternHandle()) {
        cholmod_free_factor(&s.L, &s.common);
        s.freeWorkspace();
        s.pattern.reset();
        s.L = cholmod_analyze(&As, &s.common);
        if (!s.L) s.check("cholmod_analyze");
        s.check("cholmod_analyze");
        s.pattern = A.getPatternHandle();
        s.fixedDofs = A.getFixedDofs();
        s.n = A.size();
        ++s.analyses;
    }

    // Numeric factorization; a failing pivot leaves L->minor < n.
    cholmod_factorize(&As, s.L, &s.common);
    if (s.common.status == CHOLMOD_NOT_POSDEF || s.L->minor < s.L->n) {
        const int column = static_cast<int>(s.L->minor);
        const int dof = column < s.n ? static_cast<const int*>(s.L->Perm)[column] : column;
        throw NotPositiveDefiniteError(
            dof, column,
            "CholmodSolver: matrix not positive definite: pivot of column " + std::to_string(dof) + " (node " +
                std::to_string(dof / 3) + ", component " + "xyz"[dof % 3] + ") is not positive (factor column " +
                std::to_string(column) + " of " + std::to_string(s.n) + ")");
    }
    s.check("cholmod_factorize");
    s.factored = true;
}

void CholmodSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& B, Eigen::Ref<Eigen::MatrixXd> X) {
    Impl& s = *impl_;
    if (!s.factored) throw std::logic_error("CholmodSolver::solve: no valid factorization (call factorize first)");
    if (B.rows() != s.n || X.rows() != s.n || X.cols() != B.cols())
        throw std::invalid_argument("CholmodSolver::solve: right-hand side " + std::to_string(B.rows()) + "x" +
                                    std::to_string(B.cols()) + " / solution " + std::to_string(X.rows()) + "x" +
                                    std::to_string(X.cols()) + " for a matrix of size " + std::to_string(s.n));
    const int m = static_cast<int>(B.cols());
    if (m == 0) return;

    // Copy B into CHOLMOD's dense workspace, with zeros on the fixed DOFs (so that X = 0 there).
    Impl::Workspace& w = s.workspaces[m];
    if (!w.B) {
        w.B = cholmod_allocate_dense(s.n, m, s.n, CHOLMOD_REAL, &s.common);
        if (!w.B) s.check("cholmod_allocate_dense");
    }
    Eigen::Map<Eigen::MatrixXd> Bc(static_cast<double*>(w.B->x), s.n, m);
    Bc = B;
    for (int d : s.fixedDofs) Bc.row(d).setZero();

    // One pass over the factor for all m columns.
    if (!cholmod_solve2(CHOLMOD_A, s.L, w.B, nullptr, &w.X, nullptr, &w.Y, &w.E, &s.common)) s.check("cholmod_solve2");
    s.check("cholmod_solve2");
    X = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>(static_cast<const double*>(w.X->x), s.n, m,
                                                                  Eigen::OuterStride<>(static_cast<int>(w.X->d)));
}

Eigen::MatrixXd CholmodSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& B) {
    Eigen::MatrixXd X(B.rows(), B.cols());
    solve(B, X);
    return X;
}

bool CholmodSolver::isFactored() const { return impl_->factored; }
int CholmodSolver::size() const { return impl_->n; }
int CholmodSolver::getAnalysisCount() const { return impl_->analyses; }
double CholmodSolver::getFactorNonZeros() const { return impl_->common.lnz; }
double CholmodSolver::getFactorFlops() const { return impl_->common.fl; }

std::string CholmodSolver::getFactorKind() const {
    if (!impl_->L) return "none";
    return impl_->L->is_super ? "supernodal" : "simplicial";
}

std::string CholmodSolver::getOrderingName() const {
    if (!impl_->L) return "none";
    switch (impl_->L->ordering) {
        case CHOLMOD_NATURAL: return "natural";
        case CHOLMOD_GIVEN: return "given";
        case CHOLMOD_AMD: return "AMD";
        case CHOLMOD_METIS: return "METIS";
        case CHOLMOD_NESDIS: return "NESDIS";
        case CHOLMOD_COLAMD: return "COLAMD";
        case CHOLMOD_POSTORDERED: return "postordered";
        default: return "unknown";
    }
}

bool setBlasThreads(int threads) {
    // Looked up at run time: present only when the BLAS loaded with CHOLMOD is OpenBLAS.
    using SetThreads = void (*)(int);
    void* symbol = dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
    if (!symbol) return false;
    reinterpret_cast<SetThreads>(symbol)(std::max(1, threads));
    return true;
}

}  // namespace soro::fem
