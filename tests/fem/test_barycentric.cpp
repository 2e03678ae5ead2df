// BarycentricEmbedding: binding at rest (inside, on shared faces, nearest tetrahedron outside,
// far-point error), exact affine motion (also extrapolated points), the row mapping against the
// finite difference of (row . mapped points), and the binding speed on a 4200-tet mesh.
#include "fem/BarycentricEmbedding.h"
#include "fem/BoxMesh.h"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

namespace soro::fem::test {
namespace {

const Vec3 kBox(30, 20, 10);

TetMesh boxMesh() { return makeBoxMesh(kBox, 3, 2, 2); }

Vec3 randomPointIn(const Vec3& lo, const Vec3& hi, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(0, 1);
    return lo + (hi - lo).cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
}

// Distance from p to the box [0, kBox]: the union of the box mesh's tetrahedra.
double distanceToBoxMesh(const Vec3& p) { return (-p).cwiseMax(p - kBox).cwiseMax(0.0).norm(); }

Eigen::VectorXd affine(const std::vector<Vec3>& X, const Mat3& A, const Vec3& b) {
    Eigen::VectorXd x(3 * X.size());
    for (std::size_t i = 0; i < X.size(); ++i) x.segment<3>(3 * i) = A * X[i] + b;
    return x;
}

TEST(BarycentricEmbedding, WeightsReproduceRestPoints) {
    const TetMesh mesh = boxMesh();
    std::mt19937 rng(1);
    std::vector<Vec3> points;
    for (int i = 0; i < 200; ++i) points.push_back(randomPointIn(Vec3::Zero(), kBox, rng));
    const BarycentricEmbedding emb(mesh.points, mesh.tetrahedra, points, 0);
    ASSERT_EQ(emb.getNumPoints(), 200);
    std::vector<Vec3> mapped;
    Eigen::VectorXd X(3 * mesh.points.size());
    for (std::size_t i = 0; i < mesh.points.size(); ++i) X.segment<3>(3 * i) = mesh.points[i];
    emb.mapPositions(X, mapped);
    for (int i = 0; i < 200; ++i) {
        EXPECT_NEAR(emb.getWeights(i).sum(), 1, 1e-14);
        EXPECT_GE(emb.getWeights(i).minCoeff(), -1e-12);
        EXPECT_EQ(emb.getDistance(i), 0);
        EXPECT_LT((mapped[i] - points[i]).norm(), 1e-12);
        EXPECT_EQ(emb.getTetrahedron(i), mesh.tetrahedra[emb.getTetrahedronIndex(i)]);
    }
}

TEST(BarycentricEmbedding, AffineMotionIsMappedExactlyAlsoOutside) {
    const TetMesh mesh = boxMesh();
    std::mt19937 rng(2);
    std::vector<Vec3> points;
    // Inside, and up to 3 mm outside (extrapolated).
    for (int i = 0; i < 100; ++i) points.push_back(randomPointIn(Vec3::Zero(), kBox, rng));
    for (int i = 0; i < 100; ++i) points.push_back(randomPointIn(Vec3::Constant(-2), kBox + Vec3::Constant(2), rng));
    const BarycentricEmbedding emb(mesh.points, mesh.tetrahedra, points, 3.5);
    int outside = 0;
    for (int i = 0; i < emb.getNumPoints(); ++i) {
        EXPECT_NEAR(emb.getWeights(i).sum(), 1, 1e-14);
        EXPECT_NEAR(emb.getDistance(i), distanceToBoxMesh(points[i]), 1e-12) << "point " << i;
        if (emb.getDistance(i) > 0) {
            ++outside;
            EXPECT_LT(emb.getWeights(i).minCoeff(), 0);
        }
    }
    EXPECT_GT(outside, 30);
    Mat3 A;
    A << 1.2, 0.3, -0.1, 0.05, 0.8, 0.4, -0.2, 0.1, 1.1;
    const Vec3 b(5, -3, 7);
    std::vector<Vec3> mapped;
    emb.mapPositions(affine(mesh.points, A, b), mapped);
    for (int i = 0; i < emb.getNumPoints(); ++i)
        EXPECT_LT((mapped[i] - (A * points[i] + b)).norm(), 1e-12 * 50) << "point " << i;
}

TEST(BarycentricEmbedding, RowMappingIsTheDerivativeOfTheMappedRow) {
    const TetMesh mesh = boxMesh();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Vec3> points;
    for (int i = 0; i < 6; ++i) points.push_back(randomPointIn(Vec3::Constant(-1), kBox + Vec3::Constant(1), rng));
    points.push_back(points[0]);  // two points on the same nodes: their terms add up
    const BarycentricEmbedding emb(mesh.points, mesh.tetrahedra, points, 2);
    const int m = emb.getNumPoints(), n = emb.getNumParentNodes();
    Eigen::MatrixXd rows(3, 3 * m);
    for (Eigen::Index r = 0; r < rows.rows(); ++r)
        for (Eigen::Index c = 0; c < rows.cols(); ++c) rows(r, c) = u(rng);
    rows(1, 4) = 0;  // zero entries are skipped, not lost
    Eigen::MatrixXd onParent = Eigen::MatrixXd::Constant(3, 3 * n, 0.5);
    emb.addTransposedRows(rows, onParent);
    onParent.array() -= 0.5;  // added into
    const Eigen::MatrixXd sparse = emb.calcTransposedRows(rows).toDense();
    EXPECT_LT((sparse - onParent).cwiseAbs().maxCoeff(), 1e-14);
    // Central differences of g_r(x) = rows_r . p(x) at a random deformed state.
    Eigen::VectorXd x(3 * n);
    for (int k = 0; k < n; ++k) x.segment<3>(3 * k) = mesh.points[k] + Vec3(u(rng), u(rng), u(rng));
    const auto g = [&](const Eigen::VectorXd& xs) {
        std::vector<Vec3> p;
        emb.mapPositions(xs, p);
        Eigen::VectorXd flat(3 * m);
        for (int i = 0; i < m; ++i) flat.segment<3>(3 * i) = p[i];
        return Eigen::VectorXd(rows * flat);
    };
    const double h = 1e-4;
    Eigen::MatrixXd fd(3, 3 * n);
    for (int j = 0; j < 3 * n; ++j) {
        Eigen::VectorXd xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        fd.col(j) = (g(xp) - g(xm)) / (2 * h);
    }
    EXPECT_LT((fd - onParent).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_GT(onParent.cwiseAbs().maxCoeff(), 0.1);
}

TEST(BarycentricEmbedding, OutsidePointUsesTheNearestTetrahedron) {
    // Two separate tetrahedra; the point is 1 mm above the slanted face of the first and 2 mm
    // beside the second (whose nearest feature is a vertex).
    const std::vector<Vec3> nodes = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1},
                                     {10, 0, 0}, {11, 0, 0}, {10, 1, 0}, {10, 0, 1}};
    const std::vector<Tet> tets = {{4, 5, 6, 7}, {0, 1, 2, 3}};
    const Vec3 n = Vec3(1, 1, 1).normalized();
    const Vec3 nearFirst = Vec3::Constant(1.0 / 3) + 1.0 * n;  // above the centroid of face (1,2,3)
    const Vec3 nearSecond(8, 0, 0);                            // 2 mm from node 4
    const auto nearest = BarycentricEmbedding::OutsideRule::NearestTetrahedron;
    const BarycentricEmbedding emb(nodes, tets, {nearFirst, nearSecond}, 5, nearest);
    EXPECT_EQ(emb.getTetrahedronIndex(0), 1);
    EXPECT_NEAR(emb.getDistance(0), 1, 1e-14);
    EXPECT_EQ(emb.getTetrahedronIndex(1), 0);
    EXPECT_NEAR(emb.getDistance(1), 2, 1e-14);
    EXPECT_NEAR(emb.getWeights(0).sum(), 1, 1e-14);
    EXPECT_LT(emb.getWeights(0)[0], 0);  // extrapolated beyond the face opposite node 0
    // Box mesh: random outside points; the nearest-tetrahedron distance is the distance to the box.
    const TetMesh mesh = boxMesh();
    std::mt19937 rng(4);
    std::vector<Vec3> points;
    for (int i = 0; i < 300; ++i) points.push_back(randomPointIn(Vec3::Constant(-8), kBox + Vec3::Constant(8), rng));
    const BarycentricEmbedding box(mesh.points, mesh.tetrahedra, points, 20, nearest);
    for (int i = 0; i < box.getNumPoints(); ++i)
        EXPECT_NEAR(box.getDistance(i), distanceToBoxMesh(points[i]), 1e-12) << "point " << i;
}

TEST(BarycentricEmbedding, OutsidePointUsesTheNearestCentroidLikeSofa) {
    // A large tetrahedron and a small one beside it. The point is 0.58 mm outside the slanted face
    // x + y + z = 10 of the large one (its projection falls inside the face), 3 mm from the small
    // one, but nearer the small one's centroid (squared distances 12.2 against 47.3 mm^2): SOFA's
    // rule binds it to the small one.
    const std::vector<Vec3> nodes = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10},
                                     {12, 0, 0}, {13, 0, 0}, {12, 1, 0}, {12, 0, 1}};
    const std::vector<Tet> tets = {{0, 1, 2, 3}, {4, 5, 6, 7}};
    const Vec3 p(9, 1.5, 0.5);
    const double toLargeFace = (p.sum() - 10) / std::sqrt(3.0);
    const BarycentricEmbedding sofa(nodes, tets, {p}, 5);  // NearestCentroid is the default
    EXPECT_EQ(sofa.getTetrahedronIndex(0), 1);
    EXPECT_NEAR(sofa.getDistance(0), toLargeFace, 1e-14);  // the distance to the mesh, whatever the rule
    const BarycentricEmbedding nearest(nodes, tets, {p}, 5, BarycentricEmbedding::OutsideRule::NearestTetrahedron);
    EXPECT_EQ(nearest.getTetrahedronIndex(0), 0);
    // Both reproduce the point at rest and follow affine motions (extrapolated weights).
    Mat3 A;
    A << 1.1, 0.2, 0, -0.1, 0.9, 0.3, 0, 0.2, 1.2;
    const Vec3 b(1, -2, 3);
    const Eigen::VectorXd x = affine(nodes, A, b);
    for (const BarycentricEmbedding* e : {&sofa, &nearest}) {
        EXPECT_NEAR(e->getWeights(0).sum(), 1, 1e-14);
        EXPECT_LT((e->mapPoint(0, affine(nodes, Mat3::Identity(), Vec3::Zero())) - p).norm(), 1e-12);
        EXPECT_LT((e->mapPoint(0, x) - (A * p + b)).norm(), 1e-12);
    }
    // Inside points do not depend on the rule; too far is an error under both.
    EXPECT_EQ(BarycentricEmbedding(nodes, tets, {{1, 1, 1}}, 0).getTetrahedronIndex(0), 0);
    EXPECT_THROW(BarycentricEmbedding(nodes, tets, {p}, 0.3), EmbeddingError);
}

