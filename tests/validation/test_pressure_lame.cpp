// SurfacePressureConstraint with linear tetrahedra (TetrahedronFEMForceField small) against Lamé's
// closed forms for thick-walled vessels under an internal pressure p (no external pressure, small
// strain; e.g. Timoshenko & Goodier, Theory of Elasticity: the hollow sphere under uniform
// pressure, the thick-walled cylinder), inner radius a, outer b, radial displacement
//   sphere:                   u(r) = p a^3 / (E (b^3 - a^3)) [(1 - 2 nu) r + (1 + nu) b^3 / (2 r^2)]
//   cylinder, plane strain:   u(r) = (1 + nu) p a^2 / (E (b^2 - a^2)) [(1 - 2 nu) r + b^2 / r]
// The meshes are generated here at three refinements; the radial displacement of the inner- and
// outer-wall nodes and the cavity's volume growth are compared with the closed forms, and the
// errors must fall at about the second order of linear elements. Tables on stdout (ctest -V).
#include "../core/SceneTestUtil.h"
#include "../softbody/SoftTestUtil.h"

#include "constraint/ConstraintSolver.h"
#include "constraint/SurfacePressureConstraint.h"
#include "fem/CavityVolume.h"
#include "softbody/MechanicalObject.h"
#include "solver/Simulation.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>

using namespace soro;
using namespace soro::test;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInner = 10.0, kOuter = 20.0;  // a, b (mm)
constexpr double kYoung = 100.0;                // kPa
// 1e-3 kPa: strains ~2e-5, so that the follower load's geometric nonlinearity (relative ~u(a)/a)
// stays far below the discretization errors: at 0.1 kPa it adds +2e-3 to the cylinder's errors,
// which then seem to converge at order 3 on the finest mesh.
constexpr double kPressure = 1e-3;

// ---- Meshes ----

// A tetrahedral mesh of a thick-walled vessel and what the comparisons need of it.
struct Vessel {
    std::string name;
    fem::TetMesh mesh;
    std::vector<fem::Triangle> cavity;      // the cavity's triangles, normals out of the air
    std::vector<int> innerWall, outerWall;  // nodes at r = a and r = b
    bool cylindrical = false;               // r from the z axis (else from the centre)
    double length = 0;                      // cylinder: 0 <= z <= length (mm)
    double spacing = 0;                     // nominal h: the node spacing along the inner wall (mm)
    std::string supports;                   // XML of the supports, exact for the closed form
    int expectedBoundaryFaces = 0;          // of a conforming mesh
    int wallTriangles = 0;                  // the cavity's triangles on the mesh's boundary (the caps span the hole)
};

double signedVolume(const fem::TetMesh& mesh, const fem::Tet& t) {
    const Vec3& p0 = mesh.points[t[0]];
    return (mesh.points[t[1]] - p0).dot((mesh.points[t[2]] - p0).cross(mesh.points[t[3]] - p0)) / 6;
}

// The triangle (i, j, k) ordered so that its normal has a positive component along `out`.
fem::Triangle orientedAlong(const fem::TetMesh& mesh, int i, int j, int k, const Vec3& out) {
    const Vec3 normal = (mesh.points[j] - mesh.points[i]).cross(mesh.points[k] - mesh.points[i]);
    return normal.dot(out) > 0 ? fem::Triangle{i, j, k} : fem::Triangle{i, k, j};
}

// The two triangles of the inner wall's quad (q00, q10, q01, q11 along the hexahedron's local
// axes), cut along the diagonal through q00 as the Kuhn tetrahedra cut it, normals along `out`.
void addWallQuad(Vessel& v, int q00, int q10, int q01, int q11, const Vec3& out) {
    v.cavity.push_back(orientedAlong(v.mesh, q00, q10, q11, out));
    v.cavity.push_back(orientedAlong(v.mesh, q00, q11, q01, out));
}

// Radii of layers + 1 node shells from a to b in geometric progression (cells as thick as a
// fixed fraction of their width, which grows with r).
std::vector<double> gradedRadii(int layers) {
    std::vector<double> r;
    for (int l = 0; l <= layers; ++l) r.push_back(kInner * std::pow(kOuter / kInner, double(l) / layers));
    return r;
}

