// The volume of a closed triangulated cavity, its gradient and its Hessian (fem/CavityVolume.h)
// against exact volumes (a cube, a tetrahedron), the sphere's 4/3 pi R^3 as the mesh is refined,
// identities every closed-surface volume obeys (independent of the origin and of rotations,
// homogeneous of degree 3: x . dV/dx = 3 V) and central finite differences.
#include "fem/CavityVolume.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <map>
#include <random>

namespace soro::fem {
namespace {

struct Surface {
    std::vector<Triangle> triangles;
    Eigen::VectorXd x;
};

// The icosahedron subdivided `levels` times, its nodes projected onto the sphere of radius R,
// triangles counter-clockwise seen from outside.
Surface makeSphere(double R, int levels) {
    const double p = (1 + std::sqrt(5.0)) / 2;
    std::vector<Eigen::Vector3d> v = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
                                      {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
    std::vector<Triangle> t = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                               {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                               {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    for (auto& n : v) n.normalize();
    for (int level = 0; level < levels; ++level) {
        std::map<std::pair<int, int>, int> middle;
        auto mid = [&](int a, int b) {
            const auto key = std::minmax(a, b);
            auto it = middle.find(key);
            if (it != middle.end()) return it->second;
            v.push_back((v[a] + v[b]).normalized());
            return middle[key] = static_cast<int>(v.size()) - 1;
        };
        std::vector<Triangle> finer;
        for (const Triangle& f : t) {
            const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
            finer.insert(finer.end(), {{f[0], ab, ca}, {f[1], bc, ab}, {f[2], ca, bc}, {ab, bc, ca}});
        }
        t = std::move(finer);
    }
    Surface s{t, Eigen::VectorXd(3 * v.size())};
    for (size_t i = 0; i < v.size(); ++i) s.x.segment<3>(3 * i) = R * v[i];
    return s;
}

// The unit cube [0, s]^3, two triangles per face, outward.
Surface makeCube(double s) {
    Surface c;
    c.x.resize(24);
    for (int i = 0; i < 8; ++i) c.x.segment<3>(3 * i) = s * Eigen::Vector3d(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    // faces as quads (counter-clockwise from outside), split along a diagonal
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
        c.triangles.push_back({q[0], q[1], q[2]});
        c.triangles.push_back({q[0], q[2], q[3]});
    }
    return c;
}

TEST(CavityVolume, IsExactForACubeAndATetrahedronWhereverTheOriginIs) {
    Surface cube = makeCube(3.0);
    EXPECT_NEAR(calcCavityVolume(cube.triangles, cube.x), 27.0, 1e-12);
    for (int i = 0; i < 8; ++i) cube.x.segment<3>(3 * i) += Eigen::Vector3d(-40, 17, 250);
    EXPECT_NEAR(calcCavityVolume(cube.triangles, cube.x), 27.0, 1e-9);

    // The tetrahedron (0, e1, e2, e3) has volume 1/6.
    const std::vector<Triangle> tet = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    Eigen::VectorXd x(12);
    x << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
    EXPECT_NEAR(calcCavityVolume(tet, x), 1.0 / 6.0, 1e-15);
    EXPECT_TRUE(checkClosedSurface(tet).closed && checkClosedSurface(tet).consistent);
}

TEST(CavityVolume, ConvergesToTheSpheresVolumeAtSecondOrder) {
    // Inscribed polyhedra: the error falls 4x per subdivision once in the asymptotic range (it is
    // O(h^2)); the first subdivisions of the icosahedron are not yet there (3.74x from level 1 to 2).
    const double R = 10, exact = 4.0 / 3.0 * M_PI * R * R * R;
    double previous = 0;
    for (int level = 1; level <= 5; ++level) {
        const Surface s = makeSphere(R, level);
        const double error = exact - calcCavityVolume(s.triangles, s.x);
        EXPECT_GT(error, 0);  // inscribed: smaller than the sphere
        if (level > 2) EXPECT_NEAR(previous / error, 4.0, 0.1) << "level " << level;
        previous = error;
    }
    EXPECT_LT(previous / exact, 1e-3);
}

TEST(CavityVolume, GradientAndHessianMatchCentralDifferences) {
    // A sphere with randomly moved nodes (no symmetry to hide a wrong term).
    Surface s = makeSphere(5, 1);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(-0.5, 0.5);
    for (Eigen::Index i = 0; i < s.x.size(); ++i) s.x[i] += jitter(rng);
    const Eigen::VectorXd g = calcCavityVolumeGradient(s.triangles, s.x);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(s.x.size(), s.x.size());
    addCavityVolumeHessian(s.triangles, s.x, 1.0, H);
    // V is a cubic polynomial of x: central differences of V have an error h^2 V'''/6 (1e-12 here)
    // and those of the quadratic gradient none but round-off.
    const double h = 1e-5;
    Eigen::VectorXd gFD(s.x.size());
    Eigen::MatrixXd HFD(s.x.size(), s.x.size());
    for (Eigen::Index j = 0; j < s.x.size(); ++j) {
        Eigen::VectorXd xp = s.x, xm = s.x;
        xp[j] += h;
        xm[j] -= h;
        gFD[j] = (calcCavityVolume(s.triangles, xp) - calcCavityVolume(s.triangles, xm)) / (2 * h);
        HFD.col(j) = (calcCavityVolumeGradient(s.triangles, xp) - calcCavityVolumeGradient(s.triangles, xm)) / (2 * h);
    }
    EXPECT_LT((g - gFD).cwiseAbs().maxCoeff() / g.cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT((H - HFD).cwiseAbs().maxCoeff() / H.cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-14 * H.cwiseAbs().maxCoeff());
}

TEST(CavityVolume, ObeysTheIdentitiesOfAClosedSurfacesVolume) {
    Surface s = makeSphere(8, 2);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> jitter(-1, 1);
    for (Eigen::Index i = 0; i < s.x.size(); ++i) s.x[i] += jitter(rng);
    const double V = calcCavityVolume(s.triangles, s.x);
    const Eigen::VectorXd g = calcCavityVolumeGradient(s.triangles, s.x);
    const Eigen::Index n = s.x.size() / 3;
    Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
    for (Eigen::Index i = 0; i < n; ++i) {
        force += g.segment<3>(3 * i);
        moment += s.x.segment<3>(3 * i).cross(g.segment<3>(3 * i));
    }
    const double scale = g.cwiseAbs().maxCoeff();
    // A uniform pressure has no resultant and no moment on a closed surface (V does not change
    // under translations and rotations), and x . dV/dx = 3 V (V is homogeneous of degree 3).
    EXPECT_LT(force.norm(), 1e-12 * scale * n);
    EXPECT_LT(moment.norm(), 1e-12 * scale * n * 8);
    EXPECT_NEAR(s.x.dot(g), 3 * V, 1e-12 * V);
    // The Hessian: H x = 2 dV/dx (the gradient is homogeneous of degree 2).
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(s.x.size(), s.x.size());
    addCavityVolumeHessian(s.triangles, s.x, 1.0, H);
    EXPECT_LT((H * s.x - 2 * g).cwiseAbs().maxCoeff(), 1e-12 * scale);
}

TEST(CavityVolume, OpenOrInconsistentSurfacesAreNamed) {
    Surface s = makeSphere(1, 1);
    EXPECT_TRUE(checkClosedSurface(s.triangles).closed && checkClosedSurface(s.triangles).consistent);
    EXPECT_TRUE(checkClosedSurface(s.triangles).describe.empty());

    // Inward normals give the volume's opposite.
    std::vector<Triangle> inward = s.triangles;
    for (Triangle& t : inward) std::swap(t[1], t[2]);
    EXPECT_NEAR(calcCavityVolume(inward, s.x), -calcCavityVolume(s.triangles, s.x), 1e-12);

    // One triangle flipped: its three edges are traversed twice the same way.
    std::vector<Triangle> flipped = s.triangles;
    std::swap(flipped[5][1], flipped[5][2]);
    const SurfaceCheck f = checkClosedSurface(flipped);
    EXPECT_TRUE(f.closed);
    EXPECT_FALSE(f.consistent);
    EXPECT_EQ(f.inconsistentEdges, 3);  // its 3 edges, each traversed twice the same way
    EXPECT_NE(f.describe.find("orientations disagree"), std::string::npos) << f.describe;

    // One triangle removed: a hole of three open edges.
    std::vector<Triangle> holed = s.triangles;
    holed.erase(holed.begin() + 3);
    const SurfaceCheck o = checkClosedSurface(holed);
    EXPECT_FALSE(o.closed);
    EXPECT_EQ(o.openEdges, 3);
    EXPECT_NE(o.describe.find("3 open edges"), std::string::npos) << o.describe;

    // A repeated node.
    std::vector<Triangle> degenerate = s.triangles;
    degenerate.push_back({0, 0, 1});
    EXPECT_EQ(checkClosedSurface(degenerate).degenerateTriangles, 1);
}

}  // namespace
}  // namespace soro::fem
