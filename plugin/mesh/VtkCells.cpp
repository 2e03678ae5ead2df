#include "mesh/VtkCells.h"

#include "mesh/Cursor.h"

namespace soro::mesh::detail {

// Name of a dropped VTK cell type, for the summary
static CellName vtkCellName(long long type) {
    switch (type) {
    case 1:
        return {"vertex", "vertices"};
    case 2:
        return {"poly-vertex", "poly-vertices"};
    case 3:
        return {"line", "lines"};
    case 4:
        return {"polyline", "polylines"};
    case 6:
        return {"triangle strip", "triangle strips"};
    case 7:
        return {"polygon", "polygons"};
    case 8:
        return {"pixel", "pixels"};
    case 9:
        return {"quad", "quads"};
    case 11:
        return {"voxel", "voxels"};
    case 12:
        return {"hexahedron", "hexahedra"};
    case 13:
        return {"wedge", "wedges"};
    case 14:
        return {"pyramid", "pyramids"};
    case 21:
        return {"quadratic edge", "quadratic edges"};
    case 22:
        return {"quadratic triangle", "quadratic triangles"};
    case 23:
        return {"quadratic quad", "quadratic quads"};
    case 24:
        return {"quadratic tetrahedron", "quadratic tetrahedra"};
    case 25:
        return {"quadratic hexahedron", "quadratic hexahedra"};
    case 42:
        return {"polyhedron", "polyhedra"};
    default:
        return {"cell of VTK type " + std::to_string(type), "cells of VTK type " + std::to_string(type)};
    }
}

void splitCountPrefixed(const std::vector<long long>& list, std::size_t numCells, VtkCellArrays& cells,
                        const std::string& path, const char* section) {
    cells.offsets.assign(1, 0);
    cells.connectivity.clear();
    std::size_t pos = 0;
    for (std::size_t i = 0; i < numCells; ++i) {
        // Each cell is its node count followed by the nodes, all inside the announced size
        if (pos >= list.size())
            fail(path, std::string(section) + ": the list ends before cell " + std::to_string(i) + " of " +
                           std::to_string(numCells));
        long long k = list[pos++];
        if (k < 0 || static_cast<unsigned long long>(k) > list.size() - pos)
            fail(path, std::string(section) + ": cell " + std::to_string(i) + " announces " + std::to_string(k) +
                           " nodes, more than the list holds");
        cells.connectivity.insert(cells.connectivity.end(), list.begin() + pos, list.begin() + pos + k);
        pos += k;
        cells.offsets.push_back(static_cast<long long>(cells.connectivity.size()));
    }
    if (pos != list.size())
        fail(path, std::string(section) + ": the list size is " + std::to_string(list.size()) + " but its " +
                       std::to_string(numCells) + " cells use " + std::to_string(pos) + " entries");
}

void addVtkCells(MeshBuilder& builder, const VtkCellArrays& cells, std::size_t pointBase, std::size_t numPoints) {
    const std::string& path = builder.path();
    const std::size_t n = cells.types.size();
    if (cells.offsets.size() != n + 1)
        fail(path, "the file has " + std::to_string(n) + " cell types but " +
                       std::to_string(cells.offsets.empty() ? 0 : cells.offsets.size() - 1) + " cells");
    if (cells.offsets[0] != 0 || cells.offsets[n] != static_cast<long long>(cells.connectivity.size()))
        fail(path, "the cell offsets do not cover the " + std::to_string(cells.connectivity.size()) +
                       " connectivity entries");
    VolumeMesh& mesh = builder.mesh();
    for (std::size_t i = 0; i < n; ++i) {
        // The nodes of cell i, checked against the points of this piece
        const long long begin = cells.offsets[i], end = cells.offsets[i + 1];
        if (begin > end || end > static_cast<long long>(cells.connectivity.size()))
            fail(path, "cell " + std::to_string(i) + ": offsets are not increasing");
        const long long type = cells.types[i];
        const long long k = end - begin;
        if (type != vtkTetra && type != vtkTriangle) {
            builder.drop(vtkCellName(type));
            continue;
        }
        const long long expected = type == vtkTetra ? 4 : 3;
        if (k != expected)
            fail(path, "cell " + std::to_string(i) + " (VTK type " + std::to_string(type) + ") has " +
                           std::to_string(k) + " nodes, expected " + std::to_string(expected));
        std::array<int, 4> nodes{};
        for (long long j = 0; j < k; ++j) {
            long long v = cells.connectivity[begin + j];
            if (v < 0 || static_cast<unsigned long long>(v) >= numPoints)
                fail(path, "cell " + std::to_string(i) + " refers to point " + std::to_string(v) +
                               ", but the file has " + std::to_string(numPoints) + " points");
            nodes[j] = static_cast<int>(pointBase + v);
        }
        // Keep it as a tetrahedron or a triangle
        if (type == vtkTetra)
            mesh.tetrahedra.push_back(nodes);
        else
            mesh.triangles.push_back({nodes[0], nodes[1], nodes[2]});
    }
}

}  // namespace soro::mesh::detail
