// Every format and variant reads the same test mesh (MeshWriters.h), and the real Diamond mesh.
#include "TestFiles.h"

#include "mesh/MeshReader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <set>

namespace soro::mesh {
namespace {

using namespace soro::mesh::testing;

struct Variant {
    std::string name;
    std::string format;  // expected VolumeMesh::format
    std::function<std::string(const TestMesh&)> write;
};

std::ostream& operator<<(std::ostream& os, const Variant& v) {
    return os << v.name;
}

VtuOptions vtuOptions(VtuEncoding encoding, bool wide = false, bool bigEndian = false, bool joint = false) {
    VtuOptions o;
    o.encoding = encoding;
    o.float64 = o.int64 = o.header64 = wide;
    o.bigEndian = bigEndian;
    o.jointBase64 = joint;
    return o;
}

const std::vector<Variant> volumeVariants = {
    {"gmsh22_ascii", "gmsh-2.2-ascii", [](const TestMesh& m) { return gmsh22(m, false); }},
    {"gmsh22_binary", "gmsh-2.2-binary", [](const TestMesh& m) { return gmsh22(m, true); }},
    {"gmsh22_binary_swapped", "gmsh-2.2-binary", [](const TestMesh& m) { return gmsh22(m, true, !hostLittle()); }},
    {"gmsh41_ascii", "gmsh-4.1-ascii", [](const TestMesh& m) { return gmsh41(m, false); }},
    {"gmsh41_binary", "gmsh-4.1-binary", [](const TestMesh& m) { return gmsh41(m, true); }},
    {"legacy_ascii", "vtk-legacy-ascii", [](const TestMesh& m) { return vtkLegacy(m, false, false); }},
    {"legacy_binary", "vtk-legacy-binary", [](const TestMesh& m) { return vtkLegacy(m, true, false); }},
    {"legacy_binary_double", "vtk-legacy-binary", [](const TestMesh& m) { return vtkLegacy(m, true, false, true); }},
    {"legacy51_ascii", "vtk-legacy-ascii", [](const TestMesh& m) { return vtkLegacy(m, false, true); }},
    {"legacy51_binary", "vtk-legacy-binary", [](const TestMesh& m) { return vtkLegacy(m, true, true); }},
    {"vtu_ascii", "vtu-ascii", [](const TestMesh& m) { return vtu(m, vtuOptions(VtuEncoding::Ascii)); }},
    {"vtu_base64", "vtu-base64", [](const TestMesh& m) { return vtu(m, vtuOptions(VtuEncoding::Base64)); }},
    {"vtu_base64_joint_wide_big", "vtu-base64",
     [](const TestMesh& m) { return vtu(m, vtuOptions(VtuEncoding::Base64, true, true, true)); }},
    {"vtu_base64_zlib", "vtu-base64-zlib",
     [](const TestMesh& m) { return vtu(m, vtuOptions(VtuEncoding::Base64Zlib)); }},
    {"vtu_base64_zlib_wide_big", "vtu-base64-zlib",
     [](const TestMesh& m) { return vtu(m, vtuOptions(VtuEncoding::Base64Zlib, true, true)); }},
    {"vtu_appended_raw", "vtu-appended-raw",
     [](const TestMesh& m) { return vtu(m, vtuOptions(VtuEncoding::AppendedRaw, true)); }},
    {"vtu_appended_raw_zlib", "vtu-appended-raw-zlib",
     [](const TestMesh& m) { return vtu(m, vtuOptions(VtuEncoding::AppendedRawZlib)); }},
    {"vtu_appended_base64", "vtu-appended-base64",
     [](const TestMesh& m) { return vtu(m, vtuOptions(VtuEncoding::AppendedBase64, false, true)); }},
};

class VolumeFormats : public ::testing::TestWithParam<Variant> {};

// Same points, tetrahedra and triangles in file order; the hexahedron and the line are dropped
TEST_P(VolumeFormats, ReadTheTestMesh) {
    const TestMesh expected = makeTestMesh();
    // A misleading extension: the format must come from the content
    const std::string path = tempFile(GetParam().name + ".stl", GetParam().write(expected));
    const VolumeMesh mesh = readMesh(path);
    EXPECT_EQ(mesh.format, GetParam().format);
    ASSERT_EQ(mesh.points.size(), expected.points.size());
    for (std::size_t i = 0; i < expected.points.size(); ++i)
        for (int k = 0; k < 3; ++k) EXPECT_EQ(mesh.points[i][k], expected.points[i][k]) << "point " << i;
    std::vector<std::array<int, 4>> tets;
    std::vector<std::array<int, 3>> tris;
    for (const TestCell& c : expected.cells) {
        if (c.vtkType == 10) tets.push_back({c.nodes[0], c.nodes[1], c.nodes[2], c.nodes[3]});
        if (c.vtkType == 5) tris.push_back({c.nodes[0], c.nodes[1], c.nodes[2]});
    }
    EXPECT_EQ(mesh.tetrahedra, tets);
    EXPECT_EQ(mesh.triangles, tris);
    EXPECT_EQ(mesh.droppedCells, 2);
    EXPECT_EQ(mesh.droppedSummary, "1 line, 1 hexahedron");
}

// Every form of OBJ vertex reference (i, i/t, i/t/n, i//n, negative from the last vertex), the
// statements read past (vt, vn, o, g, s, usemtl, comments, also at a line's end), a colour after
// x y z, a line and a point dropped and counted.
TEST(ObjReader, ReferencesInEveryFormAndStatementsReadPast) {
    const std::string text =
        "# a square and a triangle\nmtllib m.mtl\no square\nv 0 0 0 1 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
        "vt 0 0\nvn 0 0 1\ng top\ns 1\nusemtl red\nf 1/1/1 2//1 3/1 4\nv 5 5 5 # apex\nf -1 -3 -2 # side\nl 1 2\np 3\n";
    const VolumeMesh mesh = readMesh(tempFile("forms.obj", text));
    EXPECT_EQ(mesh.format, "obj");
    ASSERT_EQ(mesh.points.size(), 5u);
    EXPECT_EQ(mesh.points[4], Eigen::Vector3d(5, 5, 5));
    const std::vector<std::array<int, 3>> triangles{{0, 1, 2}, {0, 2, 3}, {4, 2, 3}};
    EXPECT_EQ(mesh.triangles, triangles);
    EXPECT_EQ(mesh.droppedSummary, "1 line, 1 point");
}

INSTANTIATE_TEST_SUITE_P(AllVariants, VolumeFormats, ::testing::ValuesIn(volumeVariants),
                         [](const auto& info) { return info.param.name; });

const std::vector<Variant> surfaceVariants = {
    {"stl_ascii", "stl", stlAscii},
    {"stl_binary", "stl", stlBinary},
    {"obj", "obj", obj},
    {"ply", "ply", ply},
    {"ply_binary_little_endian", "ply", [](const TestMesh& m) { return plyBinary(m, false); }},
    {"ply_binary_big_endian", "ply", [](const TestMesh& m) { return plyBinary(m, true); }},
};

class SurfaceFormats : public ::testing::TestWithParam<Variant> {};

// Triangle as its corner coordinates, rotated to start at the smallest (orientation kept)
using Corners = std::array<std::array<double, 3>, 3>;
Corners canonical(Corners c) {
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    return c;
}

// The 12 boundary triangles of the box, with the 8 corners joined into 8 points
TEST_P(SurfaceFormats, ReadTheBoxSurface) {
    const TestMesh box = makeTestMesh();
    const std::string path = tempFile(GetParam().name + ".vtk", GetParam().write(box));
    const VolumeMesh mesh = readMesh(path);
    EXPECT_EQ(mesh.format, GetParam().format);
    EXPECT_TRUE(mesh.tetrahedra.empty());
    EXPECT_EQ(mesh.points.size(), 8u);
    std::set<Corners> expected, read;
    for (const auto& t : boxSurface())
        expected.insert(canonical({box.points[t[0]], box.points[t[1]], box.points[t[2]]}));
    for (const auto& t : mesh.triangles) {
        Corners c;
        for (int k = 0; k < 3; ++k) c[k] = {mesh.points[t[k]].x(), mesh.points[t[k]].y(), mesh.points[t[k]].z()};
        read.insert(canonical(c));
    }
    EXPECT_EQ(mesh.triangles.size(), 12u);
    EXPECT_EQ(read, expected);
}

INSTANTIATE_TEST_SUITE_P(AllVariants, SurfaceFormats, ::testing::ValuesIn(surfaceVariants),
                         [](const auto& info) { return info.param.name; });

// A legacy file with several kinds of dropped cells reports them in order of appearance
TEST(MeshReader, MixedCellLegacyFileReportsDroppedCells) {
    const std::string path = tempFile("mixed.vtk",
                                      "# vtk DataFile Version 2.0\nmixed\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                                      "POINTS 8 double\n0 0 0 1 0 0 0 1 0 1 1 0 0 0 1 1 0 1 0 1 1 1 1 1\n"
                                      "CELLS 7 48\n4 0 1 2 4\n8 0 1 3 2 4 5 7 6\n8 0 1 3 2 4 5 7 6\n4 0 1 3 2\n"
                                      "6 0 1 2 4 5 6\n8 0 1 3 2 4 5 7 6\n3 1 3 7\n"
                                      "CELL_TYPES 7\n10 12 12 9 13 12 5\n");
    const VolumeMesh mesh = readMesh(path);
    EXPECT_EQ(mesh.tetrahedra.size(), 1u);
    EXPECT_EQ(mesh.triangles.size(), 1u);
    EXPECT_EQ(mesh.droppedCells, 5);
    EXPECT_EQ(mesh.droppedSummary, "3 hexahedra, 1 quad, 1 wedge");
}

// POLYDATA: triangles kept, other polygons and lines dropped
TEST(MeshReader, LegacyPolyData) {
    const std::string path = tempFile("poly.vtk",
                                      "# vtk DataFile Version 3.0\npoly\nASCII\nDATASET POLYDATA\n"
                                      "POINTS 4 float\n0 0 0 1 0 0 1 1 0 0 1 0\n"
                                      "POLYGONS 3 13\n3 0 1 2\n3 0 2 3\n4 0 1 2 3\nLINES 1 3\n2 0 2\n");
    const VolumeMesh mesh = readMesh(path);
    EXPECT_EQ(mesh.format, "vtk-legacy-ascii");
    EXPECT_EQ(mesh.triangles, (std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}}));
    EXPECT_EQ(mesh.droppedSummary, "1 polygon, 1 line");
}