std::string joinIndices(const std::vector<int>& list) {
    std::string text;
    for (int i : list) text += (text.empty() ? "" : " ") + std::to_string(i);
    return text;
}

std::string partialFixed(const std::string& name, const std::vector<int>& nodes, const char* directions) {
    return "<PartialFixedConstraint name=\"" + name + "\" indices=\"" + joinIndices(nodes) + "\" fixedDirections=\"" + directions +
           "\"/>\n";
}

// A cube-sphere shell: the lattice points (i, j, k) of the surface of the cube [0, n]^3, each on
// the direction of the equiangular warp tan(pi/4 (2i/n - 1)) of its coordinates (cells of nearly
// equal angle), at the radii of gradedRadii(layers). The hexahedra of a cube face's cells and
// layer intervals have the local axes (the face's first lattice axis, its second, outward): they
// run the same way on a face shared by two hexahedra, across the cube's edges too, so the Kuhn
// split conforms. Supports 3-2-1 on the inner wall's nodes on the axes (n even): on +x fixed in
// y and z, on +y in x and z, on +z in x and y, where the radial solution does not move them.
Vessel makeSphere(int n, int layers) {
    Vessel v;
    v.name = "sphere n=" + std::to_string(n) + " layers=" + std::to_string(layers);
    v.spacing = kInner * kPi / (2 * n);
    std::map<std::array<int, 3>, int> surfaceIndex;
    std::vector<Vec3> directions;
    auto warp = [n](int i) { return std::tan(kPi / 4 * (2.0 * i / n - 1)); };
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j)
            for (int k = 0; k <= n; ++k) {
                if (i != 0 && i != n && j != 0 && j != n && k != 0 && k != n) continue;
                surfaceIndex[{i, j, k}] = static_cast<int>(directions.size());
                directions.push_back(Vec3(warp(i), warp(j), warp(k)).normalized());
            }
    const int surface = static_cast<int>(directions.size());
    for (double r : gradedRadii(layers))
        for (const Vec3& d : directions) v.mesh.points.push_back(r * d);
    auto node = [&](const std::array<int, 3>& lattice, int layer) { return layer * surface + surfaceIndex.at(lattice); };
    for (int axis = 0; axis < 3; ++axis)
        for (int side : {0, n}) {
            const int t1 = axis == 0 ? 1 : 0, t2 = axis == 2 ? 1 : 2;
            for (int u = 0; u < n; ++u)
                for (int w = 0; w < n; ++w) {
                    auto corner = [&](int d1, int d2) {
                        std::array<int, 3> c{};
                        c[axis] = side, c[t1] = u + d1, c[t2] = w + d2;
                        return c;
                    };
                    for (int l = 0; l < layers; ++l) {
                        std::array<int, 8> hex{};
                        for (int c = 0; c < 8; ++c) hex[c] = node(corner(c & 1, (c >> 1) & 1), l + (c >> 2));
                        fem::addKuhnTetrahedra(hex, v.mesh);
                    }
                    // The inner wall, normals away from the centre (into the material).
                    const int q00 = node(corner(0, 0), 0), q11 = node(corner(1, 1), 0);
                    addWallQuad(v, q00, node(corner(1, 0), 0), node(corner(0, 1), 0), q11, v.mesh.points[q00] + v.mesh.points[q11]);
                }
        }
    for (int s = 0; s < surface; ++s) {
        v.innerWall.push_back(s);
        v.outerWall.push_back(layers * surface + s);
    }
    const int h = n / 2;
    v.supports = partialFixed("onX", {node({n, h, h}, 0)}, "0 1 1") + partialFixed("onY", {node({h, n, h}, 0)}, "1 0 1") +
                 partialFixed("onZ", {node({h, h, n}, 0)}, "1 1 0");
    v.expectedBoundaryFaces = 2 * 2 * 6 * n * n;
    v.wallTriangles = static_cast<int>(v.cavity.size());
    return v;
}