TEST(BarycentricEmbedding, FarPointNamesPointAndDistance) {
    const TetMesh mesh = boxMesh();
    const std::vector<Vec3> points = {{1, 1, 1}, {29, 19, 9}, {0, 97, 45}};
    try {
        BarycentricEmbedding(mesh.points, mesh.tetrahedra, points, 5);
        FAIL() << "no EmbeddingError";
    } catch (const EmbeddingError& e) {
        const double d = std::sqrt(77.0 * 77 + 35 * 35);
        std::ostringstream expected;
        expected << "point 2 (0 97 45) is " << d << " mm from the mesh (maxDistance 5 mm)";
        EXPECT_EQ(std::string(e.what()), expected.str());
        EXPECT_EQ(e.getPoint(), 2);
        EXPECT_NEAR(e.getDistance(), d, 1e-12);
        EXPECT_EQ(e.getPosition(), Vec3(0, 97, 45));
    }
    // It is an std::invalid_argument; a point within maxDistance binds.
    EXPECT_THROW(BarycentricEmbedding(mesh.points, mesh.tetrahedra, {{-2, 5, 5}}, 1.5), std::invalid_argument);
    EXPECT_NO_THROW(BarycentricEmbedding(mesh.points, mesh.tetrahedra, {{-2, 5, 5}}, 2.001));
}

