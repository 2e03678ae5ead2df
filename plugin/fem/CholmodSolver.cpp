#include "fem/CholmodSolver.h"

#include "fem/CholmodOpenMP.h"

#include <cholmod.h>
#include <dlfcn.h>
#include <malloc.h>

#include <algorithm>
#include <array>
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

// A non-owning cholmod_sparse over CSC arrays of one triangle of a symmetric matrix (stype +1:
// upper, -1: lower). CHOLMOD's API takes non-const pointers but analyze/factorize only read A.
cholmod_sparse wrapTriangle(int n, int nonZeros, const int* columnStarts, const int* rows, const double* values, int stype) {
    cholmod_sparse S{};
    S.nrow = S.ncol = static_cast<size_t>(n);
    S.nzmax = static_cast<size_t>(nonZeros);
    S.p = const_cast<int*>(columnStarts);
    S.i = const_cast<int*>(rows);
    S.x = const_cast<double*>(values);
    S.stype = stype;
    S.itype = CHOLMOD_INT;
    S.xtype = CHOLMOD_REAL;
    S.dtype = CHOLMOD_DOUBLE;
    S.sorted = 1;
    S.packed = 1;
    return S;
}

cholmod_sparse wrapUpper(const SparseUpperView& A) {
    return wrapTriangle(static_cast<int>(A.rows()), static_cast<int>(A.nonZeros()), A.outerIndexPtr(), A.innerIndexPtr(),
                        A.valuePtr(), 1);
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

// A thin factor: under this many flops per entry of L (the Diamond 60, box meshes 270-670), whose
// supernodes are small; it gets more supernode merging (analyze) and a simplicial copy for
// repeated one-column solves (solve).
constexpr double kThinFlopsPerEntry = 100;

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
    // One-column solves on a supernodal factor with small supernodes go through one small BLAS
    // call per supernode: a simplicial copy of the same L solves them faster (Diamond mesh, 60
    // flops per entry of L: 0.17 against 0.27 ms), so such a factor that serves a second
    // one-column solve gets that copy (made once per factorization, about the cost of two solves;
    // factor reuse then pays it back at every later solve). With large supernodes (the boxes,
    // 270-670 flops per entry) the supernodal solve is the faster one (box5k: 7.4 against 10.8 ms
    // for the step's solve): below kThinFlopsPerEntry only.
    cholmod_factor* simplicialCopy = nullptr;
    Workspace simplicialWorkspace;
    int oneColumnSolves = 0;  // on the current factor
    std::shared_ptr<const void> pattern;  // pattern analyzed into L
    std::vector<int> fixedFactorRows;     // the fixed DOFs, in the factor's order

    // CHOLMOD factors P A P^T, handed to it already permuted and in the triangle its factorization
    // reads directly (lower for the supernodal code, upper for the simplicial one), with the
    // natural ordering. Handing it A's upper triangle with its ordering instead makes every
    // factorization build the permuted transpose first (cholmod_ptranspose): measured 0.7 ms of
    // the 2.4 ms factorization of the Diamond mesh.
    std::vector<int> perm;                // perm[k]: the DOF of A at factor row/column k
    std::vector<int> permutedStarts, permutedRows;
    std::vector<double> permutedValues;
    std::vector<int> slotOf;              // entry k of A's upper CSC is permutedValues[slotOf[k]]
    int permutedStype = 1;                // +1 upper, -1 lower
    std::string orderingName = "none";
    int n = 0;
    int analyses = 0;
    bool factored = false;

    Impl() {
        keepFreedMemory();
        // Finds libcholmod's code for CholmodOpenMP.cpp once, and links that file into every
        // program that uses this solver (also from the static soro_fem).
        (void)cholmodRegionsRunInline();
        cholmod_start(&common);
        common.print = 0;  // failures are reported by exceptions, not printed
        // Supernodal (BLAS-3 on the dense supernodes) unless the factor is very sparse (CHOLMOD's
        // own switch: flops / nnz(L) < 40). With CHOLMOD's OpenMP regions run inline
        // (CholmodOpenMP.h) the supernodal code is the faster one on the thin Diamond mesh too (60
        // flops per entry: 2.4 against 5.7 ms) and 4-11x faster on the boxes (docs/solvers.md).
        common.supernodal = CHOLMOD_AUTO;
        common.supernodal_switch = 40;
        common.final_ll = 1;
    }
    ~Impl() {
        freeWorkspace();
        cholmod_free_factor(&simplicialCopy, &common);
        cholmod_free_factor(&L, &common);
        cholmod_finish(&common);
    }
    void freeWorkspace() {
        for (auto& [columns, w] : workspaces)
            for (cholmod_dense** d : {&w.B, &w.X, &w.Y, &w.E}) cholmod_free_dense(d, &common);
        workspaces.clear();
        Workspace& w = simplicialWorkspace;
        for (cholmod_dense** d : {&w.B, &w.X, &w.Y, &w.E}) cholmod_free_dense(d, &common);
    }
    // Orders A's pattern, builds P A P^T's pattern and its symbolic factor L (see above).
    void analyze(const SparseAssembler& A);
    void check(const char* what) const {
        if (common.status < CHOLMOD_OK)
            throw std::runtime_error(std::string("CholmodSolver: ") + what + " failed: " + statusName(common.status));
    }
};

