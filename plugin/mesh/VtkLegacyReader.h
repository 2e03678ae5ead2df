#pragma once
// Reader of VTK legacy files (internal header): "# vtk DataFile Version x.y", ASCII or BINARY
// (big-endian), DATASET UNSTRUCTURED_GRID (CELLS in the classic count-prefixed layout or the
// VTK 5.1 OFFSETS/CONNECTIVITY layout, CELL_TYPES) or POLYDATA (POLYGONS, LINES, VERTICES,
// TRIANGLE_STRIPS). Reading stops at POINT_DATA / CELL_DATA: attributes are not needed.
#include "mesh/MeshReader.h"

#include <string_view>

namespace soro::mesh::detail {

VolumeMesh readVtkLegacy(std::string_view content, const std::string& path);

}  // namespace soro::mesh::detail
