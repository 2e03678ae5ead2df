// Benchmarks of the sparse assembly and the CHOLMOD solver on the static linear step
//   K dx = f_ext  (K the linear-elastic stiffness at rest, E = 150 kPa, nu = 0.45, clamped DOFs
//   projected out), on box meshes of about 1k, 5k and 20k nodes clamped at x = 0 and on the
// SoftRobots Diamond mesh when the file is available. See docs/solvers.md. The force-field
// benchmarks (corotational, NeoHookean) are in bench_force_fields.cpp, see docs/fem.md.
//
// Measured: assembly (values only, into the fixed pattern), numeric refactorization, one solve,
// a 4-column solve, and the whole step (assemble + factor + solve) with its breakdown and the
// ratio step / (factor + solve). Figures are reported as counters (ms per iteration).
#include "fem/BoxMesh.h"
#include "fem/CholmodSolver.h"
#include "fem/SparseAssembler.h"

#include <Eigen/SparseCholesky>
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>

#include "BenchMeshes.h"
#include "fem/LinearTetrahedronFEM.h"

namespace soro::fem {
namespace {

constexpr double kYoungModulus = 150.0;  // kPa
constexpr double kPoissonRatio = 0.45;

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

using StiffnessFunction = std::function<void(const Eigen::VectorXd& x, ElementMatrixSink& K)>;

// The project's small-strain force field.
StiffnessFunction makeStiffness(const TetMesh& mesh) {
    auto ff = std::make_shared<LinearTetrahedronFEM>(mesh.points, mesh.tetrahedra, kYoungModulus, kPoissonRatio);
    return [ff](const Eigen::VectorXd& x, ElementMatrixSink& K) { ff->addStiffness(x, K); };
}
const char* kStiffnessSource = "LinearTetrahedronFEM";

// One benchmark problem: mesh, fixed DOFs, assembler (pattern built once), analyzed solver and
// right-hand sides (a uniform load in -z, and loads along x, y, z and their sum).
struct Problem {
    int nodes;
    Eigen::VectorXd x;
    StiffnessFunction stiffness;
    SparseAssembler A;
    CholmodSolver solver;
    Eigen::VectorXd b, dx;
    Eigen::MatrixXd B4, X4;
    double setupMs = 0, analyzeMs = 0;  // mesh + force field + pattern; analysis + first factor