CholmodSolver::CholmodSolver() : impl_(std::make_unique<Impl>()) {}
CholmodSolver::~CholmodSolver() = default;
CholmodSolver::CholmodSolver(CholmodSolver&&) noexcept = default;
CholmodSolver& CholmodSolver::operator=(CholmodSolver&&) noexcept = default;

// The name of a CHOLMOD ordering.
static std::string orderingNameOf(int ordering) {
    switch (ordering) {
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

void CholmodSolver::Impl::analyze(const SparseAssembler& A) {
    cholmod_free_factor(&L, &common);
    freeWorkspace();
    pattern.reset();
    const SparseUpperView view = A.getUpperView();
    n = A.size();

    // 1. The fill-reducing ordering (CHOLMOD's choice, postordered) and the kind of factor.
    cholmod_sparse upper = wrapUpper(view);
    cholmod_factor* ordered = cholmod_analyze(&upper, &common);
    if (!ordered) check("cholmod_analyze");
    check("cholmod_analyze");
    perm.assign(static_cast<const int*>(ordered->Perm), static_cast<const int*>(ordered->Perm) + n);
    const bool supernodal = ordered->is_super;
    const bool thin = common.fl < kThinFlopsPerEntry * common.lnz;
    orderingName = orderingNameOf(ordered->ordering);
    cholmod_free_factor(&ordered, &common);

    // 2. P A P^T in the triangle the factorization reads: entry (i, j) of A goes to
    //    (pinv[i], pinv[j]), stored below the diagonal (supernodal) or above it (simplicial).
    std::vector<int> pinv(n);
    for (int k = 0; k < n; ++k) pinv[perm[k]] = k;
    permutedStype = supernodal ? -1 : 1;
    const int nonZeros = static_cast<int>(view.nonZeros());
    std::vector<std::array<int, 3>> entries;  // (column, row, k)
    entries.reserve(nonZeros);
    for (int j = 0; j < n; ++j)
        for (int k = view.outerIndexPtr()[j]; k < view.outerIndexPtr()[j + 1]; ++k) {
            const int a = pinv[view.innerIndexPtr()[k]], b = pinv[j];
            const int low = std::min(a, b), high = std::max(a, b);
            entries.push_back(supernodal ? std::array<int, 3>{low, high, k} : std::array<int, 3>{high, low, k});
        }
    std::sort(entries.begin(), entries.end());
    permutedStarts.assign(n + 1, 0);
    permutedRows.resize(nonZeros);
    permutedValues.assign(nonZeros, 0.0);
    slotOf.resize(nonZeros);
    for (int t = 0; t < nonZeros; ++t) {
        ++permutedStarts[entries[t][0] + 1];
        permutedRows[t] = entries[t][1];
        slotOf[entries[t][2]] = t;
    }
    for (int j = 0; j < n; ++j) permutedStarts[j + 1] += permutedStarts[j];
    fixedFactorRows.clear();
    for (int d : A.getFixedDofs()) fixedFactorRows.push_back(pinv[d]);

    // 3. Its symbolic factor in its own order (natural, no second postorder: the first one holds).
    const int savedMethods = common.nmethods, savedOrdering = common.method[0].ordering;
    const int savedPostorder = common.postorder, savedSupernodal = common.supernodal;
    common.nmethods = 1;
    common.method[0].ordering = CHOLMOD_NATURAL;
    common.postorder = 0;
    common.supernodal = supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
    const std::array<size_t, 3> savedNrelax{common.nrelax[0], common.nrelax[1], common.nrelax[2]};
    const std::array<double, 3> savedZrelax{common.zrelax[0], common.zrelax[1], common.zrelax[2]};
    if (thin) {
        // Thin meshes (the Diamond: 60 flops per entry of L) have many small supernodes, one BLAS
        // call each, whose fixed cost (OpenBLAS takes a process-wide lock for its buffer at every
        // call) outweighs their flops. Merging more of them (CHOLMOD's relaxed amalgamation, up
        // from its defaults 4/16/48 columns and 0.8/0.1/0.05 zeros) makes fewer, larger calls, so
        // two runs in two threads of one process no longer wait on that lock: 1.46-1.70x -> 1.79-1.83x
        // (bench/python_threads.py, the two settings interleaved). One run alone is within 4 % either
        // way (the factorization the same, a one-column solve 0.16 -> 0.22 ms, fem_bench diamond;
        // 1000 dynamic Diamond steps 4.03 -> 4.17 s, 200 quasi-static ones 3.55 -> 3.46 s).
        // On the boxes (270-670 flops per entry) it would add 5-11 % of zeros' work: defaults there.
        common.nrelax[0] = 16; common.nrelax[1] = 48; common.nrelax[2] = 128;
        common.zrelax[0] = 0.8; common.zrelax[1] = 0.3; common.zrelax[2] = 0.1;
    }
    cholmod_sparse permuted = wrapTriangle(n, nonZeros, permutedStarts.data(), permutedRows.data(), permutedValues.data(), permutedStype);
    L = cholmod_analyze(&permuted, &common);
    common.nmethods = savedMethods;
    common.method[0].ordering = savedOrdering;
    common.postorder = savedPostorder;
    common.supernodal = savedSupernodal;
    for (int i = 0; i < 3; ++i) {
        common.nrelax[i] = savedNrelax[i];
        common.zrelax[i] = savedZrelax[i];
    }
    if (!L) check("cholmod_analyze");
    check("cholmod_analyze");
    pattern = A.getPatternHandle();
    ++analyses;
}

void CholmodSolver::factorize(const SparseAssembler& A) {
    Impl& s = *impl_;
    s.factored = false;
    cholmod_free_factor(&s.simplicialCopy, &s.common);
    s.oneColumnSolves = 0;
    // Symbolic analysis only for a pattern this solver has not analyzed.
    if (s.pattern != A.getPatternHandle()) s.analyze(A);

    // A's values into P A P^T, then the numeric factorization; a failing pivot leaves L->minor < n.
    const double* values = A.getUpperView().valuePtr();
    for (size_t k = 0; k < s.slotOf.size(); ++k) s.permutedValues[s.slotOf[k]] = values[k];
    cholmod_sparse permuted = wrapTriangle(s.n, static_cast<int>(s.slotOf.size()), s.permutedStarts.data(),
                                           s.permutedRows.data(), s.permutedValues.data(), s.permutedStype);
    cholmod_factorize(&permuted, s.L, &s.common);
    if (s.common.status == CHOLMOD_NOT_POSDEF || s.L->minor < s.L->n) {
        const int column = static_cast<int>(s.L->minor);
        const int dof = column < s.n ? s.perm[column] : column;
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

    // The factor to solve with: L, or for repeated one-column solves its simplicial copy.
    cholmod_factor* L = s.L;
    Impl::Workspace* workspace = &s.workspaces[m];
    if (m == 1 && s.L->is_super && s.common.fl < kThinFlopsPerEntry * s.common.lnz && ++s.oneColumnSolves >= 2) {
        if (!s.simplicialCopy) {
            s.simplicialCopy = cholmod_copy_factor(s.L, &s.common);
            if (!s.simplicialCopy) s.check("cholmod_copy_factor");
            // numeric LL^T, simplicial, packed, monotonic
            if (!cholmod_change_factor(CHOLMOD_REAL, 1, 0, 1, 1, s.simplicialCopy, &s.common)) s.check("cholmod_change_factor");
        }
        L = s.simplicialCopy;
        workspace = &s.simplicialWorkspace;
    }
    // P B into CHOLMOD's dense workspace, with zeros on the fixed DOFs (so that X = 0 there).
    Impl::Workspace& w = *workspace;
    if (!w.B) {
        w.B = cholmod_allocate_dense(s.n, m, s.n, CHOLMOD_REAL, &s.common);
        if (!w.B) s.check("cholmod_allocate_dense");
    }
    Eigen::Map<Eigen::MatrixXd> Bc(static_cast<double*>(w.B->x), s.n, m);
    for (int j = 0; j < m; ++j)
        for (int k = 0; k < s.n; ++k) Bc(k, j) = B(s.perm[k], j);
    for (int k : s.fixedFactorRows) Bc.row(k).setZero();

    // One pass over the factor for all m columns, then X = P^T (P A P^T)^-1 P B.
    if (!cholmod_solve2(CHOLMOD_A, L, w.B, nullptr, &w.X, nullptr, &w.Y, &w.E, &s.common)) s.check("cholmod_solve2");
    s.check("cholmod_solve2");
    const Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>> Xc(static_cast<const double*>(w.X->x), s.n, m,
                                                                         Eigen::OuterStride<>(static_cast<int>(w.X->d)));
    for (int j = 0; j < m; ++j)
        for (int k = 0; k < s.n; ++k) X(s.perm[k], j) = Xc(k, j);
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

std::string CholmodSolver::getOrderingName() const { return impl_->orderingName; }

bool setBlasThreads(int threads) {
    // Looked up at run time: present only when the BLAS loaded with CHOLMOD is OpenBLAS.
    using SetThreads = void (*)(int);
    void* symbol = dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
    if (!symbol) return false;
    reinterpret_cast<SetThreads>(symbol)(std::max(1, threads));
    return true;
}

}  // namespace soro::fem