// A thick-walled cylinder 0 <= z <= L: nt nodes around (nt a multiple of 4), at the radii of
// gradedRadii(layers), nz + 1 node planes dz = 2 pi a / nt apart (L = nz dz); hexahedra with the
// local axes (theta, r, z). The cavity: the inner wall and, on each end plane, a fan of triangles
// from the inner rim's first node spanning the hole (rim nodes only: their z is held, so the
// supports take the caps' load). Supports: u_z = 0 on both end planes (plane strain), and in
// the plane the inner rim's nodes at theta = 0 and pi fixed in y, at pi/2 in x (z = 0).
Vessel makeCylinder(int nt, int layers, int nz) {
    Vessel v;
    v.name = "cylinder nt=" + std::to_string(nt) + " layers=" + std::to_string(layers) + " nz=" + std::to_string(nz);
    v.cylindrical = true;
    v.spacing = 2 * kPi * kInner / nt;
    v.length = nz * v.spacing;
    const std::vector<double> radii = gradedRadii(layers);
    auto node = [&](int t, int l, int k) { return t % nt + nt * (l + (layers + 1) * k); };
    for (int k = 0; k <= nz; ++k)
        for (double r : radii)
            for (int t = 0; t < nt; ++t)
                v.mesh.points.emplace_back(r * std::cos(2 * kPi * t / nt), r * std::sin(2 * kPi * t / nt), k * v.spacing);
    for (int k = 0; k < nz; ++k)
        for (int l = 0; l < layers; ++l)
            for (int t = 0; t < nt; ++t) {
                std::array<int, 8> hex{};
                for (int c = 0; c < 8; ++c) hex[c] = node(t + (c & 1), l + ((c >> 1) & 1), k + (c >> 2));
                fem::addKuhnTetrahedra(hex, v.mesh);
            }
    // The inner wall (local axes theta, z), normals away from the axis.
    for (int k = 0; k < nz; ++k)
        for (int t = 0; t < nt; ++t) {
            const int q00 = node(t, 0, k), q11 = node(t + 1, 0, k + 1);
            Vec3 out = v.mesh.points[q00] + v.mesh.points[q11];
            out.z() = 0;
            addWallQuad(v, q00, node(t + 1, 0, k), node(t, 0, k + 1), q11, out);
        }
    v.wallTriangles = static_cast<int>(v.cavity.size());
    // The caps, normals out of the air: -z at z = 0, +z at z = L.
    for (int k : {0, nz})
        for (int t = 1; t + 1 < nt; ++t)
            v.cavity.push_back(orientedAlong(v.mesh, node(0, 0, k), node(t, 0, k), node(t + 1, 0, k), Vec3(0, 0, k == 0 ? -1 : 1)));
    std::vector<int> ends;
    for (int k = 0; k <= nz; ++k)
        for (int t = 0; t < nt; ++t) {
            v.innerWall.push_back(node(t, 0, k));
            v.outerWall.push_back(node(t, layers, k));
            for (int l = 0; l <= layers && (k == 0 || k == nz); ++l) ends.push_back(node(t, l, k));
        }
    v.supports = partialFixed("ends", ends, "0 0 1") + partialFixed("planeXZ", {node(0, 0, 0), node(nt / 2, 0, 0)}, "0 1 0") +
                 partialFixed("planeYZ", {node(nt / 4, 0, 0)}, "1 0 0");
    v.expectedBoundaryFaces = 2 * (2 * nt * nz) + 2 * (2 * nt * layers);
    return v;
}

// The boundary faces of the mesh (faces of one tetrahedron only), keyed by their sorted nodes.
// An interior face must be shared by exactly two tetrahedra traversing it in opposite directions
// (a failure otherwise).
std::map<std::array<int, 3>, fem::Triangle> findBoundaryFaces(const fem::TetMesh& mesh) {
    std::map<std::array<int, 3>, std::vector<fem::Triangle>> faces;
    for (const fem::Tet& t : mesh.tetrahedra)
        for (const fem::Triangle& f : {fem::Triangle{t[1], t[2], t[3]}, fem::Triangle{t[0], t[3], t[2]}, fem::Triangle{t[0], t[1], t[3]},
                                       fem::Triangle{t[0], t[2], t[1]}}) {
            std::array<int, 3> key = f;
            std::sort(key.begin(), key.end());
            faces[key].push_back(f);
        }
    std::map<std::array<int, 3>, fem::Triangle> boundary;
    for (const auto& [key, list] : faces) {
        if (list.size() == 1) {
            boundary[key] = list[0];
            continue;
        }
        // Opposite traversals: g is f reversed, from some vertex.
        const fem::Triangle &f = list[0], &g = list[1];
        const bool opposite =
            list.size() == 2 && ((g[0] == f[0] && g[1] == f[2]) || (g[0] == f[1] && g[1] == f[0]) || (g[0] == f[2] && g[1] == f[1]));
        if (!opposite)
            ADD_FAILURE() << "face " << key[0] << " " << key[1] << " " << key[2] << ": " << list.size() << " tetrahedra, not two opposite";
    }
    return boundary;
}

