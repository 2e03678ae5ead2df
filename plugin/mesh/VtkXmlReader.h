#pragma once
// Reader of VTK XML UnstructuredGrid files (.vtu; internal header). DataArrays may be
// format="ascii", "binary" (base64 with a UInt32 or UInt64 size header per header_type, optionally
// compressed with compressor="vtkZLibDataCompressor") or "appended" (raw or base64 AppendedData),
// of any VTK scalar type and either byte_order. Several Pieces are concatenated.
#include "mesh/MeshReader.h"

#include <string_view>

namespace soro::mesh::detail {

VolumeMesh readVtkXml(std::string_view content, const std::string& path);

}  // namespace soro::mesh::detail
