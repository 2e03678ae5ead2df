// Benchmarks of the nonlinear tetrahedral force fields (corotational Polar and Large in the Energy
// formulation, CorotationalPolarSofa and CorotationalLargeSofa in the Sofa formulation, NeoHookean;
// linear for reference) on box meshes of about 1k, 5k and 20k nodes and on the Diamond mesh:
//   Force/<model>/<mesh>            f(x) at a deformed state
//   ElementStiffness/<model>/<mesh> K(x), 12x12 blocks handed to a sink that only reads them
//   Stiffness/<model>/<mesh>        K(x) assembled into the SparseAssembler (setZero included)
//   NewtonStep/<model>/<mesh>       one static Newton step: f + K assembly, CHOLMOD
//                                   refactorization, solve; ratio step / (factor + solve)
// The deformed state: a smooth displacement field (strains up to ~2%), rotated by 30 degrees.
//   SubsetStiffness/<model>/<order>/diamond
//                                   K(x) of a field on about half of the Diamond's tetrahedra (those
//                                   whose centroid has x below the mean), assembled into the pattern
//                                   of all of them (a stiffer layer in a child node): "ordered" keeps
//                                   the mesh's order and node order; "permuted" lists each element's
//                                   nodes rotated (1 2 0 3), which no element of the pattern matches
//                                   as written, so every element takes the searched path
// Counters: ns_per_tet, ms (per call) and, for NewtonStep, the breakdown. See docs/fem.md.
//   Bind/1000                       BarycentricEmbedding of 1000 points (inside and up to 2 mm out)
//                                   in a 4200-tetrahedron box (the Diamond mesh has 4147)
#include "BenchMeshes.h"
#include "fem/BarycentricEmbedding.h"
#include "fem/CholmodSolver.h"
#include "fem/CorotationalTetrahedronFEM.h"
#include "fem/HyperelasticTetrahedronFEM.h"
#include "fem/LinearTetrahedronFEM.h"
#include "fem/SparseAssembler.h"

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>

namespace soro::fem::bench {
namespace {

constexpr double kYoungModulus = 150.0;  // kPa
constexpr double kPoissonRatio = 0.45;

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Reads every entry of the upper triangle (what the assembler reads), so nothing is optimized away.
class ReadingSink : public ElementMatrixSink {
public:
    void addElementMatrix(const Tet&, const Mat12& Ke) override {
        for (int q = 0; q < 12; ++q)
            for (int p = 0; p <= q; ++p) sum += Ke(p, q);
    }
    double sum = 0;
};

const char* const kModels[] = {"Linear",           "CorotationalPolar",     "CorotationalPolarSofa",
                               "CorotationalLarge", "CorotationalLargeSofa", "NeoHookean"};

std::shared_ptr<TetForceField> makeModel(const std::string& name, const TetElements& el) {
    const std::vector<Lame> lame = lameFromYoungPoisson(kYoungModulus, kPoissonRatio, el.getNumElements());
    using Co = CorotationalTetrahedronFEM;
    using Hy = HyperelasticTetrahedronFEM;
    if (name == "Linear") return std::make_shared<LinearTetrahedronFEM>(el, lame);
    if (name == "CorotationalPolar") return std::make_shared<Co>(el, lame, Co::Method::Polar, Co::Formulation::Energy);
    if (name == "CorotationalLarge") return std::make_shared<Co>(el, lame, Co::Method::Large, Co::Formulation::Energy);
    if (name == "CorotationalPolarSofa") return std::make_shared<Co>(el, lame, Co::Method::Polar, Co::Formulation::Sofa);
    if (name == "CorotationalLargeSofa") return std::make_shared<Co>(el, lame, Co::Method::Large, Co::Formulation::Sofa);
    return std::make_shared<Hy>(el, lame, Hy::Material::NeoHookean);
}

// One mesh with its deformed state, assembler (pattern once) and solver (analysis once), and the
// force fields built on demand.
struct Case {
    BenchMesh bm;
    TetElements elements;
    Eigen::VectorXd x, f, b, dx;
    SparseAssembler A;
    CholmodSolver solver;
    bool analyzed = false;
    std::map<std::string, std::shared_ptr<TetForceField>> models;