// Every tetrahedron positively oriented (clearly: volume above 1e-3 of the mean), the mesh
// conforming (as many boundary faces as the walls have), the cavity closed, its wall triangles on
// the mesh's boundary.
void checkVessel(const Vessel& v) {
    double total = 0, smallest = INFINITY;
    for (const fem::Tet& t : v.mesh.tetrahedra) {
        const double volume = signedVolume(v.mesh, t);
        total += volume;
        smallest = std::min(smallest, volume);
    }
    EXPECT_GT(smallest, 1e-3 * total / static_cast<double>(v.mesh.tetrahedra.size())) << v.name;
    const auto boundary = findBoundaryFaces(v.mesh);
    EXPECT_EQ(static_cast<int>(boundary.size()), v.expectedBoundaryFaces) << v.name;
    int onBoundary = 0;
    for (const fem::Triangle& f : v.cavity) {
        std::array<int, 3> key = f;
        std::sort(key.begin(), key.end());
        onBoundary += static_cast<int>(boundary.count(key));
    }
    EXPECT_EQ(onBoundary, v.wallTriangles) << v.name;
    const fem::SurfaceCheck closed = fem::checkClosedSurface(v.cavity);
    EXPECT_TRUE(closed.closed && closed.consistent && closed.degenerateTriangles == 0) << v.name << ": " << closed.describe;
}

// ---- The runs ----

// The vessel's static equilibrium under the pressure: rest and final positions, the cavity's
// volume growth delta_a, the wall time and the ConstraintSolver's timing of the sample.
struct PressureRun {
    Eigen::VectorXd rest, x;
    double volumeGrowth = 0, restVolume = 0, pressure = 0;
    double seconds = 0;
    ConstraintSpace::Timing timing;  // ms
};

// StaticSolver + ConstraintSolver, one sample. The stability check is off: it is not what is
// validated here, and it works on the cavity's follower-load stiffness as a dense matrix (3 rows
// per cavity node: the sphere runs did not finish in 5 minutes with it, 4 s without).
PressureRun runPressure(const Vessel& v, double poisson, const std::string& tag) {
    const std::filesystem::path dir = freshDirectory("validation/lame-" + tag);
    writeTetVtk((dir / "vessel.vtk").string(), v.mesh, v.name);
    std::vector<int> flat;
    for (const fem::Triangle& t : v.cavity) flat.insert(flat.end(), t.begin(), t.end());
    const std::string xml = R"(<Node name="root" gravity="0 0 0" dt="1">
    <Node name="Vessel">
        <MeshLoader name="loader" filename=")" + (dir / "vessel.vtk").string() + R"("/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronFEMForceField name="fem" method="small" youngModulus=")" +
                            formatValue(kYoung) + R"(" poissonRatio=")" + formatValue(poisson) + R"("/>
        )" + v.supports + R"(
        <StaticSolver name="solver"/>
        <ConstraintSolver name="constraints" stabilityCheck="none"/>
        <SurfacePressureConstraint name="cavity" valueType="pressure" value=")" +
                            formatValue(kPressure) + R"(" triangles=")" + joinIndices(flat) + R"("/>
    </Node>
</Node>
)";
    auto scene = Scene::loadText(xml, tag + ".xml");
    Simulation simulation(*scene);
    RunOptions options;
    options.samples = 1;
    options.quiet = true;
    options.outputDirectory = (dir / "out").string();
    const auto start = std::chrono::steady_clock::now();
    simulation.run(options);
    PressureRun run;
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto* body = dynamic_cast<const MechanicalObject*>(scene->findComponent("Vessel/dofs"));
    const auto* task = dynamic_cast<ConstraintSolverTask*>(simulation.findTask(*scene->findComponent("Vessel/constraints")));
    run.rest = body->getRestPositions();
    run.x = body->getState(simulation.getState()).x;
    const ConstraintSpace& space = task->getConstraintSpace();
    run.volumeGrowth = space.deltaA[0];
    run.pressure = space.lambda[0];
    run.timing = space.timing;
    run.restVolume = dynamic_cast<const SurfacePressureConstraint*>(scene->findComponent("Vessel/cavity"))->getRestVolume();
    return run;
}

