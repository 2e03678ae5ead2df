#pragma once
// Independent writers of the test mesh in every supported format (test code only).
// They share nothing with the readers: their own byte packing, base64 encoder and zlib calls.
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace soro::mesh::testing {

// One cell of the test mesh, with its VTK and Gmsh type codes
struct TestCell {
    int vtkType;
    int gmshType;
    std::vector<int> nodes;
};

// A 2 x 1.5 x 0.75 box cut into 6 positively oriented tetrahedra (Kuhn), two bottom triangles,
// and one hexahedron and one line that readers must drop. Coordinates are exact in float32.
struct TestMesh {
    std::vector<std::array<double, 3>> points;
    std::vector<TestCell> cells;  // file order
};

inline TestMesh makeTestMesh() {
    TestMesh m;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) m.points.push_back({2.0 * i + 0.5, 1.5 * j - 1.0, 0.75 * k + 0.25});
    auto tet = [](int a, int b, int c, int d) { return TestCell{10, 4, {a, b, c, d}}; };
    auto tri = [](int a, int b, int c) { return TestCell{5, 2, {a, b, c}}; };
    m.cells = {tet(0, 1, 3, 7),
               tet(0, 2, 6, 7),
               tri(0, 2, 1),
               tet(0, 4, 5, 7),
               TestCell{3, 1, {0, 7}},
               tet(0, 1, 7, 5),
               TestCell{12, 5, {0, 1, 3, 2, 4, 5, 7, 6}},
               tet(0, 2, 7, 3),
               tri(1, 2, 3),
               tet(0, 4, 7, 6)};
    return m;
}

// Gmsh node tags: non-contiguous and not sorted, to test the tag -> index mapping
inline long long gmshTag(int i) {
    static const long long tags[] = {42, 7, 13, 100, 5, 61, 2, 88};
    return tags[i];
}

// --- byte packing ---
inline bool hostLittle() {
    const std::uint16_t one = 1;
    return *reinterpret_cast<const unsigned char*>(&one) == 1;
}

template <class T>
void put(std::string& out, T value, bool bigEndian = false) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    if (bigEndian == hostLittle())
        for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

inline std::string base64(const std::string& bytes) {
    static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
        std::uint32_t v = 0;
        for (std::size_t k = 0; k < 3; ++k) v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0);
        for (std::size_t k = 0; k < 4; ++k) out += k <= n ? abc[(v >> (18 - 6 * k)) & 63] : '=';
    }
    return out;
}

inline void writeFile(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
}

// --- Gmsh ---
inline std::string gmsh22(const TestMesh& m, bool binary, bool bigEndian = false) {
    std::ostringstream s;
    s.precision(17);
    s << "$MeshFormat\n2.2 " << (binary ? 1 : 0) << " 8\n";
    std::string out = s.str();
    if (binary) {
        put<std::int32_t>(out, 1, bigEndian);
        out += "\n";
    }
    out += "$EndMeshFormat\n$PhysicalNames\n1\n3 1 \"body\"\n$EndPhysicalNames\n$Nodes\n" +
           std::to_string(m.points.size()) + "\n";
    for (std::size_t i = 0; i < m.points.size(); ++i) {
        if (binary) {
            put<std::int32_t>(out, static_cast<std::int32_t>(gmshTag(i)), bigEndian);
            for (double x : m.points[i]) put<double>(out, x, bigEndian);
        } else {
            std::ostringstream line;
            line.precision(17);
            line << gmshTag(i) << " " << m.points[i][0] << " " << m.points[i][1] << " " << m.points[i][2] << "\n";
            out += line.str();
        }
    }
    out += std::string(binary ? "\n" : "") + "$EndNodes\n$Elements\n" + std::to_string(m.cells.size()) + "\n";
    // Binary: one group per element ("type 1 2" then tag, 2 tags, nodes)
    for (std::size_t e = 0; e < m.cells.size(); ++e) {
        const TestCell& c = m.cells[e];
        if (binary) {
            for (int v : {c.gmshType, 1, 2, static_cast<int>(e + 1), 1, 1}) put<std::int32_t>(out, v, bigEndian);
            for (int n : c.nodes) put<std::int32_t>(out, static_cast<std::int32_t>(gmshTag(n)), bigEndian);
        } else {
            out += std::to_string(e + 1) + " " + std::to_string(c.gmshType) + " 2 1 1";
            for (int n : c.nodes) out += " " + std::to_string(gmshTag(n));
            out += "\n";
        }
    }
    return out + (binary ? "\n" : "") + "$EndElements\n";
}