TEST(BarycentricEmbedding, PointsOnSharedFacesEdgesAndNodesAreInside) {
    // Two tetrahedra sharing the face (1, 2, 3).
    const std::vector<Vec3> nodes = {{0, 0, 0}, {3, 0, 0}, {0, 3, 0}, {0, 0, 3}, {3, 3, 3}};
    const std::vector<Tet> tets = {{0, 1, 2, 3}, {4, 1, 3, 2}};
    const Vec3 onFace = (nodes[1] + nodes[2] + nodes[3]) / 3;
    const Vec3 onEdge = 0.25 * nodes[1] + 0.75 * nodes[2];
    const BarycentricEmbedding emb(nodes, tets, {onFace, onEdge, nodes[3]}, 0);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(emb.getDistance(i), 0);
        EXPECT_GE(emb.getWeights(i).minCoeff(), -1e-12);
    }
    Mat3 A;
    A << 0.9, 0.2, 0, -0.3, 1.1, 0.1, 0.2, 0, 1.3;
    const Vec3 b(1, 2, 3);
    const Eigen::VectorXd x = affine(nodes, A, b);
    EXPECT_LT((emb.mapPoint(0, x) - (A * onFace + b)).norm(), 1e-13);
    EXPECT_LT((emb.mapPoint(1, x) - (A * onEdge + b)).norm(), 1e-13);
    EXPECT_LT((emb.mapPoint(2, x) - (A * nodes[3] + b)).norm(), 1e-13);
    // Grid planes of the box mesh are shared faces too.
    const TetMesh mesh = boxMesh();
    const BarycentricEmbedding box(mesh.points, mesh.tetrahedra, {{10, 5, 5}, {10, 10, 5}, {20, 10, 10}}, 0);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(box.getDistance(i), 0);
}

