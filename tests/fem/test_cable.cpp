// CableGeometry: length by hand, the row H = -dL/dp against central differences of L (via points,
// with and without a pull point), the zero-length segment errors, and the cable row carried to the
// mesh by a BarycentricEmbedding against the finite difference of L(p(x)).
#include "fem/BarycentricEmbedding.h"
#include "fem/BoxMesh.h"
#include "fem/CableGeometry.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

namespace soro::fem::test {
namespace {

bool contains(const char* text, const char* part) { return std::string(text).find(part) != std::string::npos; }

// Central differences of L with respect to the points (3(k+1)), returned as -dL/dp.
Eigen::VectorXd rowByFiniteDifferences(const CableGeometry& cable, std::vector<Vec3> points, double h) {
    Eigen::VectorXd row(3 * points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double p0 = points[i][c];
            points[i][c] = p0 + h;
            const double Lp = cable.calcLength(points);
            points[i][c] = p0 - h;
            const double Lm = cable.calcLength(points);
            points[i][c] = p0;
            row[3 * i + c] = -(Lp - Lm) / (2 * h);
        }
    return row;
}

std::vector<Vec3> zigzag(int count, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-3, 3);
    std::vector<Vec3> p;
    for (int i = 0; i < count; ++i) p.push_back(Vec3(u(rng), u(rng), 10.0 * i + u(rng)));
    return p;
}

TEST(CableGeometry, LengthByHand) {
    const std::vector<Vec3> p = {{0, 0, 0}, {3, 4, 0}, {3, 4, 12}};
    EXPECT_DOUBLE_EQ(CableGeometry(std::nullopt, 3).calcLength(p), 5 + 12);
    const CableGeometry pulled(Vec3(0, 0, -2), 3);
    EXPECT_DOUBLE_EQ(pulled.calcLength(p), 2 + 5 + 12);
    EXPECT_DOUBLE_EQ(CableGeometry(Vec3(6, 8, 0), 1).calcLength({{0, 0, 0}}), 10);
    // Shortening: moving the anchored end towards the pull point pulls the cable.
    EXPECT_DOUBLE_EQ(pulled.calcShortening(19, {{0, 0, 0}, {3, 4, 0}, {3, 4, 10}}), 2);
}

TEST(CableGeometry, RowIsMinusTheLengthGradient) {
    std::mt19937 rng(11);
    for (const bool withPullPoint : {false, true})
        for (const int count : {1, 2, 5, 12}) {
            if (!withPullPoint && count < 2) continue;
            const std::vector<Vec3> p = zigzag(count, rng);
            const CableGeometry cable(withPullPoint ? std::optional<Vec3>(Vec3(1, -2, -15)) : std::nullopt, count);
            Eigen::VectorXd row(3 * count);
            cable.calcRow(p, row);
            const Eigen::VectorXd fd = rowByFiniteDifferences(cable, p, 1e-5);
            const double scale = row.cwiseAbs().maxCoeff();
            EXPECT_LT((row - fd).cwiseAbs().maxCoeff(), 1e-8 * scale)
                << count << " points, pull point " << withPullPoint;
            // A rigid translation of every point leaves L unchanged only without a pull point.
            const Vec3 sum = row.reshaped(3, count).rowwise().sum();
            if (!withPullPoint) EXPECT_LT(sum.norm(), 1e-14);
        }
}

TEST(CableGeometry, ZeroLengthSegmentIsNamed) {
    const CableGeometry pulled(Vec3(1, 2, 3), 2);
    Eigen::VectorXd row(6);
    try {
        pulled.calcRow({{1, 2, 3}, {0, 0, 0}}, row);
        FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_TRUE(contains(e.what(), "the pull point coincides with point 0")) << e.what();
    }
    const CableGeometry cable(std::nullopt, 5);
    try {
        cable.calcLength({{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {0, 0, 2}, {0, 0, 3}});
        FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_TRUE(contains(e.what(), "points 2 and 3 coincide")) << e.what();
    }
    EXPECT_THROW(CableGeometry(std::nullopt, 1), std::invalid_argument);
    EXPECT_THROW(CableGeometry(Vec3(0, 0, 0), 0), std::invalid_argument);
    EXPECT_THROW(cable.calcLength({{0, 0, 0}}), std::invalid_argument);
    EXPECT_THROW(cable.calcRow({{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {0, 0, 3}, {0, 0, 4}}, row), std::invalid_argument);
}

TEST(CableGeometry, RowOnTheMeshIsTheDerivativeOfTheLength) {
    // A cable through a box mesh, pulled from below; H on the nodes = (H on the points) J.
    const TetMesh mesh = makeBoxMesh(Vec3(20, 20, 40), 2, 2, 4);
    const std::vector<Vec3> rest = {{10, 10, 0}, {12, 10, 15}, {14, 10, 30}, {15, 11, 39}};
    const BarycentricEmbedding emb(mesh.points, mesh.tetrahedra, rest, 1);
    const CableGeometry cable(Vec3(10, 10, -20), 4);
    std::mt19937 rng(12);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    Eigen::VectorXd x(3 * mesh.points.size());
    for (std::size_t k = 0; k < mesh.points.size(); ++k) x.segment<3>(3 * k) = mesh.points[k] + Vec3(u(rng), u(rng), u(rng));
    std::vector<Vec3> p;
    emb.mapPositions(x, p);
    Eigen::VectorXd rowOnPoints(12);
    cable.calcRow(p, rowOnPoints);
    const Eigen::MatrixXd rowOnMesh = emb.calcTransposedRows(rowOnPoints.transpose()).toDense();
    const double h = 1e-5;
    double err = 0;
    for (Eigen::Index j = 0; j < x.size(); ++j) {
        Eigen::VectorXd xs = x;
        xs[j] = x[j] + h;
        emb.mapPositions(xs, p);
        const double Lp = cable.calcLength(p);
        xs[j] = x[j] - h;
        emb.mapPositions(xs, p);
        const double Lm = cable.calcLength(p);
        err = std::max(err, std::abs(rowOnMesh(0, j) + (Lp - Lm) / (2 * h)));
    }
    EXPECT_LT(err, 1e-8 * rowOnMesh.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace soro::fem::test
