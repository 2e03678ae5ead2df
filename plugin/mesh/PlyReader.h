#pragma once
// Reader of PLY surface meshes (internal header): ASCII, binary little- and big-endian.
// The header is checked line by line (known statements and types, every element count within the
// file) and the body is read exactly as the header declares it, element by element: the points
// are the `vertex` element's x, y, z (any scalar type), the polygons the `face` element's
// `vertex_indices` (or `vertex_index`) list, fanned into triangles (0, k, k+1); faces of one or
// two vertices are dropped and counted; other elements and properties (normals, colours, edges)
// are read past. Every list count is checked against the bytes left before it is used.
//
// soro reads PLY itself, not through assimp: on malformed PLY files assimp 5.2 spun for minutes,
// asked for 5-20 GB or aborted in an assertion (found by fuzz_surface; the inputs are in
// tests/fuzz/regressions/surface).
#include "mesh/MeshReader.h"

#include <string_view>

namespace soro::mesh::detail {

VolumeMesh readPly(std::string_view content, const std::string& path);

}  // namespace soro::mesh::detail
