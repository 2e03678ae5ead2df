// libFuzzer target for one mesh reader, chosen at compile time (tests/fuzz/CMakeLists.txt):
//   SORO_FUZZ_GMSH        Gmsh 2.2 / 4.1, ASCII and binary
//   SORO_FUZZ_VTK_LEGACY  VTK legacy, ASCII and BINARY
//   SORO_FUZZ_VTK_XML     VTK XML UnstructuredGrid: ascii, base64, zlib, appended
//   SORO_FUZZ_SURFACE     the whole content-sniffing entry point (readMeshContent), seeded with
//                         STL, OBJ and PLY files: the format checks before assimp and its wrapper
// followed by the validation MeshLoader applies (validateMesh, reorienting). The one accepted
// failure is a MeshError (a message naming the file); anything else is a finding.
#include "mesh/GmshReader.h"
#include "mesh/MeshReader.h"
#include "mesh/VtkLegacyReader.h"
#include "mesh/VtkXmlReader.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace {

soro::mesh::VolumeMesh readInput(std::string_view bytes) {
    using namespace soro::mesh::detail;
#if defined(SORO_FUZZ_GMSH)
    return readGmsh(bytes, "fuzz.msh");
#elif defined(SORO_FUZZ_VTK_LEGACY)
    return readVtkLegacy(bytes, "fuzz.vtk");
#elif defined(SORO_FUZZ_VTK_XML)
    return readVtkXml(bytes, "fuzz.vtu");
#elif defined(SORO_FUZZ_SURFACE)
    return soro::mesh::readMeshContent(bytes, "fuzz");
#else
#error "define one SORO_FUZZ_<reader>"
#endif
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        soro::mesh::VolumeMesh mesh = readInput(std::string_view(reinterpret_cast<const char*>(data), size));
        soro::mesh::validateMesh(mesh, "fuzz", true);
    } catch (const soro::mesh::MeshError&) {
    }
    return 0;
}
