#pragma once
// Reader of STL surface meshes (ASCII and binary) through assimp (internal header); PLY and OBJ
// have readers of their own (PlyReader.h, ObjReader.h).
// Points and triangles only (polygons are triangulated, identical vertices joined); the file is
// read from memory with the format named by the content sniffer, not by the file extension.
#include "mesh/MeshReader.h"

#include <string_view>

namespace soro::mesh::detail {

// `format` is "stl".
VolumeMesh readSurface(std::string_view content, const std::string& path, const std::string& format);

}  // namespace soro::mesh::detail