// ---- The comparison ----

// The relative error u_r / u - 1 of the radial displacements of some nodes: mean and largest magnitude.
struct WallError {
    double mean = 0, max = 0;
};

// The least-squares rigid motion t + w x X of the displacements d (3n) of the nodes X (3n), as
// nodal displacements: all six modes, or (inPlane) only those in the xy plane, t_x, t_y and w_z.
Eigen::VectorXd calcRigidPart(const Eigen::VectorXd& X, const Eigen::VectorXd& d, bool inPlane) {
    const std::vector<int> modes = inPlane ? std::vector<int>{0, 1, 5} : std::vector<int>{0, 1, 2, 3, 4, 5};
    const Eigen::Index m = static_cast<Eigen::Index>(modes.size());
    // The modes at node i: columns of [I, -[X_i]x] (translations, rotations about x, y, z).
    auto modeMatrix = [&](Eigen::Index i) {
        const Vec3 p = X.segment<3>(3 * i);
        Eigen::Matrix<double, 3, 6> all;
        all << 1, 0, 0, 0, p.z(), -p.y(),  //
            0, 1, 0, -p.z(), 0, p.x(),     //
            0, 0, 1, p.y(), -p.x(), 0;
        Eigen::MatrixXd A(3, m);
        for (Eigen::Index k = 0; k < m; ++k) A.col(k) = all.col(modes[static_cast<size_t>(k)]);
        return A;
    };
    Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(m, m);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m);
    for (Eigen::Index i = 0; i < X.size() / 3; ++i) {
        const Eigen::MatrixXd A = modeMatrix(i);
        normal += A.transpose() * A;
        rhs += A.transpose() * d.segment<3>(3 * i);
    }
    const Eigen::VectorXd c = normal.ldlt().solve(rhs);
    Eigen::VectorXd rigid(X.size());
    for (Eigen::Index i = 0; i < X.size() / 3; ++i) rigid.segment<3>(3 * i) = modeMatrix(i) * c;
    return rigid;
}

// One refinement against the closed form u(r).
struct Comparison {
    int nodes = 0;
    double h = 0;            // Vessel::spacing (mm)
    WallError inner, outer;  // of the deformation
    double volume = 0;       // delta_a / exact volume growth - 1
    double restVolume = 0;   // V0 / the exact cavity's volume - 1 (the polyhedral wall's share of `volume`)
    double rigid = 0;        // the rigid part's largest nodal displacement / u(a)
    double seconds = 0;
    double complianceMs = 0;
};

