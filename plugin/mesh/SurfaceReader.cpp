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

VolumeMesh readSurface(std::string_view content, const std::string& path, const std::string& format) {
    // Let assimp parse the bytes, telling it the sniffed format. No post-processing: Debian's
    // assimp 5.2 aborted in its triangulation (an ai_assert) on malformed files (found by fuzzing);
    // joining vertices and triangulating are done below instead.
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFileFromMemory(content.data(), content.size(), 0, format.c_str());
    if (!scene) fail(path, "cannot read the " + format + " file: " + importer.GetErrorString());

    // Concatenate the meshes: vertices with identical coordinates joined (STL repeats them in every
    // facet), polygons fanned into triangles (0, k, k+1), points and lines dropped.
    MeshBuilder builder(path, format);
    VolumeMesh& mesh = builder.mesh();
    std::map<std::array<double, 3>, int> joined;
    std::vector<int> index;  // assimp vertex -> point
    std::vector<int> polygon;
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
            polygon.clear();
            if (face.mNumIndices >= 3 && face.mIndices)
                for (unsigned k = 0; k < face.mNumIndices; ++k) polygon.push_back(point(face.mIndices[k]));
            else
                polygon.resize(face.mNumIndices == 2 ? 2 : 1);  // a line or a point: dropped, its indices unread
            builder.addPolygon(polygon);
        }
    }
    return builder.finish();
}

}  // namespace soro::mesh::detail