TEST(BarycentricEmbedding, RejectsBadInput) {
    const TetMesh mesh = boxMesh();
    const std::vector<Vec3> p = {{1, 1, 1}};
    EXPECT_THROW(BarycentricEmbedding(mesh.points, {{0, 1, 2, 999}}, p, 1), std::invalid_argument);
    EXPECT_THROW(BarycentricEmbedding(mesh.points, {{0, 1, 2, 2}}, p, 1), std::invalid_argument);
    EXPECT_THROW(BarycentricEmbedding(mesh.points, {}, p, 1), std::invalid_argument);
    EXPECT_THROW(BarycentricEmbedding(mesh.points, mesh.tetrahedra, p, -1), std::invalid_argument);
    const BarycentricEmbedding emb(mesh.points, mesh.tetrahedra, p, 1);
    EXPECT_THROW(emb.mapPoint(0, Eigen::VectorXd::Zero(5)), std::invalid_argument);
    Eigen::MatrixXd parent(1, 3 * emb.getNumParentNodes());
    EXPECT_THROW(emb.addTransposedRows(Eigen::MatrixXd::Zero(1, 6), parent), std::invalid_argument);
}

TEST(BarycentricEmbedding, BindsAThousandPointsOfABoxLikeTheDiamondMesh) {
    // 10 x 10 x 7 hexahedra = 4200 tetrahedra (the Diamond mesh has 4147), points inside and up to
    // 2 mm outside: each one reproduced by its weights at rest, at the box's analytic distance.
    // (The time this takes is measured by fem_bench's Bind/1000 benchmark.)
    const Vec3 size(100, 100, 70);
    const TetMesh mesh = makeBoxMesh(size, 10, 10, 7);
    std::mt19937 rng(6);
    std::vector<Vec3> points;
    for (int i = 0; i < 1000; ++i) points.push_back(randomPointIn(Vec3::Constant(-2), size + Vec3::Constant(2), rng));
    const BarycentricEmbedding emb(mesh.points, mesh.tetrahedra, points, 4);
    ASSERT_EQ(emb.getNumPoints(), 1000);
    Eigen::VectorXd rest(3 * mesh.points.size());
    for (size_t n = 0; n < mesh.points.size(); ++n) rest.segment<3>(3 * n) = mesh.points[n];
    for (int i = 0; i < 1000; ++i) {
        EXPECT_LT((emb.mapPoint(i, rest) - points[i]).norm(), 1e-9) << i;
        const double outside = (-points[i]).cwiseMax(points[i] - size).cwiseMax(0.0).norm();
        EXPECT_NEAR(emb.getDistance(i), outside, 1e-9) << i;
    }
}

}  // namespace
}  // namespace soro::fem::test
