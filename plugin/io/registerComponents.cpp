#include "io/registerComponents.h"

#include "io/GridMesh.h"
#include "io/MeshLoader.h"
#include "io/VTKExporter.h"
#include "io/WriteState.h"

namespace soro {

void registerIoComponents(Registry& r) {
    r.setModule("io");
    r.add<MeshLoader>("MeshLoader", "Reads a Gmsh, VTK, VTU, STL, OBJ or PLY mesh (format from the content) and transforms it");
    r.addAlias("MeshVTKLoader", "MeshLoader");
    r.addAlias("MeshGmshLoader", "MeshLoader");
    r.addAlias("MeshSTLLoader", "MeshLoader");
    r.addAlias("MeshOBJLoader", "MeshLoader");
    r.add<GridMesh>("GridMesh", "Generates a tetrahedral mesh of a box (nx x ny x nz cells, 6 tetrahedra each), used like a MeshLoader");
    r.add<WriteState>("WriteState", "Writes its node's soft body, or the rigid bodies of its subtree, as CSV every N samples or at the end");
    r.add<VTKExporter>("VTKExporter", "Writes its node's soft body as VTK .vtu files (positions, displacement, von Mises) and a .pvd collection");
}

}  // namespace soro
