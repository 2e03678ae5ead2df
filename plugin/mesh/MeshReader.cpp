#include "mesh/MeshReader.h"

#include "mesh/Cursor.h"
#include "mesh/GmshReader.h"
#include "mesh/MeshBuilder.h"
#include "mesh/ObjReader.h"
#include "mesh/PlyReader.h"
#include "mesh/SurfaceReader.h"
#include "mesh/VtkLegacyReader.h"
#include "mesh/VtkXmlReader.h"

#include <Eigen/Geometry>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace soro::mesh {

namespace {

using detail::fail;

// The whole file as bytes; fails with the system's reason when it cannot be read
std::string loadFile(const std::string& path) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(status)) fail(path, "cannot open the file: no such file");
    if (std::filesystem::is_directory(status)) fail(path, "cannot open the file: it is a directory");
    if (!std::filesystem::is_regular_file(status)) fail(path, "cannot open the file: not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, std::string("cannot open the file: ") + std::strerror(errno));
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (in.bad()) fail(path, std::string("cannot read the file: ") + std::strerror(errno));
    return bytes.str();
}

bool startsWith(std::string_view s, std::string_view prefix) {
    return s.substr(0, prefix.size()) == prefix;
}

// OBJ has no signature: accept text whose first significant lines are all OBJ statements
bool looksLikeObj(std::string_view text) {
    static const char* keywords[] = {"v", "vt", "vn", "vp", "f", "l", "p", "o", "g", "s", "mtllib", "usemtl"};
    bool vertex = false;
    int lines = 0;
    std::size_t pos = 0;
    while (pos < text.size() && lines < 64) {
        std::size_t end = text.find('\n', pos);
        if (end == std::string_view::npos) end = text.size();
        std::string_view line = text.substr(pos, end - pos);
        pos = end + 1;
        if (line.find('\0') != std::string_view::npos) return false;
        const std::size_t first = line.find_first_not_of(" \t\r");
        if (first == std::string_view::npos || line[first] == '#') continue;
        line.remove_prefix(first);
        const std::string_view word = line.substr(0, line.find_first_of(" \t\r"));
        bool known = false;
        for (const char* k : keywords) known = known || word == k;
        if (!known) return false;
        vertex = vertex || word == "v";
        ++lines;
    }
    return vertex;
}

// The reader for the content: signatures first, then the binary STL size rule, then OBJ
enum class Format { Gmsh, VtkLegacy, VtkXml, Stl, Ply, Obj, Unknown };

Format sniff(std::string_view content) {
    std::string_view head = content;
    if (startsWith(head, "\xEF\xBB\xBF")) head.remove_prefix(3);  // UTF-8 byte-order mark
    const std::size_t first = head.find_first_not_of(" \t\r\n");
    head.remove_prefix(first == std::string_view::npos ? head.size() : first);
    if (startsWith(head, "$MeshFormat")) return Format::Gmsh;
    if (startsWith(head, "# vtk DataFile") || startsWith(head, "# VTK DataFile")) return Format::VtkLegacy;
    if (startsWith(head, "<") && head.substr(0, 4096).find("<VTKFile") != std::string_view::npos) return Format::VtkXml;
    if (startsWith(head, "ply\n") || startsWith(head, "ply\r\n")) return Format::Ply;
    // Binary STL: an 80-byte header, a little-endian triangle count, 50 bytes per triangle
    if (content.size() >= 84) {
        const auto n = detail::loadScalar<std::uint32_t>(content.data() + 80, !detail::hostIsLittleEndian());
        if (content.size() == 84 + 50 * static_cast<std::uint64_t>(n)) return Format::Stl;
    }
    if (startsWith(head, "solid") && head.find("facet") != std::string_view::npos) return Format::Stl;
    if (looksLikeObj(head)) return Format::Obj;
    return Format::Unknown;
}

}  // namespace

VolumeMesh readMesh(const std::string& path) { return readMeshContent(loadFile(path), path); }

VolumeMesh readMeshContent(std::string_view content, const std::string& path) {
    switch (sniff(content)) {
    case Format::Gmsh:
        return detail::readGmsh(content, path);
    case Format::VtkLegacy:
        return detail::readVtkLegacy(content, path);
    case Format::VtkXml:
        return detail::readVtkXml(content, path);
    case Format::Stl:
        return detail::readSurface(content, path, "stl");
    case Format::Ply:
        return detail::readPly(content, path);
    case Format::Obj:
        return detail::readObj(content, path);
    case Format::Unknown:
        break;
    }
    fail(path, std::string("not a Gmsh, VTK legacy, VTK XML, STL, OBJ or PLY file") +
                   (content.empty() ? " (the file is empty)" : ""));
}

ValidationReport validateMesh(VolumeMesh& mesh, const std::string& path, bool reorient) {
    // Every point finite
    char buffer[256];
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
        const Eigen::Vector3d& p = mesh.points[i];
        if (!p.allFinite()) {
            std::snprintf(buffer, sizeof buffer, "point %zu has a non-finite coordinate (%g %g %g)", i, p.x(), p.y(),
                          p.z());
            fail(path, buffer);
        }
    }
    // Every tetrahedron refers to existing points
    detail::checkNodeIndices(mesh.tetrahedra, mesh.points.size(), "tetrahedron", path);

    ValidationReport report;
    for (std::size_t e = 0; e < mesh.tetrahedra.size(); ++e) {
        std::array<int, 4>& t = mesh.tetrahedra[e];
        const Eigen::Vector3d& p0 = mesh.points[t[0]];
        const Eigen::Vector3d a = mesh.points[t[1]] - p0, b = mesh.points[t[2]] - p0, c = mesh.points[t[3]] - p0;
        // Signed volume and longest edge
        const double volume = a.dot(b.cross(c)) / 6.0;
        const double longest =
            std::sqrt(std::max({a.squaredNorm(), b.squaredNorm(), c.squaredNorm(), (b - a).squaredNorm(),
                                (c - a).squaredNorm(), (c - b).squaredNorm()}));
        const std::string name = "tetrahedron " + std::to_string(e) + " (nodes " + std::to_string(t[0]) + " " +
                                 std::to_string(t[1]) + " " + std::to_string(t[2]) + " " + std::to_string(t[3]) + ")";
        // Degenerate: always an error; inverted: an error unless reorienting
        if (std::abs(volume) <= 1e-12 * longest * longest * longest) {
            std::snprintf(buffer, sizeof buffer, " is degenerate (volume %g mm^3, longest edge %g mm)", volume,
                          longest);
            fail(path, name + buffer);
        }
        if (volume < 0) {
            if (!reorient) {
                std::snprintf(buffer, sizeof buffer, " is inverted (volume %g mm^3); set reorient=\"true\" to fix it",
                              volume);
                fail(path, name + buffer);
            }
            std::swap(t[2], t[3]);
            ++report.reoriented;
        }
    }
    return report;
}

void transformPoints(std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& scale,
                     const Eigen::Vector3d& rotationDeg, const Eigen::Vector3d& translation) {
    // R = Rz Ry Rx: rotations about the fixed x, then y, then z axes
    constexpr double pi = 3.14159265358979323846;
    const Eigen::Vector3d r = rotationDeg * (pi / 180.0);
    const Eigen::Matrix3d rotation =
        (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    for (Eigen::Vector3d& p : points) p = rotation * scale.cwiseProduct(p) + translation;
}

}  // namespace soro::mesh
