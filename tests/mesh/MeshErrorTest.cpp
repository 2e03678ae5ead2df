// Bad files: every error is a MeshError naming the file (and the line for ASCII content); damaged
// files never crash or hang the readers.
#include "TestFiles.h"

#include "mesh/MeshReader.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace soro::mesh {
namespace {

using namespace soro::mesh::testing;

// The message of the MeshError thrown by readMesh (fails the test if none is thrown)
std::string readError(const std::string& path) {
    try {
        readMesh(path);
    } catch (const MeshError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no MeshError for " << path;
    return "";
}

// A small Gmsh 2.2 file with one tetrahedron on line 13; `line13` and `line7` replace those lines
std::string gmshFile(const std::string& line7 = "20 1 0 0", const std::string& line13 = "1 4 2 0 1 10 20 30 40") {
    return "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n10 0 0 0\n" + line7 +
           "\n30 0 1 0\n40 0 0 1\n"
           "$EndNodes\n$Elements\n1\n" +
           line13 + "\n$EndElements\n";
}

TEST(MeshErrors, GmshReferenceFileReads) {
    const VolumeMesh mesh = readMesh(tempFile("good.msh", gmshFile()));
    EXPECT_EQ(mesh.tetrahedra, (std::vector<std::array<int, 4>>{{0, 1, 2, 3}}));
}

TEST(MeshErrors, WrongNodeCountNamesTheLine) {
    const std::string path = tempFile("short.msh", gmshFile("20 1 0 0", "1 4 2 0 1 10 20 30"));
    EXPECT_EQ(readError(path), path + ":13: element 1 (tetrahedron): expected 4 node tags, got 3");
}

TEST(MeshErrors, BadNumberNamesTheLine) {
    const std::string path = tempFile("badnumber.msh", gmshFile("20 1 zz 0"));
    EXPECT_EQ(readError(path), path + ":7: expected a number in $Nodes, got 'zz'");
}

TEST(MeshErrors, UnknownNodeTag) {
    const std::string path = tempFile("badtag.msh", gmshFile("20 1 0 0", "1 4 2 0 1 10 20 30 99"));
    EXPECT_EQ(readError(path), path + ":13: element 1 refers to node tag 99, which is not in $Nodes");
}

TEST(MeshErrors, TruncatedGmshAscii) {
    const std::string full = gmshFile();
    const std::string path = tempFile("truncated.msh", full.substr(0, full.find("40 0 0 1") + 4));
    const std::string message = readError(path);
    EXPECT_TRUE(startsWith(message, path + ":"));
    EXPECT_TRUE(hasSubstr(message, "unexpected end of file in $Nodes (truncated file?)"));
}

TEST(MeshErrors, SectionEndsBeforeTheAnnouncedCount) {
    std::string text = gmshFile();
    text.replace(text.find("$Nodes\n4"), 8, "$Nodes\n5");
    const std::string path = tempFile("fewer.msh", text);
    EXPECT_EQ(readError(path), path + ":10: $Nodes announces 5 entries but ends after 4");
}

TEST(MeshErrors, HostileCountIsRejectedBeforeAllocating) {
    std::string text = gmshFile();
    text.replace(text.find("$Nodes\n4"), 8, "$Nodes\n4000000000000");
    const std::string path = tempFile("hostile.msh", text);
    EXPECT_TRUE(hasSubstr(readError(path), "announces 4000000000000 nodes but only"));
    const std::string vtk = tempFile("hostile.vtk",
                                     "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET UNSTRUCTURED_GRID\n"
                                     "POINTS 100000000000 float\n\x01\x02");
    EXPECT_TRUE(hasSubstr(readError(vtk), "announces 100000000000 points but only"));
}

TEST(MeshErrors, TruncatedBinaryFiles) {
    const TestMesh m = makeTestMesh();
    for (const std::string& full : {gmsh22(m, true), gmsh41(m, true), vtkLegacy(m, true, false)}) {
        const std::string path = tempFile("truncated.bin", full.substr(0, full.size() / 2));
        const std::string message = readError(path);
        EXPECT_TRUE(startsWith(message, path + ": "));
        EXPECT_TRUE(hasSubstr(message, "(truncated file?)"));
    }
}

TEST(MeshErrors, LegacyIndexOutOfRange) {
    const std::string path = tempFile("range.vtk",
                                      "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                                      "POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\n"
                                      "CELLS 1 5\n4 0 1 2 99\nCELL_TYPES 1\n10\n");
    EXPECT_EQ(readError(path), path + ": cell 0 refers to point 99, but the file has 4 points");
}

TEST(MeshErrors, VtuDamagedData) {
    const TestMesh m = makeTestMesh();
    VtuOptions o;
    // Base64 cut in the middle of the points array
    o.encoding = VtuEncoding::Base64;
    std::string text = vtu(m, o);
    const std::size_t points = text.find("format=\"binary\">\n") + 17;
    text.erase(points + 12, 8);
    const std::string cut = tempFile("cut.vtu", text);
    EXPECT_TRUE(hasSubstr(readError(cut), "DataArray 'Points'"));
    // Corrupt zlib stream
    o.encoding = VtuEncoding::AppendedRawZlib;
    text = vtu(m, o);
    const std::size_t data = text.find("\n_") + 2;
    const std::size_t zstart = data + 6 * 4;  // UInt32 header: 3 values + 3 block sizes (96 bytes of points)
    for (std::size_t k = 2; k < 10; ++k) text[zstart + k] = static_cast<char>(text[zstart + k] ^ 0x5a);
    const std::string corrupt = tempFile("corrupt.vtu", text);
    EXPECT_TRUE(hasSubstr(readError(corrupt), "is corrupt"));
    // Not well-formed XML
    o.encoding = VtuEncoding::Ascii;
    text = vtu(m, o);
    const std::string broken = tempFile("broken.vtu", text.substr(0, text.find("</Cells>")));
    EXPECT_TRUE(hasSubstr(readError(broken), "XML error"));
}

TEST(MeshErrors, PlyHeaderAndBodyAreChecked) {
    // A header assimp 5.2 spun on for minutes (found by fuzz_surface), counts the file cannot
    // hold, unknown types: each a MeshError at its header line.
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 8\n";
    const std::string spin = tempFile("spin.ply", head + "p(operty float x\nproperty float y\nend_header\n");
    EXPECT_EQ(readError(spin), spin + ":4: unknown PLY header statement 'p(operty'");
    const std::string type = tempFile("type.ply", head + "property flot x\nend_header\n");
    EXPECT_EQ(readError(type), type + ":4: unknown PLY type 'flot'");
    const std::string many = tempFile("many.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 100000000\n"
                                                  "property float x\nend_header\n0000");
    EXPECT_EQ(readError(many), many + ":6: the file announces 100000000 a PLY element but only 4 bytes remain (truncated file?)");
    const std::string open = tempFile("open.ply", head + "property float x\n");
    EXPECT_EQ(readError(open), open + ":5: PLY header without end_header");
    // The body is read as the header declares it (assimp asked for 5-20 GB or spun on these).
    const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
    const std::string noX = tempFile("nox.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float 8\nproperty float y\n"
                                                "property float z\nend_header\n0 0 0\n");
    EXPECT_EQ(readError(noX), noX + ":3: PLY element 'vertex' has no property 'x'");
    const std::string longList = tempFile("list.ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
                                                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                                      "0 0 0\n1 0 0\n0 1 0\n32222222 0 1 2\n");
    EXPECT_EQ(readError(longList), longList + ":13: the file announces 32222222 PLY list entries but only 7 bytes remain (truncated file?)");
    const std::string word = tempFile("word.ply", "ply\nformat ascii 1.0\nelement vertex 2\n" + xyz + "end_header\n0 0 0\n0 05.2.0 5\n");
    EXPECT_EQ(readError(word), word + ":9: expected a number in a PLY value, got '05.2.0'");
    const std::string noFaces = tempFile("noface.ply", "ply\nformat ascii 1.0\nelement vertex 1\n" + xyz +
                                                       "element face 0\nproperty list uchar int vertex\nend_header\n0 0 0\n");
    EXPECT_EQ(readError(noFaces), noFaces + ":7: PLY element 'face' has no list property 'vertex_indices'");
    const std::string floatCount = tempFile("float.ply", "ply\nformat ascii 1.0\nelement face 0\nproperty list float int vertex_indices\nend_header\n");
    EXPECT_EQ(readError(floatCount), floatCount + ":4: a PLY list count must have an integer type, not 'float'");
    const std::string badIndex = tempFile("index.ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
                                                       "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                                       "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
    EXPECT_TRUE(hasSubstr(readError(badIndex), "refers to node 7, but the mesh has 3 points")) << readError(badIndex);
}

TEST(MeshErrors, ObjStatementsAreChecked) {
    // (the format sniffer already refuses an unknown statement among the first 64)
    std::string vertices;
    for (int i = 0; i < 70; ++i) vertices += "v " + std::to_string(i) + " 0 0\n";
    const std::string typo = tempFile("typo.obj", vertices + "fa 1 2 3\n");
    EXPECT_EQ(readError(typo), typo + ":71: unknown OBJ statement 'fa'");
    const std::string ahead = tempFile("ahead.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n");
    EXPECT_EQ(readError(ahead), ahead + ":3: OBJ 'f' refers to vertex 3, but 2 vertices are defined before it");
    const std::string behind = tempFile("behind.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n");
    EXPECT_EQ(readError(behind), behind + ":4: OBJ 'f' refers to vertex -4, but 3 vertices are defined before it");
    const std::string zero = tempFile("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
    EXPECT_EQ(readError(zero), zero + ":4: expected a vertex index (1-based, or negative from the last vertex) in an OBJ 'f' statement, got '0'");
    const std::string word = tempFile("word.obj", "v 0 0 0\nv 1 zero 0\n");
    EXPECT_EQ(readError(word), word + ":2: expected a number in an OBJ vertex coordinate, got 'zero'");
    const std::string empty = tempFile("empty.obj", "v 0 0 0\nf\n");
    EXPECT_EQ(readError(empty), empty + ":2: an OBJ 'f' statement without vertices");
}

TEST(MeshErrors, FuzzingFindingsReadOrFailCleanly) {
    // Every input the fuzzers found a crash, a hang or an abort with (tests/fuzz/regressions, also
    // run by the fuzz targets in the checking build): a mesh or a MeshError, in the Release build too.
    int files = 0;
    for (const char* target : {"gmsh", "vtk_legacy", "vtk_xml", "surface"}) {
        const std::filesystem::path dir = std::filesystem::path(SORO_SOURCE_DIR) / "tests/fuzz/regressions" / target;
        if (!std::filesystem::exists(dir)) continue;
        for (const auto& entry : std::filesystem::directory_iterator(dir)) {
            ++files;
            try {
                VolumeMesh mesh = readMesh(entry.path().string());
                validateMesh(mesh, entry.path().string(), true);
            } catch (const MeshError& e) {
                EXPECT_EQ(std::string(e.what()).rfind(entry.path().string(), 0), 0u) << e.what();
            }
        }
    }
    EXPECT_GE(files, 2);
}

TEST(MeshErrors, UnknownFormat) {
    const std::string path = tempFile("unknown.msh", "hello world\nthis is not a mesh\n");
    EXPECT_EQ(readError(path), path + ": not a Gmsh, VTK legacy, VTK XML, STL, OBJ or PLY file");
    const std::string empty = tempFile("empty.vtk", "");
    EXPECT_EQ(readError(empty), empty + ": not a Gmsh, VTK legacy, VTK XML, STL, OBJ or PLY file (the file is empty)");
}

TEST(MeshErrors, MissingFile) {
    const std::string path = tempFile("exists", "") + ".missing";
    EXPECT_EQ(readError(path), path + ": cannot open the file: no such file");
}

// Every prefix and many single-byte corruptions of every format: a mesh or a MeshError, nothing else
TEST(MeshErrors, DamagedFilesNeverCrash) {
    const TestMesh m = makeTestMesh();
    VtuOptions zlib;
    zlib.encoding = VtuEncoding::Base64Zlib;
    VtuOptions raw;
    raw.encoding = VtuEncoding::AppendedRaw;
    const std::vector<std::string> files = {
        gmsh22(m, false),           gmsh22(m, true),          gmsh41(m, false), gmsh41(m, true),
        vtkLegacy(m, false, false), vtkLegacy(m, true, true), vtu(m, zlib),     vtu(m, raw)};
    int errors = 0;
    for (const std::string& full : files) {
        for (std::size_t cut = 0; cut < full.size(); cut += 11) {
            for (int variant = 0; variant < 2; ++variant) {
                std::string text = variant == 0 ? full.substr(0, cut) : full;
                if (variant == 1) text[cut] = static_cast<char>(text[cut] ^ 0xff);
                const std::string path = tempFile("damaged", text);
                try {
                    readMesh(path);
                } catch (const MeshError& e) {
                    EXPECT_TRUE(startsWith(std::string(e.what()), path + ":"));
                    ++errors;
                }
            }
        }
    }
    EXPECT_GT(errors, 100);
}

}  // namespace
}  // namespace soro::mesh