inline std::string gmsh41(const TestMesh& m, bool binary) {
    std::string out = std::string("$MeshFormat\n4.1 ") + (binary ? "1" : "0") + " 8\n";
    if (binary) {
        put<std::int32_t>(out, 1);
        out += "\n";
    }
    out += "$EndMeshFormat\n$Entities\n0 0 0 1\n1 0 0 0 2 1.5 0.75 0 0\n$EndEntities\n$Nodes\n";
    // Fields: ASCII numbers separated by spaces/newlines, or binary int / size_t / double
    auto sz = [&](std::size_t v, const char* sep = " ") {
        binary ? put<std::uint64_t>(out, v) : void(out += std::to_string(v) + sep);
    };
    auto in = [&](int v, const char* sep = " ") {
        binary ? put<std::int32_t>(out, v) : void(out += std::to_string(v) + sep);
    };
    auto real = [&](double v, const char* sep = " ") {
        std::ostringstream s;
        s.precision(17);
        s << v << sep;
        binary ? put<double>(out, v) : void(out += s.str());
    };
    // Nodes in two entity blocks: 0..4 on a volume, 5..7 on a surface
    const std::size_t n = m.points.size();
    sz(2), sz(n), sz(2), sz(100, "\n");
    const std::size_t split = 5;
    for (auto [begin, end, dim] : {std::array<std::size_t, 3>{0, split, 3}, std::array<std::size_t, 3>{split, n, 2}}) {
        in(static_cast<int>(dim)), in(1), in(0), sz(end - begin, "\n");
        for (std::size_t i = begin; i < end; ++i) sz(gmshTag(i), "\n");
        for (std::size_t i = begin; i < end; ++i)
            real(m.points[i][0]), real(m.points[i][1]), real(m.points[i][2], "\n");
    }
    out += std::string(binary ? "\n" : "") + "$EndNodes\n$Elements\n";
    // Elements: one block per run of equal types
    std::vector<std::pair<std::size_t, std::size_t>> runs;
    for (std::size_t e = 0; e < m.cells.size(); ++e)
        if (runs.empty() || m.cells[runs.back().first].gmshType != m.cells[e].gmshType)
            runs.push_back({e, e + 1});
        else
            runs.back().second = e + 1;
    sz(runs.size()), sz(m.cells.size()), sz(1), sz(m.cells.size(), "\n");
    for (auto [begin, end] : runs) {
        in(3), in(1), in(m.cells[begin].gmshType), sz(end - begin, "\n");
        for (std::size_t e = begin; e < end; ++e) {
            sz(e + 1);
            for (std::size_t k = 0; k < m.cells[e].nodes.size(); ++k)
                sz(gmshTag(m.cells[e].nodes[k]), k + 1 == m.cells[e].nodes.size() ? "\n" : " ");
        }
    }
    return out + (binary ? "\n" : "") + "$EndElements\n";
}