    Problem(const TetMesh& mesh, const std::vector<int>& fixed, double setupBeforeMs, Clock::time_point t0)
        : nodes(static_cast<int>(mesh.points.size())),
          x(3 * nodes),
          stiffness(makeStiffness(mesh)),
          A(nodes, mesh.tetrahedra, fixed) {
        setupMs = setupBeforeMs + msSince(t0);
        for (int i = 0; i < nodes; ++i) x.segment<3>(3 * i) = mesh.points[i];
        B4 = Eigen::MatrixXd::Zero(A.size(), 4);
        for (int i = 0; i < nodes; ++i)
            for (int c = 0; c < 3; ++c) B4(3 * i + c, c) = -1.0;  // 1 mN per node
        B4.col(3) = B4.leftCols<3>().rowwise().sum();
        for (int d : fixed) B4.row(d).setZero();  // no load on the clamped DOFs (dx = 0 there)
        b = B4.col(2);
        dx.resize(A.size());
        X4.resize(A.size(), 4);
        assemble();
        const auto t1 = Clock::now();
        solver.factorize(A);  // symbolic analysis + first numeric factorization
        analyzeMs = msSince(t1);
    }
    void assemble() {
        A.setZero();
        stiffness(x, A);
    }
    double residual() const {
        const Eigen::VectorXd r = A.getUpperView().selfadjointView<Eigen::Upper>() * dx - b;
        return r.norm() / b.norm();
    }
};

// Problems are built on first use (the 20k one takes seconds), once per benchmark run.
class LazyProblem {
public:
    explicit LazyProblem(std::function<std::unique_ptr<Problem>()> make) : make_(std::move(make)) {}
    Problem& get() {
        if (!problem_) problem_ = make_();
        return *problem_;
    }

private:
    std::function<std::unique_ptr<Problem>()> make_;
    std::unique_ptr<Problem> problem_;
};

std::unique_ptr<Problem> makeBoxProblem(int cells) {
    const auto t0 = Clock::now();
    const bench::BenchMesh b = bench::makeBoxBenchMesh(cells);
    return std::make_unique<Problem>(b.mesh, b.fixedDofs, 0.0, t0);
}

void setCommonCounters(benchmark::State& state, Problem& p) {
    state.counters["nodes"] = p.nodes;
    state.counters["nnz_A"] = p.A.nonZeros();
    state.counters["nnz_L"] = p.solver.getFactorNonZeros();
    state.counters["analyze_ms"] = p.analyzeMs;
    state.counters["setup_ms"] = p.setupMs;
    state.SetLabel(p.solver.getOrderingName() + " " + p.solver.getFactorKind() + ", " + kStiffnessSource);
}

double msCounterPerIteration(benchmark::State& state, double totalMs) {
    return state.iterations() ? totalMs / static_cast<double>(state.iterations()) : 0.0;
}

void benchAssemble(benchmark::State& state, LazyProblem& lazy) {
    Problem& p = lazy.get();
    for (auto _ : state) {
        p.assemble();
        benchmark::ClobberMemory();
    }
    setCommonCounters(state, p);
    state.counters["searched_elements"] = p.A.getSearchedElementCount();
}

void benchRefactor(benchmark::State& state, LazyProblem& lazy) {
    Problem& p = lazy.get();
    p.assemble();
    for (auto _ : state) p.solver.factorize(p.A);
    setCommonCounters(state, p);
    state.counters["GFLOP/s"] =
        benchmark::Counter(p.solver.getFactorFlops() * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

// A second method for the same factorization: Eigen's simplicial LL^T (AMD, pattern analysed once).
void benchRefactorEigen(benchmark::State& state, LazyProblem& lazy) {
    Problem& p = lazy.get();
    p.assemble();
    Eigen::SparseMatrix<double> A = p.A.getUpperView();
    Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Upper> llt;
    llt.analyzePattern(A);
    for (auto _ : state) {
        llt.factorize(A);
        if (llt.info() != Eigen::Success) state.SkipWithError("Eigen SimplicialLLT: not positive definite");
    }
    setCommonCounters(state, p);
    state.counters["nnz_L"] = static_cast<double>(llt.matrixL().nestedExpression().nonZeros());
    state.SetLabel("Eigen SimplicialLLT (AMD), " + std::string(kStiffnessSource));
}

void benchSolve1(benchmark::State& state, LazyProblem& lazy) {
    Problem& p = lazy.get();
    for (auto _ : state) {
        p.solver.solve(p.b, p.dx);
        benchmark::DoNotOptimize(p.dx.data());
    }
    setCommonCounters(state, p);
    state.counters["residual"] = p.residual();
}

void benchSolve4(benchmark::State& state, LazyProblem& lazy) {
    Problem& p = lazy.get();
    double totalMs = 0;
    for (auto _ : state) {
        const auto t0 = Clock::now();
        p.solver.solve(p.B4, p.X4);
        benchmark::DoNotOptimize(p.X4.data());
        totalMs += msSince(t0);
    }
    setCommonCounters(state, p);
    state.counters["per_rhs_ms"] = msCounterPerIteration(state, totalMs) / 4.0;
}

// Whole static linear step, timed piecewise: ratio = step / (factor + solve).
void benchStaticStep(benchmark::State& state, LazyProblem& lazy) {
    Problem& p = lazy.get();
    double assembleMs = 0, factorMs = 0, solveMs = 0;
    for (auto _ : state) {
        auto t = Clock::now();
        p.assemble();
        assembleMs += msSince(t);
        t = Clock::now();
        p.solver.factorize(p.A);
        factorMs += msSince(t);
        t = Clock::now();
        p.solver.solve(p.b, p.dx);
        solveMs += msSince(t);
    }
    setCommonCounters(state, p);
    state.counters["assemble_ms"] = msCounterPerIteration(state, assembleMs);
    state.counters["factor_ms"] = msCounterPerIteration(state, factorMs);
    state.counters["solve_ms"] = msCounterPerIteration(state, solveMs);
    const double stepMs = assembleMs + factorMs + solveMs;
    state.counters["step_ms"] = msCounterPerIteration(state, stepMs);
    state.counters["step/(factor+solve)"] = factorMs + solveMs > 0 ? stepMs / (factorMs + solveMs) : 0.0;
    state.counters["residual"] = p.residual();
}

void registerProblem(const std::string& name, std::shared_ptr<LazyProblem> lazy) {
    using Bench = void (*)(benchmark::State&, LazyProblem&);
    const std::pair<const char*, Bench> benches[] = {{"Assemble", benchAssemble},   {"Refactor", benchRefactor}, {"RefactorEigen", benchRefactorEigen},
                                                     {"Solve1", benchSolve1},       {"Solve4", benchSolve4},
                                                     {"StaticStep", benchStaticStep}};
    for (const auto& [what, fn] : benches)
        benchmark::RegisterBenchmark((what + std::string("/") + name).c_str(),
                                     [lazy, fn = fn](benchmark::State& s) { fn(s, *lazy); })
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
}

// The Diamond mesh, fixed as in the SoftRobots scene: nodes inside (-15,-15,-40)-(15,15,10) after
// the scene transform (x, y, z) -> (x, -z, y + 35). Not registered when it cannot be read.
void registerDiamond() {
    try {
        const auto t0 = Clock::now();
        const bench::BenchMesh b = bench::readDiamondBenchMesh();
        const double readMs = msSince(t0);
        registerProblem("diamond", std::make_shared<LazyProblem>([b, readMs] {
            return std::make_unique<Problem>(b.mesh, b.fixedDofs, readMs, Clock::now());
        }));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fem_bench: Diamond mesh skipped: %s\n", e.what());
    }
}

}  // namespace

namespace bench {
void registerForceFieldBenchmarks();  // bench_force_fields.cpp
}
}  // namespace soro::fem

int main(int argc, char** argv) {
    using namespace soro::fem;
    // One BLAS thread unless the user asks otherwise (design.md: fastest below ~5k nodes).
    if (!std::getenv("OPENBLAS_NUM_THREADS")) setBlasThreads(1);
    for (const auto& [name, cells] : {std::pair<const char*, int>{"box1k", 9}, {"box5k", 16}, {"box20k", 26}})
        registerProblem(name, std::make_shared<LazyProblem>([cells = cells] { return makeBoxProblem(cells); }));
    registerDiamond();
    bench::registerForceFieldBenchmarks();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
