#pragma once
// Reader of Wavefront OBJ surface meshes (internal header). The points are the `v x y z ...`
// statements (a weight w or a colour r g b after them is read and not used), the polygons the `f` statements, whose vertex references `i`, `i/t`,
// `i/t/n` or `i//n` are 1-based or, when negative, relative to the vertices read so far (-1 the
// last); polygons are fanned into triangles (0, k, k+1). `l` and `p` statements are dropped and
// counted; texture coordinates, normals, groups, objects, smoothing groups, materials and the
// free-form geometry statements are read past. Any other statement, a reference to a vertex that
// does not exist, or a coordinate that is not a number is a MeshError at its line.
//
// soro reads OBJ itself, not through assimp: assimp 5.2's OBJ reader zero-fills a 16 MiB buffer
// for every file (128 ms per file under AddressSanitizer, which made fuzzing it 8 inputs/s).
#include "mesh/MeshReader.h"

#include <string_view>

namespace soro::mesh::detail {

VolumeMesh readObj(std::string_view content, const std::string& path);

}  // namespace soro::mesh::detail
