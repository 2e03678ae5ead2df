#include "io/registerComponents.h"

#include "io/MeshLoader.h"
#include "io/WriteState.h"

namespace soro {

void registerIoComponents(Registry& r) {
    r.setModule("io");
    r.add<MeshLoader>("MeshLoader", "Reads a Gmsh, VTK, VTU, STL, OBJ or PLY mesh (format from the content) and transforms it");
    r.addAlias("MeshVTKLoader", "MeshLoader");
    r.addAlias("MeshGmshLoader", "MeshLoader");
    r.addAlias("MeshSTLLoader", "MeshLoader");
    r.addAlias("MeshOBJLoader", "MeshLoader");
    r.add<WriteState>("WriteState", "Writes the state of its node's components as CSV at every (or every N-th) sample");
}

}  // namespace soro
