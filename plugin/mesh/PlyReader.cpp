#include "mesh/PlyReader.h"

#include "mesh/Cursor.h"
#include "mesh/MeshBuilder.h"

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace soro::mesh::detail {

namespace {

struct PlyProperty {
    std::string name;
    ScalarType type = ScalarType::Float32;  // the item type for a list
    bool list = false;
    ScalarType countType = ScalarType::UInt8;
};

struct PlyElement {
    std::string name;
    long long count = 0;
    int line = 0;
    std::vector<PlyProperty> properties;
};

std::optional<ScalarType> plyType(std::string_view name) {
    static const std::pair<const char*, ScalarType> types[] = {
        {"char", ScalarType::Int8},     {"int8", ScalarType::Int8},       {"uchar", ScalarType::UInt8},
        {"uint8", ScalarType::UInt8},   {"short", ScalarType::Int16},     {"int16", ScalarType::Int16},
        {"ushort", ScalarType::UInt16}, {"uint16", ScalarType::UInt16},   {"int", ScalarType::Int32},
        {"int32", ScalarType::Int32},   {"uint", ScalarType::UInt32},     {"uint32", ScalarType::UInt32},
        {"float", ScalarType::Float32}, {"float32", ScalarType::Float32}, {"double", ScalarType::Float64},
        {"float64", ScalarType::Float64}};
    for (const auto& [text, type] : types)
        if (name == text) return type;
    return std::nullopt;
}

// The values of the body, in the file's encoding.
class PlyValues {
public:
    PlyValues(Cursor& cursor, bool ascii, bool swap) : cursor_(cursor), ascii_(ascii), swap_(swap) {}

    double real(ScalarType type, const char* what) {
        if (ascii_) return cursor_.real(what);
        switch (type) {
            case ScalarType::Int8: return cursor_.binary<std::int8_t>(swap_, what);
            case ScalarType::UInt8: return cursor_.binary<std::uint8_t>(swap_, what);
            case ScalarType::Int16: return cursor_.binary<std::int16_t>(swap_, what);
            case ScalarType::UInt16: return cursor_.binary<std::uint16_t>(swap_, what);
            case ScalarType::Int32: return cursor_.binary<std::int32_t>(swap_, what);
            case ScalarType::UInt32: return cursor_.binary<std::uint32_t>(swap_, what);
            case ScalarType::Float32: return cursor_.binary<float>(swap_, what);
            default: return cursor_.binary<double>(swap_, what);
        }
    }
    // An integer value (list counts, vertex indices; the header allows only integer types there).
    long long integer(ScalarType type, const char* what) {
        if (ascii_) return cursor_.integer(what);
        return static_cast<long long>(real(type, what));
    }
    // Bytes one value needs at least (a digit in ASCII).
    std::size_t minBytes(ScalarType type) const { return ascii_ ? 1 : sizeOf(type); }

private:
    Cursor& cursor_;
    bool ascii_, swap_;
};

}  // namespace

VolumeMesh readPly(std::string_view content, const std::string& path) {
    // --- header ---
    Cursor file(content, path);
    file.expect("ply", "the PLY signature");
    file.skipLine();
    bool ascii = false, bigEndian = false, formatSeen = false;
    std::vector<PlyElement> elements;
    for (;;) {
        if (file.remaining() == 0) file.fail("PLY header without end_header");
        const int line = file.line();
        Cursor header = file.restOfLine();
        if (!header.skipSpace()) continue;
        const std::string_view keyword = header.token("a PLY header line");
        auto failAt = [&](const std::string& message) { fail(path + ":" + std::to_string(line), message); };
        if (keyword == "end_header") break;
        if (keyword == "comment" || keyword == "obj_info") continue;
        if (keyword == "format") {
            const std::string_view format = header.token("the PLY format");
            if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
                failAt("unknown PLY format '" + std::string(format) + "'");
            header.token("the PLY format version");
            ascii = format == "ascii";
            bigEndian = format == "binary_big_endian";
            formatSeen = true;
        } else if (keyword == "element") {
            PlyElement element;
            element.name = header.token("the PLY element name");
            element.count = header.integer("the PLY element count");
            element.line = line;
            if (element.count < 0) failAt("negative PLY element count");
            elements.push_back(std::move(element));
        } else if (keyword == "property") {
            if (elements.empty()) failAt("PLY property before any element");
            PlyProperty property;
            std::string_view type = header.token("the PLY property type");
            if (type == "list") {
                const std::string_view countType = header.token("the PLY list count type");
                const std::optional<ScalarType> counted = plyType(countType);
                if (!counted) failAt("unknown PLY type '" + std::string(countType) + "'");
                if (isFloating(*counted)) failAt("a PLY list count must have an integer type, not '" + std::string(countType) + "'");
                property.list = true;
                property.countType = *counted;
                type = header.token("the PLY list item type");
            }
            const std::optional<ScalarType> scalar = plyType(type);
            if (!scalar) failAt("unknown PLY type '" + std::string(type) + "'");
            property.type = *scalar;
            property.name = header.token("the PLY property name");
            elements.back().properties.push_back(std::move(property));
        } else {
            failAt("unknown PLY header statement '" + std::string(keyword) + "'");
        }
        if (header.skipSpace()) failAt("unexpected '" + std::string(header.token("")) + "' at the end of the PLY header line");
    }
    if (!formatSeen) file.fail("PLY header without a format line");
    PlyValues values(file, ascii, bigEndian == hostIsLittleEndian());

    // Each element's count must fit in the rest of the file (its fixed-size values at least)
    // before anything is reserved.
    std::size_t needed = 0;
    for (const PlyElement& e : elements) {
        std::size_t bytes = 0;
        for (const PlyProperty& p : e.properties) bytes += values.minBytes(p.list ? p.countType : p.type);
        if (bytes == 0) continue;
        needed += file.count(e.count, bytes, "a PLY element") * bytes;
        if (needed > file.remaining()) file.fail("the PLY elements need more bytes than the file has");
    }

    // --- body ---
    MeshBuilder builder(path, "ply");
    VolumeMesh& mesh = builder.mesh();
    std::vector<int> polygon;
    for (const PlyElement& e : elements) {
        // The properties soro uses: vertex x, y, z; the face's index list.
        int coordinate[3] = {-1, -1, -1}, indices = -1;
        for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
            const PlyProperty& p = e.properties[k];
            if (e.name == "vertex" && !p.list)
                for (int c = 0; c < 3; ++c)
                    if (p.name == std::string(1, "xyz"[c])) coordinate[c] = k;
            if (e.name == "face" && p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
                if (isFloating(p.type)) fail(path + ":" + std::to_string(e.line), "PLY face indices must have an integer type");
                indices = k;
            }
        }
        if (e.name == "vertex")
            for (int c = 0; c < 3; ++c)
                if (coordinate[c] < 0) fail(path + ":" + std::to_string(e.line), std::string("PLY element 'vertex' has no property '") + "xyz"[c] + "'");
        if (e.name == "face" && indices < 0)
            fail(path + ":" + std::to_string(e.line), "PLY element 'face' has no list property 'vertex_indices'");
        if (e.properties.empty()) continue;  // nothing to read, whatever its count
        if (e.name == "vertex") mesh.points.reserve(static_cast<std::size_t>(e.count));

        for (long long item = 0; item < e.count; ++item) {
            Eigen::Vector3d point = Eigen::Vector3d::Zero();
            for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
                const PlyProperty& p = e.properties[k];
                if (!p.list) {
                    const double value = values.real(p.type, "a PLY value");
                    for (int c = 0; c < 3; ++c)
                        if (k == coordinate[c]) point[c] = value;
                    continue;
                }
                const long long n = values.integer(p.countType, "a PLY list count");
                file.count(n, values.minBytes(p.type), "PLY list entries");
                if (k == indices) polygon.clear();
                for (long long j = 0; j < n; ++j) {
                    if (k != indices) {
                        values.real(p.type, "a PLY list entry");
                        continue;
                    }
                    const long long index = values.integer(p.type, "a PLY vertex index");
                    if (index < 0 || index > std::numeric_limits<int>::max())
                        file.fail("PLY face " + std::to_string(item) + " refers to vertex " + std::to_string(index));
                    polygon.push_back(static_cast<int>(index));
                }
                if (k != indices) continue;
                builder.addPolygon(polygon);
            }
            if (e.name == "vertex") mesh.points.push_back(point);
        }
    }
    return builder.finish();
}

}  // namespace soro::mesh::detail