    explicit Case(BenchMesh m)
        : bm(std::move(m)), elements(bm.mesh.points, bm.mesh.tetrahedra),
          A(elements.getNumNodes(), bm.mesh.tetrahedra, bm.fixedDofs) {
        // A smooth field with strains up to ~2% (no element inverted), then a rigid rotation
        const Eigen::VectorXd X = elements.getRestVector();
        Vec3 lo = bm.mesh.points[0], hi = lo;
        for (const Vec3& p : bm.mesh.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
        const double L = (hi - lo).norm(), k = 6.283185307179586 / L;
        const Mat3 Q = Eigen::AngleAxisd(0.5236, Vec3(1, 2, 3).normalized()).toRotationMatrix();
        x.resize(X.size());
        for (Eigen::Index i = 0; i < X.size() / 3; ++i) {
            const Vec3 p = X.segment<3>(3 * i);
            const Vec3 u(std::sin(k * p.y()), std::sin(k * p.z()), std::sin(k * p.x()));
            x.segment<3>(3 * i) = Q * (p + 0.003 * L * u);
        }
        f = Eigen::VectorXd::Zero(x.size());
        b = Eigen::VectorXd::Zero(x.size());
        dx = Eigen::VectorXd::Zero(x.size());
        for (int i = 0; i < elements.getNumNodes(); ++i) b(3 * i + 2) = -1.0;  // 1 mN per node in -z
    }
    TetForceField& model(const std::string& name) {
        auto& m = models[name];
        if (!m) m = makeModel(name, elements);
        return *m;
    }
    int tets() const { return elements.getNumElements(); }
};

class LazyCase {
public:
    explicit LazyCase(std::function<BenchMesh()> make) : make_(std::move(make)) {}
    Case& get() {
        if (!case_) case_ = std::make_unique<Case>(make_());
        return *case_;
    }

private:
    std::function<BenchMesh()> make_;
    std::unique_ptr<Case> case_;
};

void perTetCounters(benchmark::State& state, const Case& c, double totalMs) {
    const double it = state.iterations() ? static_cast<double>(state.iterations()) : 1.0;
    state.counters["ms"] = totalMs / it;
    state.counters["ns_per_tet"] = totalMs * 1e6 / it / c.tets();
    state.counters["tets"] = c.tets();
    state.counters["nodes"] = c.elements.getNumNodes();
}

void benchForce(benchmark::State& state, Case& c, const std::string& name) {
    TetForceField& ff = c.model(name);
    double ms = 0;
    for (auto _ : state) {
        const auto t = Clock::now();
        c.f.setZero();
        ff.addForce(c.x, c.f);
        benchmark::DoNotOptimize(c.f.data());
        ms += msSince(t);
    }
    perTetCounters(state, c, ms);
}

void benchElementStiffness(benchmark::State& state, Case& c, const std::string& name) {
    TetForceField& ff = c.model(name);
    ReadingSink sink;
    double ms = 0;
    for (auto _ : state) {
        const auto t = Clock::now();
        ff.addStiffness(c.x, sink);
        benchmark::DoNotOptimize(sink.sum);
        ms += msSince(t);
    }
    perTetCounters(state, c, ms);
}

void benchStiffness(benchmark::State& state, Case& c, const std::string& name) {
    TetForceField& ff = c.model(name);
    double ms = 0;
    for (auto _ : state) {
        const auto t = Clock::now();
        c.A.setZero();
        ff.addStiffness(c.x, c.A);
        benchmark::ClobberMemory();
        ms += msSince(t);
    }
    perTetCounters(state, c, ms);
    state.counters["searched_elements"] = c.A.getSearchedElementCount();
}

// A field on the elements whose centroid has x below the mean (about half), in the mesh's order;
// `permuted`: each element's nodes rotated to (1 2 0 3) (same orientation).
std::shared_ptr<TetForceField> makeSubsetModel(const std::string& name, const Case& c, bool permuted) {
    const auto& tets = c.bm.mesh.tetrahedra;
    const auto& p = c.bm.mesh.points;
    std::vector<double> cx(tets.size());
    double mean = 0;
    for (size_t e = 0; e < tets.size(); ++e) mean += cx[e] = 0.25 * (p[tets[e][0]] + p[tets[e][1]] + p[tets[e][2]] + p[tets[e][3]]).x();
    mean /= static_cast<double>(tets.size());
    std::vector<Tet> subset;
    for (size_t e = 0; e < tets.size(); ++e)
        if (cx[e] < mean) subset.push_back(permuted ? Tet{tets[e][1], tets[e][2], tets[e][0], tets[e][3]} : tets[e]);
    return makeModel(name, TetElements(p, subset));
}

void benchSubsetStiffness(benchmark::State& state, Case& c, const std::string& name, bool permuted) {
    const std::shared_ptr<TetForceField> ff = makeSubsetModel(name, c, permuted);
    double ms = 0;
    for (auto _ : state) {
        const auto t = Clock::now();
        c.A.setZero();
        ff->addStiffness(c.x, c.A);
        benchmark::ClobberMemory();
        ms += msSince(t);
    }
    const double it = state.iterations() ? static_cast<double>(state.iterations()) : 1.0;
    const int tets = ff->getElements().getNumElements();
    state.counters["ms"] = ms / it;
    state.counters["ns_per_tet"] = ms * 1e6 / it / tets;
    state.counters["tets"] = tets;
    state.counters["looked_up_elements"] = c.A.getLookedUpElementCount();
    state.counters["searched_elements"] = c.A.getSearchedElementCount();
}

// One static Newton step at the deformed state: r = f_ext + f(x), K(x) dx = r.
void benchNewtonStep(benchmark::State& state, Case& c, const std::string& name) {
    TetForceField& ff = c.model(name);
    try {
        if (!c.analyzed) {  // symbolic analysis once per mesh (same pattern for every model)
            c.A.setZero();
            ff.addStiffness(c.x, c.A);
            c.solver.factorize(c.A);
            c.analyzed = true;
        }
        double assembleMs = 0, factorMs = 0, solveMs = 0;
        for (auto _ : state) {
            auto t = Clock::now();
            c.f = c.b;
            ff.addForce(c.x, c.f);
            c.A.setZero();
            ff.addStiffness(c.x, c.A);
            assembleMs += msSince(t);
            t = Clock::now();
            c.solver.factorize(c.A);
            factorMs += msSince(t);
            t = Clock::now();
            c.solver.solve(c.f, c.dx);
            benchmark::DoNotOptimize(c.dx.data());
            solveMs += msSince(t);
        }
        const double it = state.iterations() ? static_cast<double>(state.iterations()) : 1.0;
        perTetCounters(state, c, assembleMs);
        state.counters["assemble_ms"] = assembleMs / it;
        state.counters["factor_ms"] = factorMs / it;
        state.counters["solve_ms"] = solveMs / it;
        state.counters["step_ms"] = (assembleMs + factorMs + solveMs) / it;
        state.counters["step/(factor+solve)"] = (assembleMs + factorMs + solveMs) / (factorMs + solveMs);
        state.SetLabel(c.solver.getOrderingName());
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
    }
}

void registerCase(const std::string& mesh, const std::shared_ptr<LazyCase>& lazy) {
    using Bench = void (*)(benchmark::State&, Case&, const std::string&);
    const std::pair<const char*, Bench> benches[] = {{"Force", benchForce},
                                                     {"ElementStiffness", benchElementStiffness},
                                                     {"Stiffness", benchStiffness},
                                                     {"NewtonStep", benchNewtonStep}};
    for (const auto& [what, fn] : benches)
        for (const char* model : kModels)
            benchmark::RegisterBenchmark((std::string(what) + "/" + model + "/" + mesh).c_str(),
                                         [lazy, fn = fn, model = std::string(model)](benchmark::State& s) {
                                             fn(s, lazy->get(), model);
                                         })
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime();
}

}  // namespace

void benchBind(benchmark::State& state) {
    const Vec3 size(100, 100, 70);
    const TetMesh mesh = makeBoxMesh(size, 10, 10, 7);
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<Vec3> points;
    for (int i = 0; i < 1000; ++i)
        points.push_back(Vec3(-2, -2, -2) + (size + Vec3(4, 4, 4)).cwiseProduct(Vec3(u(rng), u(rng), u(rng))));
    for (auto _ : state) {
        const BarycentricEmbedding embedding(mesh.points, mesh.tetrahedra, points, 4);
        benchmark::DoNotOptimize(embedding.getNumPoints());
    }
}

void registerForceFieldBenchmarks() {
    for (const auto& [name, cells] : {std::pair<const char*, int>{"box1k", 9}, {"box5k", 16}, {"box20k", 26}})
        registerCase(name, std::make_shared<LazyCase>([cells = cells] { return makeBoxBenchMesh(cells); }));
    benchmark::RegisterBenchmark("Bind/1000", benchBind)->Unit(benchmark::kMillisecond)->UseRealTime();
    try {
        BenchMesh diamond = readDiamondBenchMesh();
        auto lazy = std::make_shared<LazyCase>([diamond] { return diamond; });
        registerCase("diamond", lazy);
        for (const char* model : {"Linear", "CorotationalLargeSofa"})
            for (bool permuted : {false, true})
                benchmark::RegisterBenchmark((std::string("SubsetStiffness/") + model + (permuted ? "/permuted" : "/ordered") + "/diamond").c_str(),
                                             [lazy, permuted, model = std::string(model)](benchmark::State& s) {
                                                 benchSubsetStiffness(s, lazy->get(), model, permuted);
                                             })
                    ->Unit(benchmark::kMillisecond)
                    ->UseRealTime();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fem_bench: Diamond mesh skipped for the force-field benchmarks: %s\n", e.what());
    }
}

}  // namespace soro::fem::bench
