#include "mesh/MeshBuilder.h"

#include "mesh/Cursor.h"

namespace soro::mesh::detail {

// Space-separated node indices of one cell, for messages
template <std::size_t N>
static std::string nodeList(const std::array<int, N>& cell) {
    std::string s;
    for (std::size_t k = 0; k < N; ++k) s += (k ? " " : "") + std::to_string(cell[k]);
    return s;
}

template <std::size_t N>
void checkNodeIndices(const std::vector<std::array<int, N>>& cells, std::size_t numPoints, const char* kind,
                      const std::string& path) {
    for (std::size_t i = 0; i < cells.size(); ++i)
        for (int node : cells[i])
            if (node < 0 || static_cast<std::size_t>(node) >= numPoints)
                fail(path, std::string(kind) + " " + std::to_string(i) + " (nodes " + nodeList(cells[i]) +
                               ") refers to node " + std::to_string(node) + ", but the mesh has " +
                               std::to_string(numPoints) + " points");
}

template void checkNodeIndices<3>(const std::vector<std::array<int, 3>>&, std::size_t, const char*, const std::string&);
template void checkNodeIndices<4>(const std::vector<std::array<int, 4>>&, std::size_t, const char*, const std::string&);

MeshBuilder::MeshBuilder(std::string path, std::string format) : path_(std::move(path)) {
    mesh_.format = std::move(format);
}

void MeshBuilder::addPolygon(const std::vector<int>& nodes) {
    if (nodes.size() >= 3) {
        for (std::size_t k = 1; k + 1 < nodes.size(); ++k) mesh_.triangles.push_back({nodes[0], nodes[k], nodes[k + 1]});
    } else if (nodes.size() == 2) {
        drop({"line", "lines"});
    } else {
        drop({"point", "points"});
    }
}

void MeshBuilder::drop(const CellName& name, int count) {
    mesh_.droppedCells += count;
    for (auto& [n, c] : dropped_)
        if (n.singular == name.singular) {
            c += count;
            return;
        }
    dropped_.push_back({name, count});
}

VolumeMesh MeshBuilder::finish() {
    // Summary "12 hexahedra, 1 line" in order of first appearance
    std::string summary;
    for (const auto& [name, c] : dropped_)
        summary += (summary.empty() ? "" : ", ") + std::to_string(c) + " " + (c == 1 ? name.singular : name.plural);
    mesh_.droppedSummary = summary;
    // Every kept cell must refer to an existing point
    checkNodeIndices(mesh_.tetrahedra, mesh_.points.size(), "tetrahedron", path_);
    checkNodeIndices(mesh_.triangles, mesh_.points.size(), "triangle", path_);
    return std::move(mesh_);
}

}  // namespace soro::mesh::detail
