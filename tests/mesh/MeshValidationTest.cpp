// validateMesh (orientation, degeneracy, finiteness, indices) and transformPoints.
#include "TestFiles.h"

#include "mesh/MeshReader.h"

#include <gtest/gtest.h>

#include <cmath>

namespace soro::mesh {
namespace {

using namespace soro::mesh::testing;

// The test mesh as read from its legacy ASCII form
VolumeMesh testMesh() {
    return readMesh(tempFile("valid.vtk", vtkLegacy(makeTestMesh(), false, false)));
}

std::string validateError(VolumeMesh mesh, bool reorient = false) {
    try {
        validateMesh(mesh, "beam.msh", reorient);
    } catch (const MeshError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no MeshError";
    return "";
}

TEST(Validation, TestMeshIsValid) {
    VolumeMesh mesh = testMesh();
    EXPECT_EQ(validateMesh(mesh, "beam.msh", false).reoriented, 0);
}

TEST(Validation, InvertedTetrahedronIsAnErrorUnlessReoriented) {
    VolumeMesh mesh = testMesh();
    ASSERT_EQ(mesh.tetrahedra[3], (std::array<int, 4>{0, 1, 7, 5}));
    std::swap(mesh.tetrahedra[3][1], mesh.tetrahedra[3][2]);  // 0 7 1 5: inverted
    EXPECT_EQ(
        validateError(mesh),
        "beam.msh: tetrahedron 3 (nodes 0 7 1 5) is inverted (volume -0.375 mm^3); set reorient=\"true\" to fix it");
    const ValidationReport report = validateMesh(mesh, "beam.msh", true);
    EXPECT_EQ(report.reoriented, 1);
    EXPECT_EQ(mesh.tetrahedra[3], (std::array<int, 4>{0, 7, 5, 1}));
    EXPECT_EQ(validateMesh(mesh, "beam.msh", false).reoriented, 0);
}

TEST(Validation, DegenerateTetrahedronIsAlwaysAnError) {
    VolumeMesh mesh;
    mesh.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 1e-13}};
    mesh.tetrahedra = {{0, 1, 2, 3}};
    const std::string message = validateError(mesh, true);
    EXPECT_TRUE(hasSubstr(message, "beam.msh: tetrahedron 0 (nodes 0 1 2 3) is degenerate (volume 1.66667e-14 mm^3"));
    mesh.points[3].z() = -1e-13;  // inverted AND degenerate: still an error with reorient
    EXPECT_TRUE(hasSubstr(validateError(mesh, true), "is degenerate"));
}

TEST(Validation, NonFiniteCoordinate) {
    const std::string path = tempFile("nan.vtk",
                                      "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                                      "POINTS 4 double\n0 0 0\nnan 0 0\n0 1 0\n0 0 inf\n"
                                      "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n");
    VolumeMesh mesh = readMesh(path);
    try {
        validateMesh(mesh, path, false);
        ADD_FAILURE() << "no MeshError";
    } catch (const MeshError& e) {
        EXPECT_EQ(std::string(e.what()), path + ": point 1 has a non-finite coordinate (nan 0 0)");
    }
}

TEST(Validation, IndexOutOfRange) {
    VolumeMesh mesh;
    mesh.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    mesh.tetrahedra = {{0, 1, 2, 3}, {0, 1, 2, 9}};
    EXPECT_EQ(validateError(mesh),
              "beam.msh: tetrahedron 1 (nodes 0 1 2 9) refers to node 9, but the mesh has 4 points");
}

// 90 degrees about x maps (x, y, z) to (x, -z, y)
TEST(Transform, RotationAboutX) {
    std::vector<Eigen::Vector3d> points = {{1, 2, 3}};
    transformPoints(points, Eigen::Vector3d::Ones(), {90, 0, 0}, Eigen::Vector3d::Zero());
    EXPECT_NEAR((points[0] - Eigen::Vector3d(1, -3, 2)).norm(), 0, 1e-12);
}

// Scale, then x, then z (fixed axes), then translate: (1,2,3) -> (2,2,3) -> (2,-3,2) -> (3,2,2) -> +t
TEST(Transform, ScaleRotateXThenZThenTranslate) {
    std::vector<Eigen::Vector3d> points = {{1, 2, 3}};
    transformPoints(points, {2, 1, 1}, {90, 0, 90}, {10, 20, 30});
    EXPECT_NEAR((points[0] - Eigen::Vector3d(13, 22, 32)).norm(), 0, 1e-12);
}

// The Diamond scene transform: rotation 90 about x, translation +35 in z (shared/data README)
TEST(Transform, DiamondConvention) {
    std::vector<Eigen::Vector3d> points = {{4, 5, 6}};
    transformPoints(points, Eigen::Vector3d::Ones(), {90, 0, 0}, {0, 0, 35});
    EXPECT_NEAR((points[0] - Eigen::Vector3d(4, -6, 5 + 35)).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace soro::mesh
