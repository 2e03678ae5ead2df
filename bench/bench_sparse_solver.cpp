// Benchmarks of the sparse assembly and the CHOLMOD solver on the static linear step
//   K dx = f_ext  (K the linear-elastic stiffness at rest, E = 150 kPa, nu = 0.45, clamped DOFs
//   projected out), on box meshes of about 1k, 5k and 20k nodes clamped at x = 0 and on the
// SoftRobots Diamond mesh when a mesh reader and the file are available. See docs/solvers.md.
//
// Measured: assembly (values only, into the fixed pattern), numeric refactorization, one solve,
// a 4-column solve, and the whole step (assemble + factor + solve) with its breakdown and the
// ratio step / (factor + solve). Figures are reported as counters (ms per iteration).
#include "fem/BoxMesh.h"
#include "fem/CholmodSolver.h"
#include "fem/SparseAssembler.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>

#if SORO_BENCH_LINEAR_FEM
#include "fem/LinearTetrahedronFEM.h"
#else
#include <Eigen/LU>
#endif
#if SORO_BENCH_MESH_READER
#include "mesh/MeshReader.h"
#endif

namespace soro::fem {
namespace {

constexpr double kYoungModulus = 150.0;  // kPa
constexpr double kPoissonRatio = 0.45;

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

using StiffnessFunction = std::function<void(const Eigen::VectorXd& x, ElementMatrixSink& K)>;

#if SORO_BENCH_LINEAR_FEM
// The project's small-strain force field.
StiffnessFunction makeStiffness(const TetMesh& mesh) {
    auto ff = std::make_shared<LinearTetrahedronFEM>(mesh.points, mesh.tetrahedra, kYoungModulus, kPoissonRatio);
    return [ff](const Eigen::VectorXd& x, ElementMatrixSink& K) { ff->addStiffness(x, K); };
}
const char* kStiffnessSource = "LinearTetrahedronFEM";
#else
// Stand-in while no force field is built into soro_fem: isotropic linear elasticity from the
// shape-function gradients g_a (1/mm) and the rest volume V0 of each tetrahedron,
//   K_ab = V0 (lambda g_a g_b^T + mu g_b g_a^T + mu (g_a . g_b) I).
StiffnessFunction makeStiffness(const TetMesh& mesh) {
    const double mu = kYoungModulus / (2 * (1 + kPoissonRatio));
    const double lambda = kYoungModulus * kPoissonRatio / ((1 + kPoissonRatio) * (1 - 2 * kPoissonRatio));
    struct Rest {
        Eigen::Matrix<double, 3, 4> G;
        double volume;
    };
    auto rest = std::make_shared<std::vector<Rest>>();
    for (const Tet& t : mesh.tetrahedra) {
        Mat3 Dm;
        for (int k = 0; k < 3; ++k) Dm.col(k) = mesh.points[t[k + 1]] - mesh.points[t[0]];
        const Mat3 DmInv = Dm.inverse();
        Rest r;
        r.G.rightCols<3>() = DmInv.transpose();
        r.G.col(0) = -r.G.rightCols<3>().rowwise().sum();
        r.volume = Dm.determinant() / 6.0;
        rest->push_back(r);
    }
    auto tets = std::make_shared<std::vector<Tet>>(mesh.tetrahedra);
    return [rest, tets, mu, lambda](const Eigen::VectorXd&, ElementMatrixSink& K) {
        Mat12 Ke;
        for (std::size_t e = 0; e < tets->size(); ++e) {
            const Rest& r = (*rest)[e];
            for (int a = 0; a < 4; ++a)
                for (int b = 0; b < 4; ++b)
                    Ke.block<3, 3>(3 * a, 3 * b) =
                        r.volume * (lambda * r.G.col(a) * r.G.col(b).transpose() + mu * r.G.col(b) * r.G.col(a).transpose() +
                                    mu * r.G.col(a).dot(r.G.col(b)) * Mat3::Identity());
            K.addElementMatrix((*tets)[e], Ke);
        }
    };
}
const char* kStiffnessSource = "stand-in linear tet stiffness (bench)";
#endif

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

std::vector<int> dofsOf(const std::vector<int>& nodes) {
    std::vector<int> dofs;
    for (int i : nodes)
        for (int c = 0; c < 3; ++c) dofs.push_back(3 * i + c);
    return dofs;
}

std::unique_ptr<Problem> makeBoxProblem(int cells) {
    const auto t0 = Clock::now();
    const TetMesh mesh = makeBoxMesh(Vec3(100, 100, 100), cells, cells, cells);
    std::vector<int> clamped;
    for (int i = 0; i < static_cast<int>(mesh.points.size()); ++i)
        if (mesh.points[i].x() == 0.0) clamped.push_back(i);
    return std::make_unique<Problem>(mesh, dofsOf(clamped), 0.0, t0);
}

void setCommonCounters(benchmark::State& state, Problem& p) {
    state.counters["nodes"] = p.nodes;
    state.counters["nnz_A"] = p.A.nonZeros();
    state.counters["nnz_L"] = p.solver.getFactorNonZeros();
    state.counters["analyze_ms"] = p.analyzeMs;
    state.counters["setup_ms"] = p.setupMs;
    state.SetLabel(p.solver.getOrderingName() + ", " + kStiffnessSource);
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
    const std::pair<const char*, Bench> benches[] = {{"Assemble", benchAssemble},   {"Refactor", benchRefactor},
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
#if SORO_BENCH_MESH_READER
    const std::string path = SORO_SHARED_DIR "/data/softrobots-diamond/diamond.vtk";
    try {
        const auto t0 = Clock::now();
        const mesh::VolumeMesh read = mesh::readMesh(path);
        TetMesh m{read.points, read.tetrahedra};
        std::vector<int> fixed;
        for (int i = 0; i < static_cast<int>(m.points.size()); ++i) {
            const Vec3& p = m.points[i];
            const Vec3 q(p.x(), -p.z(), p.y() + 35.0);
            if (q.x() > -15 && q.x() < 15 && q.y() > -15 && q.y() < 15 && q.z() > -40 && q.z() < 10) fixed.push_back(i);
        }
        const double readMs = msSince(t0);
        registerProblem("diamond", std::make_shared<LazyProblem>([m, fixed, readMs] {
            return std::make_unique<Problem>(m, dofsOf(fixed), readMs, Clock::now());
        }));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fem_bench: Diamond mesh skipped: %s\n", e.what());
    }
#else
    std::fprintf(stderr, "fem_bench: Diamond mesh skipped: no mesh reader in this build\n");
#endif
}

}  // namespace
}  // namespace soro::fem

int main(int argc, char** argv) {
    using namespace soro::fem;
    // One BLAS thread unless the user asks otherwise (design.md: fastest below ~5k nodes).
    if (!std::getenv("OPENBLAS_NUM_THREADS")) setBlasThreads(1);
    for (const auto& [name, cells] : {std::pair<const char*, int>{"box1k", 9}, {"box5k", 16}, {"box20k", 26}})
        registerProblem(name, std::make_shared<LazyProblem>([cells = cells] { return makeBoxProblem(cells); }));
    registerDiamond();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
