// calcConvexHull against independent references: the analytic volume and area of the unit cube, the
// regular tetrahedron and the regular octahedron; the volume of a ball (approached from below by the
// hull of points on its sphere); invariance under rigid motions and the scaling of units; the
// degenerate inputs (a note, nothing printed); non-finite points; two threads at once.
#include "mesh/ConvexHull.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace soro::mesh {
namespace {

using Points = std::vector<Eigen::Vector3d>;

const double pi = 3.14159265358979323846;

::testing::AssertionResult hasSubstr(const std::string& text, const std::string& part) {
    if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

// calcConvexHull with stdout and stderr captured: Qhull must print nothing
ConvexHull calcQuietly(const Points& points) {
    ::testing::internal::CaptureStdout();
    ::testing::internal::CaptureStderr();
    const ConvexHull hull = calcConvexHull(points);
    const std::string out = ::testing::internal::GetCapturedStdout();
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(out, "") << "printed on stdout";
    EXPECT_EQ(err, "") << "printed on stderr";
    return hull;
}

// Expects the result of a degenerate input: zeros, the flag and a note containing `reason`
void expectDegenerate(const ConvexHull& hull, const std::string& reason) {
    EXPECT_TRUE(hull.degenerate);
    EXPECT_EQ(hull.volume, 0.0);
    EXPECT_EQ(hull.area, 0.0);
    EXPECT_EQ(hull.vertexCount, 0);
    EXPECT_EQ(hull.facetCount, 0);
    EXPECT_TRUE(hasSubstr(hull.note, reason));
}

// The 8 corners of the unit cube [0,1]^3
Points unitCubeCorners() {
    Points points;
    for (int i = 0; i < 8; ++i) points.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    return points;
}

// `count` points uniformly distributed on the sphere of radius r about `centre` (seeded)
Points spherePoints(int count, double r, const Eigen::Vector3d& centre, unsigned seed) {
    std::mt19937 random(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    Points points;
    while (static_cast<int>(points.size()) < count) {
        const Eigen::Vector3d direction(normal(random), normal(random), normal(random));
        if (direction.norm() < 1e-6) continue;
        points.push_back(centre + r * direction.normalized());
    }
    return points;
}

// `count` points of a seeded Gaussian cloud (standard deviations 10, 20 and 5 mm)
Points gaussianCloud(int count, unsigned seed) {
    std::mt19937 random(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    Points points;
    for (int i = 0; i < count; ++i) points.emplace_back(10 * normal(random), 20 * normal(random), 5 * normal(random));
    return points;
}

TEST(ConvexHull, UnitCubeWithInteriorPoints) {
    // Reference: volume 1, area 6; the interior points are not vertices
    Points points = unitCubeCorners();
    std::mt19937 random(7);
    std::uniform_real_distribution<double> inside(0.05, 0.95);
    for (int i = 0; i < 200; ++i) points.emplace_back(inside(random), inside(random), inside(random));
    const ConvexHull hull = calcQuietly(points);
    EXPECT_FALSE(hull.degenerate);
    EXPECT_EQ(hull.note, "");
    EXPECT_NEAR(hull.volume, 1.0, 1e-12);
    EXPECT_NEAR(hull.area, 6.0, 1e-12);
    EXPECT_EQ(hull.vertexCount, 8);
    EXPECT_EQ(hull.facetCount, 12);  // 6 squares, 2 triangles each (Qt)
}

TEST(ConvexHull, DuplicatedCornersAndFaceCentresAreNotVertices) {
    // Each corner twice, plus the centre of every face (coplanar with a facet): still the unit cube
    Points points = unitCubeCorners();
    const Points corners = points;
    points.insert(points.end(), corners.begin(), corners.end());
    for (int axis = 0; axis < 3; ++axis)
        for (double side : {0.0, 1.0}) {
            Eigen::Vector3d centre(0.5, 0.5, 0.5);
            centre(axis) = side;
            points.push_back(centre);
        }
    const ConvexHull hull = calcQuietly(points);
    EXPECT_FALSE(hull.degenerate);
    EXPECT_NEAR(hull.volume, 1.0, 1e-12);
    EXPECT_NEAR(hull.area, 6.0, 1e-12);
    EXPECT_EQ(hull.vertexCount, 8);
    EXPECT_EQ(hull.facetCount, 12);
}

TEST(ConvexHull, RegularTetrahedron) {
    // Alternate corners of a cube of side 2s: edge a = 2 sqrt(2) s; V = a^3 / (6 sqrt 2), A = sqrt(3) a^2
    const double s = 7.5;  // mm
    const Points points = {{s, s, s}, {s, -s, -s}, {-s, s, -s}, {-s, -s, s}};
    const double a = 2 * std::sqrt(2.0) * s;
    const ConvexHull hull = calcQuietly(points);
    EXPECT_FALSE(hull.degenerate);
    EXPECT_NEAR(hull.volume, a * a * a / (6 * std::sqrt(2.0)), 1e-12 * a * a * a);
    EXPECT_NEAR(hull.area, std::sqrt(3.0) * a * a, 1e-12 * a * a);
    EXPECT_EQ(hull.vertexCount, 4);
    EXPECT_EQ(hull.facetCount, 4);
}

TEST(ConvexHull, RegularOctahedron) {
    // |x| + |y| + |z| <= r: V = 4 r^3 / 3, 8 equilateral faces of edge r sqrt 2: A = 4 sqrt(3) r^2
    const double r = 3.0;
    const Points points = {{r, 0, 0}, {-r, 0, 0}, {0, r, 0}, {0, -r, 0}, {0, 0, r}, {0, 0, -r}, {0, 0, 0}};
    const ConvexHull hull = calcQuietly(points);
    EXPECT_NEAR(hull.volume, 4 * r * r * r / 3, 1e-12 * r * r * r);
    EXPECT_NEAR(hull.area, 4 * std::sqrt(3.0) * r * r, 1e-12 * r * r);
    EXPECT_EQ(hull.vertexCount, 6);
    EXPECT_EQ(hull.facetCount, 8);
}

TEST(ConvexHull, PointsOnASphereApproachTheBallFromBelow) {
    // Reference: the ball's volume 4/3 pi r^3 and the sphere's area 4 pi r^2, both upper bounds
    const double r = 40.0;  // mm
    const Points points = spherePoints(2000, r, {5, -3, 12}, 2024);
    const ConvexHull hull = calcQuietly(points);
    const double ballVolume = 4.0 / 3.0 * pi * r * r * r;
    const double sphereArea = 4 * pi * r * r;
    EXPECT_FALSE(hull.degenerate);
    EXPECT_LT(hull.volume, ballVolume);
    EXPECT_GT(hull.volume, 0.99 * ballVolume);
    EXPECT_LT(hull.area, sphereArea);
    EXPECT_GT(hull.area, 0.99 * sphereArea);
    // Every point of a sphere is a vertex; a closed triangulated surface has F = 2V - 4
    EXPECT_EQ(hull.vertexCount, 2000);
    EXPECT_EQ(hull.facetCount, 2 * hull.vertexCount - 4);

    // More points: closer to the ball
    const ConvexHull coarse = calcConvexHull(spherePoints(200, r, {5, -3, 12}, 2024));
    EXPECT_LT(coarse.volume, hull.volume);
}

TEST(ConvexHull, InvariantUnderRotationAndTranslation) {
    const Points points = gaussianCloud(500, 11);
    const ConvexHull reference = calcQuietly(points);
    ASSERT_FALSE(reference.degenerate);

    // p' = R p + t, R about a skew axis, t far from the origin (mm)
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.83, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
    const Eigen::Vector3d t(120, -35, 800);
    Points moved;
    for (const Eigen::Vector3d& p : points) moved.push_back(R * p + t);
    const ConvexHull hull = calcQuietly(moved);
    EXPECT_NEAR(hull.volume, reference.volume, 1e-10 * reference.volume);
    EXPECT_NEAR(hull.area, reference.area, 1e-10 * reference.area);
    EXPECT_EQ(hull.vertexCount, reference.vertexCount);
    EXPECT_EQ(hull.facetCount, reference.facetCount);

    // Units: the same points in cm (x 0.1) give the volume / 1000 and the area / 100
    Points centimetres;
    for (const Eigen::Vector3d& p : points) centimetres.push_back(0.1 * p);
    const ConvexHull scaled = calcQuietly(centimetres);
    EXPECT_NEAR(scaled.volume, reference.volume / 1000, 1e-10 * reference.volume / 1000);
    EXPECT_NEAR(scaled.area, reference.area / 100, 1e-10 * reference.area / 100);
}

TEST(ConvexHullDegenerate, CoplanarPoints) {
    // 57 points of the tilted plane x + 2y - z = 4
    Points points;
    for (int i = 0; i < 57; ++i) {
        const double x = (i % 8) * 1.5, y = (i / 8) * 0.75;
        points.emplace_back(x, y, x + 2 * y - 4);
    }
    expectDegenerate(calcQuietly(points), "the 57 points are coplanar (hull of dimension 2 < 3, Qhull QH6154)");
}

TEST(ConvexHullDegenerate, CollinearPoints) {
    Points points;
    for (int i = 0; i < 10; ++i) points.emplace_back(1 + 2 * i, -3 * i, 0.5 * i);
    expectDegenerate(calcQuietly(points), "the 10 points are collinear (hull of dimension 1 < 3");
}

TEST(ConvexHullDegenerate, FewerThanFourPoints) {
    expectDegenerate(calcQuietly({}), "only 0 points (a 3-D hull needs at least 4)");
    expectDegenerate(calcQuietly({{1, 2, 3}}), "only 1 point (a 3-D hull needs at least 4)");
    expectDegenerate(calcQuietly({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), "only 3 points (a 3-D hull needs at least 4)");
}

TEST(ConvexHullDegenerate, DuplicatePoints) {
    // Five copies of one point; then four points of which two are the same (3 distinct: coplanar)
    const Points same(5, Eigen::Vector3d(1.1, 2.2, 3.3));
    expectDegenerate(calcQuietly(same), "the 5 points coincide (hull of dimension 0 < 3");
    expectDegenerate(calcQuietly({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}}),
                     "the 4 points are coplanar (hull of dimension 2 < 3");
}

TEST(ConvexHullDegenerate, NearlyFlatPointsGiveTheirSmallVolumeAndQhullsWarning) {
    // A 1 m square whose fourth corner is lifted by h = 1e-7 mm: a tetrahedron of volume 1000^2 h / 6
    const double h = 1e-7;
    const ConvexHull hull = calcQuietly({{0, 0, 0}, {1000, 0, 0}, {0, 1000, 0}, {1000, 1000, h}});
    EXPECT_FALSE(hull.degenerate);
    EXPECT_NEAR(hull.volume, 1000.0 * 1000.0 * h / 6, 1e-6 * 1000.0 * 1000.0 * h / 6);
    EXPECT_EQ(hull.note, "the 4 points are nearly flat (Qhull QH7089: the initial hull is narrow)");

    // Lifted by 1e-16 of the extent: flat within Qhull's roundoff
    expectDegenerate(calcQuietly({{0, 0, 0}, {1000, 0, 0}, {0, 1000, 0}, {1000, 1000, 1e-13}}),
                     "the 4 points are coplanar (hull of dimension 2 < 3, Qhull QH6154)");
}

TEST(ConvexHull, NonFinitePointThrowsWithItsIndex) {
    Points points = unitCubeCorners();
    points[5].y() = std::numeric_limits<double>::quiet_NaN();
    points[6].z() = std::numeric_limits<double>::infinity();
    try {
        calcConvexHull(points);
        ADD_FAILURE() << "no std::invalid_argument";
    } catch (const std::invalid_argument& e) {
        EXPECT_TRUE(hasSubstr(e.what(), "point 5 (1 nan 1) is not finite"));
    }
    points[5].y() = 0;
    EXPECT_THROW(calcConvexHull(points), std::invalid_argument);  // the infinite point 6
}

TEST(ConvexHull, TwoThreadsAtOnceGiveTheSameVolumes) {
    // Each thread repeats its hulls (a regular and a degenerate one) while the other runs
    const Points sphere = spherePoints(2000, 25.0, {0, 0, 0}, 5);
    const Points cloud = gaussianCloud(3000, 6);
    const Points flat = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 3, 0}};
    const double sphereVolume = calcConvexHull(sphere).volume;
    const double cloudVolume = calcConvexHull(cloud).volume;
    const int repeats = 20;
    std::vector<double> volumesA, volumesB;
    std::vector<std::string> notesA, notesB;
    auto work = [&](const Points& points, std::vector<double>& volumes, std::vector<std::string>& notes) {
        for (int i = 0; i < repeats; ++i) {
            volumes.push_back(calcConvexHull(points).volume);
            notes.push_back(calcConvexHull(flat).note);
        }
    };
    std::thread a(work, std::cref(sphere), std::ref(volumesA), std::ref(notesA));
    std::thread b(work, std::cref(cloud), std::ref(volumesB), std::ref(notesB));
    a.join();
    b.join();
    ASSERT_EQ(volumesA.size(), static_cast<std::size_t>(repeats));
    ASSERT_EQ(volumesB.size(), static_cast<std::size_t>(repeats));
    for (int i = 0; i < repeats; ++i) {
        EXPECT_EQ(volumesA[i], sphereVolume);
        EXPECT_EQ(volumesB[i], cloudVolume);
        EXPECT_TRUE(hasSubstr(notesA[i], "the 5 points are coplanar"));
        EXPECT_TRUE(hasSubstr(notesB[i], "the 5 points are coplanar"));
    }
}

}  // namespace
}  // namespace soro::mesh