// Gmsh 4.1 parametric nodes carry extra u v w values after x y z
TEST(MeshReader, Gmsh41ParametricNodes) {
    const std::string path = tempFile("param.msh",
                                      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n2 4 1 4\n"
                                      "1 1 1 2\n1\n2\n0 0 0 0.5\n1 0 0 0.25\n"
                                      "2 1 1 2\n3\n4\n0 1 0 0.1 0.2\n0 0 1 0.3 0.4\n$EndNodes\n"
                                      "$Elements\n1 1 1 1\n3 1 4 1\n1 1 2 3 4\n$EndElements\n");
    const VolumeMesh mesh = readMesh(path);
    ASSERT_EQ(mesh.points.size(), 4u);
    EXPECT_EQ(mesh.points[3], Eigen::Vector3d(0, 0, 1));
    EXPECT_EQ(mesh.tetrahedra, (std::vector<std::array<int, 4>>{{0, 1, 2, 3}}));
}

// Several <Piece>s are concatenated, each with its own local node numbering
TEST(MeshReader, VtuSeveralPieces) {
    const std::string piece =
        "<Piece NumberOfPoints=\"4\" NumberOfCells=\"1\"><Points><DataArray type=\"Float64\" "
        "NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 0 1 0 0 0 1</DataArray></Points><Cells>"
        "<DataArray type=\"Int32\" Name=\"connectivity\">0 1 2 3</DataArray>"
        "<DataArray type=\"Int32\" Name=\"offsets\">4</DataArray>"
        "<DataArray type=\"UInt8\" Name=\"types\">10</DataArray></Cells></Piece>";
    const std::string path = tempFile("pieces.vtu", "<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid>" + piece +
                                                        piece + "</UnstructuredGrid></VTKFile>");
    const VolumeMesh mesh = readMesh(path);
    EXPECT_EQ(mesh.points.size(), 8u);
    EXPECT_EQ(mesh.tetrahedra, (std::vector<std::array<int, 4>>{{0, 1, 2, 3}, {4, 5, 6, 7}}));
}

// The SoftRobots Diamond mesh: a VTK XML file with a .vtk extension (shared reference data)
TEST(MeshReader, DiamondMesh) {
    const std::string path = SORO_SHARED_DIR "/data/softrobots-diamond/diamond.vtk";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent";
    VolumeMesh mesh = readMesh(path);
    EXPECT_EQ(mesh.format, "vtu-ascii");
    EXPECT_EQ(mesh.points.size(), 1628u);
    EXPECT_EQ(mesh.tetrahedra.size(), 4147u);
    EXPECT_EQ(mesh.droppedCells, 0);
    EXPECT_EQ(validateMesh(mesh, path, false).reoriented, 0);
    // ASCII values are parsed as doubles whatever the declared type (Float32 here)
    EXPECT_EQ(mesh.points[0], Eigen::Vector3d(13.1328, 59.2669, 41.7024));
}

}  // namespace
}  // namespace soro::mesh
