#pragma once
// Collects the result of one reader (internal header): points, kept cells and the tally of
// dropped cells, then checks every cell's node indices and produces the VolumeMesh.
#include "mesh/MeshReader.h"

#include <string>
#include <vector>

namespace soro::mesh::detail {

// The name of a kind of dropped cell, e.g. {"hexahedron", "hexahedra"}.
struct CellName {
    std::string singular;
    std::string plural;
};

class MeshBuilder {
public:
    MeshBuilder(std::string path, std::string format);

    VolumeMesh& mesh() { return mesh_; }
    const std::string& path() const { return path_; }
    // Counts `count` cells of one kind that are neither tetrahedra nor triangles.
    void drop(const CellName& name, int count = 1);
    // A surface polygon (point indices in order): 3 or more vertices are fanned into triangles
    // (0, k, k+1); 2 are dropped as a line, fewer as a point.
    void addPolygon(const std::vector<int>& nodes);
    // Fills the dropped-cell summary and checks that every cell refers to an existing point.
    VolumeMesh finish();

private:
    std::string path_;
    VolumeMesh mesh_;
    std::vector<std::pair<CellName, int>> dropped_;  // in order of first appearance
};

// Throws MeshError "<path>: <kind> <i> (nodes a b c d) refers to node n, but the mesh has m points"
// for the first cell with an index outside [0, numPoints).
template <std::size_t N>
void checkNodeIndices(const std::vector<std::array<int, N>>& cells, std::size_t numPoints, const char* kind,
                      const std::string& path);

}  // namespace soro::mesh::detail