Comparison compare(const Vessel& v, double nu, const std::function<double(double)>& u, const std::string& tag) {
    const PressureRun run = runPressure(v, nu, tag);
    EXPECT_NEAR(run.pressure, kPressure, 1e-12) << v.name;
    Comparison c;
    c.nodes = static_cast<int>(v.mesh.points.size());
    c.h = v.spacing;
    // The deformation: the displacement less its least-squares rigid motion (the supports fix the
    // rigid motion only to the discretization error of their nodes' displacements).
    const Eigen::VectorXd rigid = calcRigidPart(run.rest, run.x - run.rest, v.cylindrical);
    const Eigen::VectorXd deformation = run.x - run.rest - rigid;
    for (int i = 0; i < c.nodes; ++i) c.rigid = std::max(c.rigid, rigid.segment<3>(3 * i).norm() / u(kInner));
    auto wallError = [&](const std::vector<int>& nodes, double exact) {
        WallError e;
        for (int i : nodes) {
            Vec3 radial = run.rest.segment<3>(3 * i);
            if (v.cylindrical) radial.z() = 0;
            const double error = deformation.segment<3>(3 * i).dot(radial.normalized()) / exact - 1;
            e.mean += error / static_cast<double>(nodes.size());
            e.max = std::max(e.max, std::abs(error));
        }
        return e;
    };
    c.inner = wallError(v.innerWall, u(kInner));
    c.outer = wallError(v.outerWall, u(kOuter));
    // The exact growth of the cavity whose wall moves out by u(a): a sphere, or a cylinder of length L.
    auto exactVolume = [&](double r) { return v.cylindrical ? kPi * r * r * v.length : 4 * kPi / 3 * r * r * r; };
    c.volume = run.volumeGrowth / (exactVolume(kInner + u(kInner)) - exactVolume(kInner)) - 1;
    c.restVolume = run.restVolume / exactVolume(kInner) - 1;
    c.seconds = run.seconds;
    c.complianceMs = run.timing.compliance;
    return c;
}

// The observed order of convergence of an error from one refinement to the next.
double order(double coarse, double fine, double hCoarse, double hFine) {
    return std::log(std::abs(coarse / fine)) / std::log(hCoarse / hFine);
}

void printTable(const std::string& title, const std::vector<Comparison>& rows) {
    std::printf("%s\n  %6s %6s %10s %10s %10s %10s %10s %22s %9s %8s %7s %9s\n", title.c_str(), "nodes", "h(mm)", "inner.mean", "inner.max",
                "outer.mean", "outer.max", "volume", "order: mean.in/out vol", "V0", "rigid", "time(s)", "W (ms)");
    for (size_t k = 0; k < rows.size(); ++k) {
        const Comparison& c = rows[k];
        std::printf("  %6d %6.3f %10.2e %10.2e %10.2e %10.2e %10.2e", c.nodes, c.h, c.inner.mean, c.inner.max, c.outer.mean, c.outer.max,
                    c.volume);
        if (k == 0) {
            std::printf(" %22s", "");
        } else {
            const Comparison& p = rows[k - 1];
            std::printf("       %5.2f %5.2f %5.2f", order(p.inner.mean, c.inner.mean, p.h, c.h),
                        order(p.outer.mean, c.outer.mean, p.h, c.h), order(p.volume, c.volume, p.h, c.h));
        }
        std::printf(" %9.2e %8.1e %7.2f %9.0f\n", c.restVolume, c.rigid, c.seconds, c.complianceMs);
    }
}

// What the refinements must show: each error's observed order from one refinement to the next at
// least minOrder (the mean radial errors and the volume growth's) or minMaxOrder (the largest
// nodal errors), and on the finest mesh the means within finestMean, the largest within
// finestMax, the volume growth within finestVolume.
struct Expectation {
    double minOrder, minMaxOrder, finestMean, finestMax, finestVolume;
};
void expectConvergence(const std::vector<Comparison>& rows, const Expectation& e, const std::string& what) {
    for (size_t k = 1; k < rows.size(); ++k) {
        const Comparison &p = rows[k - 1], &c = rows[k];
        const std::string at = what + ", refinement " + std::to_string(k + 1);
        EXPECT_GE(order(p.inner.mean, c.inner.mean, p.h, c.h), e.minOrder) << at << ": inner wall, mean";
        EXPECT_GE(order(p.outer.mean, c.outer.mean, p.h, c.h), e.minOrder) << at << ": outer wall, mean";
        EXPECT_GE(order(p.volume, c.volume, p.h, c.h), e.minOrder) << at << ": volume growth";
        EXPECT_GE(order(p.inner.max, c.inner.max, p.h, c.h), e.minMaxOrder) << at << ": inner wall, max";
        EXPECT_GE(order(p.outer.max, c.outer.max, p.h, c.h), e.minMaxOrder) << at << ": outer wall, max";
    }
    const Comparison& f = rows.back();
    EXPECT_LT(std::abs(f.inner.mean), e.finestMean) << what;
    EXPECT_LT(std::abs(f.outer.mean), e.finestMean) << what;
    EXPECT_LT(f.inner.max, e.finestMax) << what;
    EXPECT_LT(f.outer.max, e.finestMax) << what;
    EXPECT_LT(std::abs(f.volume), e.finestVolume) << what;
}

