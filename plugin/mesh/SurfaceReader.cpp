#include "mesh/SurfaceReader.h"

#include "mesh/Cursor.h"
#include "mesh/MeshBuilder.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

namespace soro::mesh::detail {

VolumeMesh readSurface(std::string_view content, const std::string& path, const std::string& format) {
    // Let assimp parse the bytes, telling it the sniffed format
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFileFromMemory(
        content.data(), content.size(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices, format.c_str());
    if (!scene) fail(path, "cannot read the " + format + " file: " + importer.GetErrorString());

    // Concatenate the meshes: vertices, then the triangles; points and lines are dropped
    MeshBuilder builder(path, format);
    VolumeMesh& mesh = builder.mesh();
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* part = scene->mMeshes[m];
        const int base = static_cast<int>(mesh.points.size());
        for (unsigned v = 0; v < part->mNumVertices; ++v) {
            const aiVector3D& p = part->mVertices[v];
            mesh.points.emplace_back(p.x, p.y, p.z);
        }
        for (unsigned f = 0; f < part->mNumFaces; ++f) {
            const aiFace& face = part->mFaces[f];
            if (face.mNumIndices == 3)
                mesh.triangles.push_back({base + static_cast<int>(face.mIndices[0]),
                                          base + static_cast<int>(face.mIndices[1]),
                                          base + static_cast<int>(face.mIndices[2])});
            else if (face.mNumIndices == 2)
                builder.drop({"line", "lines"});
            else if (face.mNumIndices == 1)
                builder.drop({"point", "points"});
            else
                builder.drop({"polygon", "polygons"});
        }
    }
    return builder.finish();
}

}  // namespace soro::mesh::detail