// --- VTK legacy ---
// layout51: OFFSETS/CONNECTIVITY (vtktypeint64) instead of the count-prefixed CELLS list
inline std::string vtkLegacy(const TestMesh& m, bool binary, bool layout51, bool doublePoints = false) {
    std::string out = std::string("# vtk DataFile Version ") + (layout51 ? "5.1" : "3.0") + "\ntest mesh\n" +
                      (binary ? "BINARY" : "ASCII") + "\nDATASET UNSTRUCTURED_GRID\n";
    auto num = [](double v) {
        std::ostringstream s;
        s.precision(17);
        s << v;
        return s.str();
    };
    out += "POINTS " + std::to_string(m.points.size()) + (doublePoints ? " double\n" : " float\n");
    for (const auto& p : m.points)
        for (int k = 0; k < 3; ++k) {
            if (binary)
                doublePoints ? put<double>(out, p[k], true) : put<float>(out, static_cast<float>(p[k]), true);
            else
                out += num(p[k]) + (k == 2 ? "\n" : " ");
        }
    if (binary) out += "\n";
    std::size_t total = 0;
    for (const TestCell& c : m.cells) total += c.nodes.size();
    if (layout51) {
        // OFFSETS (cells + 1 values) then CONNECTIVITY, each as 64-bit integers
        out += "METADATA\nINFORMATION 0\n\n";
        out += "CELLS " + std::to_string(m.cells.size() + 1) + " " + std::to_string(total) + "\nOFFSETS vtktypeint64\n";
        std::size_t offset = 0;
        for (std::size_t e = 0; e <= m.cells.size(); ++e) {
            binary ? put<std::int64_t>(out, offset, true) : void(out += std::to_string(offset) + "\n");
            if (e < m.cells.size()) offset += m.cells[e].nodes.size();
        }
        out += std::string(binary ? "\n" : "") + "CONNECTIVITY vtktypeint64\n";
        for (const TestCell& c : m.cells)
            for (int v : c.nodes) binary ? put<std::int64_t>(out, v, true) : void(out += std::to_string(v) + "\n");
    } else {
        out += "CELLS " + std::to_string(m.cells.size()) + " " + std::to_string(total + m.cells.size()) + "\n";
        for (const TestCell& c : m.cells) {
            if (binary) {
                put<std::int32_t>(out, static_cast<std::int32_t>(c.nodes.size()), true);
                for (int v : c.nodes) put<std::int32_t>(out, v, true);
            } else {
                out += std::to_string(c.nodes.size());
                for (int v : c.nodes) out += " " + std::to_string(v);
                out += "\n";
            }
        }
    }
    out += std::string(binary ? "\n" : "") + "CELL_TYPES " + std::to_string(m.cells.size()) + "\n";
    for (const TestCell& c : m.cells)
        binary ? put<std::int32_t>(out, c.vtkType, true) : void(out += std::to_string(c.vtkType) + "\n");
    out += std::string(binary ? "\n" : "") + "CELL_DATA " + std::to_string(m.cells.size()) +
           "\nSCALARS id int 1\nLOOKUP_TABLE default\n";
    return out;
}

// --- VTK XML ---
enum class VtuEncoding { Ascii, Base64, Base64Zlib, AppendedRaw, AppendedRawZlib, AppendedBase64 };

struct VtuOptions {
    VtuEncoding encoding = VtuEncoding::Ascii;
    bool float64 = false;
    bool int64 = false;
    bool header64 = false;
    bool bigEndian = false;
    bool jointBase64 = false;    // encode header and data as one base64 stream (else separately, as VTK does)
    std::size_t zlibBlock = 40;  // small blocks so that arrays span several zlib blocks
};

