#include "mesh/SurfaceReader.h"

#include "mesh/Cursor.h"
#include "mesh/MeshBuilder.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <array>
#include <map>
#include <utility>
#include <vector>

namespace soro::mesh::detail {

namespace {

// Bytes of one PLY scalar type, 0 if the name is not one.
std::size_t plyTypeSize(std::string_view type) {
    static const std::pair<const char*, std::size_t> types[] = {
        {"char", 1},  {"uchar", 1},  {"int8", 1},   {"uint8", 1},  {"short", 2},   {"ushort", 2},
        {"int16", 2}, {"uint16", 2}, {"int", 4},    {"uint", 4},   {"int32", 4},   {"uint32", 4},
        {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
    for (const auto& [name, size] : types)
        if (type == name) return size;
    return 0;
}

// Checks a PLY header before assimp sees the file: assimp 5.2 spins for minutes on some malformed
// headers (found by fuzzing), and reserves memory by the element counts. Every header line must be
// a known statement, every type known, and every element's count must fit in the rest of the
// file (at least its fixed-size properties in binary, two bytes per value in ASCII).
void checkPlyHeader(std::string_view content, const std::string& path) {
    Cursor file(content, path);
    file.expect("ply", "the PLY signature");
    file.skipLine();
    bool ascii = false, formatSeen = false;
    std::vector<std::pair<long long, std::size_t>> elements;  // count, minimum bytes per item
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
            formatSeen = true;
        } else if (keyword == "element") {
            header.token("the PLY element name");
            elements.push_back({header.integer("the PLY element count"), 0});
            if (elements.back().first < 0) failAt("negative PLY element count");
        } else if (keyword == "property") {
            if (elements.empty()) failAt("PLY property before any element");
            std::string_view type = header.token("the PLY property type");
            std::size_t bytes = 0;
            if (type == "list") {
                const std::string_view countType = header.token("the PLY list count type");
                type = header.token("the PLY list item type");
                if (!plyTypeSize(countType)) failAt("unknown PLY type '" + std::string(countType) + "'");
                bytes = plyTypeSize(countType);
            } else {
                bytes = plyTypeSize(type);
            }
            if (!plyTypeSize(type)) failAt("unknown PLY type '" + std::string(type) + "'");
            header.token("the PLY property name");
            elements.back().second += ascii ? 2 : bytes;
        } else {
            failAt("unknown PLY header statement '" + std::string(keyword) + "'");
        }
        if (header.skipSpace()) failAt("unexpected '" + std::string(header.token("")) + "' at the end of the PLY header line");
    }
    if (!formatSeen) file.fail("PLY header without a format line");
    std::size_t needed = 0;
    for (const auto& [count, bytes] : elements) {
        if (bytes == 0) continue;
        needed += file.count(count, bytes, "a PLY element") * bytes;
        if (needed > file.remaining()) file.fail("the PLY elements need more bytes than the file has");
    }
}

}  // namespace

VolumeMesh readSurface(std::string_view content, const std::string& path, const std::string& format) {
    if (format == "ply") checkPlyHeader(content, path);
    // Let assimp parse the bytes, telling it the sniffed format. No post-processing: Debian's
    // assimp 5.2 aborts in its triangulation (an ai_assert) on some malformed PLY files (found by
    // fuzzing); joining vertices and triangulating are done below instead.
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFileFromMemory(content.data(), content.size(), 0, format.c_str());
    if (!scene) fail(path, "cannot read the " + format + " file: " + importer.GetErrorString());

    // Concatenate the meshes: vertices with identical coordinates joined (STL repeats them in every
    // facet), polygons fanned into triangles (0, k, k+1), points and lines dropped.
    MeshBuilder builder(path, format);
    VolumeMesh& mesh = builder.mesh();
    std::map<std::array<double, 3>, int> joined;
    std::vector<int> index;  // assimp vertex -> point
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* part = scene->mMeshes[m];
        index.assign(part->mNumVertices, 0);
        for (unsigned v = 0; v < part->mNumVertices; ++v) {
            const aiVector3D& p = part->mVertices[v];
            const std::array<double, 3> key{p.x, p.y, p.z};
            auto [it, added] = joined.emplace(key, static_cast<int>(mesh.points.size()));
            if (added) mesh.points.emplace_back(key[0], key[1], key[2]);
            index[v] = it->second;
        }
        auto point = [&](unsigned v) {
            if (v >= part->mNumVertices)
                fail(path, "a face refers to vertex " + std::to_string(v) + " of a mesh with " + std::to_string(part->mNumVertices));
            return index[v];
        };
        for (unsigned f = 0; f < part->mNumFaces; ++f) {
            const aiFace& face = part->mFaces[f];
            if (face.mNumIndices >= 3 && face.mIndices) {
                for (unsigned k = 1; k + 1 < face.mNumIndices; ++k)
                    mesh.triangles.push_back({point(face.mIndices[0]), point(face.mIndices[k]), point(face.mIndices[k + 1])});
            } else if (face.mNumIndices == 2) {
                builder.drop({"line", "lines"});
            } else {
                builder.drop({"point", "points"});
            }
        }
    }
    return builder.finish();
}

}  // namespace soro::mesh::detail
