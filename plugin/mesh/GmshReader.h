#pragma once
// Reader of Gmsh .msh files (internal header): format 2.2 and 4.1, ASCII and binary.
// $Nodes and $Elements are read (4.1: entity blocks); other sections are skipped. Node tags may
// be non-contiguous: they are mapped to 0-based indices in the order of the $Nodes section.
// Element type 4 (4-node tetrahedron) and 2 (3-node triangle) are kept, others dropped and counted.
#include "mesh/MeshReader.h"

#include <string_view>

namespace soro::mesh::detail {

VolumeMesh readGmsh(std::string_view content, const std::string& path);

}  // namespace soro::mesh::detail