inline std::string vtu(const TestMesh& m, const VtuOptions& o) {
    const bool zlib = o.encoding == VtuEncoding::Base64Zlib || o.encoding == VtuEncoding::AppendedRawZlib;
    const bool appended = o.encoding == VtuEncoding::AppendedRaw || o.encoding == VtuEncoding::AppendedRawZlib ||
                          o.encoding == VtuEncoding::AppendedBase64;
    auto header = [&](std::string& out, std::uint64_t v) {
        o.header64 ? put<std::uint64_t>(out, v, o.bigEndian)
                   : put<std::uint32_t>(out, static_cast<std::uint32_t>(v), o.bigEndian);
    };
    // One array's block (header + data, compressed in blocks if zlib) as header bytes and data bytes
    auto block = [&](const std::string& data, std::string& head, std::string& body) {
        if (!zlib) {
            header(head, data.size());
            body = data;
            return;
        }
        const std::size_t nb = (data.size() + o.zlibBlock - 1) / o.zlibBlock;
        std::vector<std::string> parts;
        for (std::size_t b = 0; b < nb; ++b) {
            const std::string chunk = data.substr(b * o.zlibBlock, o.zlibBlock);
            uLongf size = compressBound(chunk.size());
            std::string z(size, '\0');
            compress2(reinterpret_cast<Bytef*>(&z[0]), &size, reinterpret_cast<const Bytef*>(chunk.data()),
                      chunk.size(), 6);
            parts.push_back(z.substr(0, size));
        }
        header(head, nb), header(head, o.zlibBlock), header(head, data.size() % o.zlibBlock);
        for (const std::string& p : parts) header(head, p.size());
        for (const std::string& p : parts) body += p;
    };
    std::string appendedData;
    auto array = [&](const char* name, const char* type, int components, const std::string& ascii,
                     const std::string& data) {
        std::string xml = std::string("<DataArray type=\"") + type + "\"" +
                          (name ? std::string(" Name=\"") + name + "\"" : "") + " NumberOfComponents=\"" +
                          std::to_string(components) + "\"";
        if (o.encoding == VtuEncoding::Ascii) return xml + " format=\"ascii\">\n" + ascii + "\n</DataArray>\n";
        std::string head, body;
        block(data, head, body);
        if (!appended) {
            const std::string text = o.jointBase64 ? base64(head + body) : base64(head) + base64(body);
            return xml + " format=\"binary\">\n" + text + "\n</DataArray>\n";
        }
        xml += " format=\"appended\" offset=\"" + std::to_string(appendedData.size()) + "\"/>\n";
        appendedData += o.encoding == VtuEncoding::AppendedBase64 ? base64(head) + base64(body) : head + body;
        return xml;
    };
    // Points, connectivity, offsets and types, as text and as bytes
    std::string pointsText, pointsBytes, connText, connBytes, offText, offBytes, typeText, typeBytes;
    for (const auto& p : m.points)
        for (double x : p) {
            std::ostringstream s;
            s.precision(17);
            s << x << " ";
            pointsText += s.str();
            o.float64 ? put<double>(pointsBytes, x, o.bigEndian)
                      : put<float>(pointsBytes, static_cast<float>(x), o.bigEndian);
        }
    auto putInt = [&](std::string& bytes, long long v) {
        o.int64 ? put<std::int64_t>(bytes, v, o.bigEndian)
                : put<std::int32_t>(bytes, static_cast<std::int32_t>(v), o.bigEndian);
    };
    long long offset = 0;
    for (const TestCell& c : m.cells) {
        for (int v : c.nodes) connText += std::to_string(v) + " ", putInt(connBytes, v);
        offset += c.nodes.size();
        offText += std::to_string(offset) + " ", putInt(offBytes, offset);
        typeText += std::to_string(c.vtkType) + " ", typeBytes += static_cast<char>(c.vtkType);
    }
    const char* ft = o.float64 ? "Float64" : "Float32";
    const char* it = o.int64 ? "Int64" : "Int32";
    std::string body = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"" +
                       std::string(o.bigEndian ? "BigEndian" : "LittleEndian") + "\" header_type=\"" +
                       (o.header64 ? "UInt64" : "UInt32") + "\"" +
                       (zlib ? " compressor=\"vtkZLibDataCompressor\"" : "") +
                       ">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"" + std::to_string(m.points.size()) +
                       "\" NumberOfCells=\"" + std::to_string(m.cells.size()) + "\">\n<Points>\n";
    body += array(nullptr, ft, 3, pointsText, pointsBytes);
    body += "</Points>\n<Cells>\n";
    body += array("connectivity", it, 1, connText, connBytes);
    body += array("offsets", it, 1, offText, offBytes);
    body += array("types", "UInt8", 1, typeText, typeBytes);
    body += "</Cells>\n</Piece>\n</UnstructuredGrid>\n";
    if (appended)
        body += std::string("<AppendedData encoding=\"") +
                (o.encoding == VtuEncoding::AppendedBase64 ? "base64" : "raw") + "\">\n_" + appendedData +
                "\n</AppendedData>\n";
    return body + "</VTKFile>\n";
}