// Lamé's radial displacements (mm) under kPressure.
double lameSphere(double r, double nu) {
    const double a3 = std::pow(kInner, 3), b3 = std::pow(kOuter, 3);
    return kPressure * a3 / (kYoung * (b3 - a3)) * ((1 - 2 * nu) * r + (1 + nu) * b3 / (2 * r * r));
}
double lameCylinder(double r, double nu) {
    const double a2 = kInner * kInner, b2 = kOuter * kOuter;
    return (1 + nu) * kPressure * a2 / (kYoung * (b2 - a2)) * ((1 - 2 * nu) * r + b2 / r);
}

}  // namespace

TEST(PressureLameValidation, MeshesAreConformingAndPositive) {
    for (int n : {4, 8, 12}) checkVessel(makeSphere(n, n));
    for (int nt : {32, 64, 128}) checkVessel(makeCylinder(nt, nt / 4, 2));
}

// Reference: Lamé's hollow sphere (above), a = 10, b = 20 mm, E = 100 kPa, p = 1e-3 kPa, nu = 0.3
// and 0.45; cube-spheres with n = 4, 8, 12 cells along a cube face's edge and n layers (h = a pi /
// 2n at the inner wall). Linear tetrahedra converge at order 2 in displacement on this smooth
// solution. nu = 0.3: the means and the volume growth show 1.85-1.94, the largest nodal errors
// (at the cube's corners and next to them, where the cells are most distorted) 1.4-1.65.
// nu = 0.45: nearer incompressibility linear tetrahedra are stiffer, the more so on coarse meshes
// and distorted cells: means and volume 1.55-1.8, rising with refinement, the largest 1.0-1.45.
// All errors negative (too stiff). The volume growth's error is the wall's plus the polyhedral
// cavity's smaller volume (V0 column, also second order).
TEST(PressureLameValidation, SphereConvergesToLame) {
    for (double nu : {0.3, 0.45}) {
        auto u = [nu](double r) { return lameSphere(r, nu); };
        std::vector<Comparison> rows;
        for (int n : {4, 8, 12}) rows.push_back(compare(makeSphere(n, n), nu, u, "sphere-" + std::to_string(n)));
        printTable("Hollow sphere a = 10, b = 20 mm, nu = " + formatValue(nu) +
                       ", p = 1e-3 kPa, against Lame (relative errors; h = a pi / 2n)",
                   rows);
        // Orders (means and volume, largest), finest mesh: means, largest, volume.
        const Expectation expected = nu == 0.3 ? Expectation{1.6, 1.2, 0.02, 0.06, 0.03} : Expectation{1.4, 0.8, 0.03, 0.15, 0.04};
        expectConvergence(rows, expected, "sphere, nu = " + formatValue(nu));
    }
}

// Reference: Lamé's thick-walled cylinder in plane strain (above), same a, b, E, p, nu = 0.3 and
// 0.45; nt = 32, 64, 128 nodes around, nt / 4 layers, two node layers dz = h apart along z
// (h = 2 pi a / nt). Observed orders 1.95-2.0 (nu = 0.3) and 1.8-1.97 (nu = 0.45), the largest
// nodal errors' alike: no distorted cells here.
TEST(PressureLameValidation, CylinderConvergesToLamePlaneStrain) {
    for (double nu : {0.3, 0.45}) {
        auto u = [nu](double r) { return lameCylinder(r, nu); };
        std::vector<Comparison> rows;
        for (int nt : {32, 64, 128}) rows.push_back(compare(makeCylinder(nt, nt / 4, 2), nu, u, "cylinder-" + std::to_string(nt)));
        printTable("Thick cylinder a = 10, b = 20 mm, plane strain, nu = " + formatValue(nu) +
                       ", p = 1e-3 kPa, against Lame (relative errors; h = 2 pi a / nt)",
                   rows);
        expectConvergence(rows, {1.7, 1.6, 0.003, 0.005, 0.003}, "cylinder, nu = " + formatValue(nu));
    }
}