// --- surface formats: the 12 boundary triangles of the box (outward normals) ---
inline std::vector<std::array<int, 3>> boxSurface() {
    return {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
            {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
}

inline std::string stlAscii(const TestMesh& m) {
    std::ostringstream s;
    s.precision(17);
    s << "solid box\n";
    for (const auto& t : boxSurface()) {
        s << "facet normal 0 0 0\nouter loop\n";
        for (int v : t) s << "vertex " << m.points[v][0] << " " << m.points[v][1] << " " << m.points[v][2] << "\n";
        s << "endloop\nendfacet\n";
    }
    s << "endsolid box\n";
    return s.str();
}

inline std::string stlBinary(const TestMesh& m) {
    std::string out(80, ' ');
    out.replace(0, 5, "solid");  // some writers start the binary header with "solid"
    put<std::uint32_t>(out, static_cast<std::uint32_t>(boxSurface().size()));
    for (const auto& t : boxSurface()) {
        for (int k = 0; k < 3; ++k) put<float>(out, 0.0f);
        for (int v : t)
            for (double x : m.points[v]) put<float>(out, static_cast<float>(x));
        put<std::uint16_t>(out, 0);
    }
    return out;
}

inline std::string obj(const TestMesh& m) {
    std::ostringstream s;
    s.precision(17);
    s << "# box\no box\n";
    for (const auto& p : m.points) s << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
    // Quads, to be triangulated by the reader
    const auto tris = boxSurface();
    for (std::size_t i = 0; i < tris.size(); i += 2)
        s << "f " << tris[i][0] + 1 << " " << tris[i][1] + 1 << " " << tris[i][2] + 1 << " " << tris[i + 1][2] + 1
          << "\n";
    return s.str();
}

// Binary PLY of the box surface, little- or big-endian, with double coordinates, an extra
// per-vertex property and an extra element, which the reader must read past.
inline std::string plyBinary(const TestMesh& m, bool bigEndian) {
    std::string s = std::string("ply\nformat ") + (bigEndian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\ncomment written by MeshWriters.h\nelement vertex " + std::to_string(m.points.size()) +
                    "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\nelement face " +
                    std::to_string(boxSurface().size()) + "\nproperty list uchar int vertex_indices\nelement edge 1\n"
                    "property int vertex1\nproperty int vertex2\nend_header\n";
    auto put = [&](auto value) {
        char bytes[sizeof(value)];
        std::memcpy(bytes, &value, sizeof(value));
        if (bigEndian) std::reverse(bytes, bytes + sizeof(value));  // the test host is little-endian
        s.append(bytes, sizeof(value));
    };
    for (const auto& p : m.points) {
        for (int k = 0; k < 3; ++k) put(static_cast<double>(p[k]));
        put(static_cast<std::uint8_t>(200));
    }
    for (const auto& t : boxSurface()) {
        put(static_cast<std::uint8_t>(3));
        for (int k = 0; k < 3; ++k) put(static_cast<std::int32_t>(t[k]));
    }
    put(std::int32_t{0});
    put(std::int32_t{1});
    return s;
}

inline std::string ply(const TestMesh& m) {
    std::ostringstream s;
    s.precision(17);
    s << "ply\nformat ascii 1.0\nelement vertex " << m.points.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << boxSurface().size()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (const auto& p : m.points) s << p[0] << " " << p[1] << " " << p[2] << "\n";
    for (const auto& t : boxSurface()) s << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
    return s.str();
}

}  // namespace soro::mesh::testing
