#pragma once
// VTK cells shared by the legacy and the XML readers (internal header).
#include "mesh/MeshBuilder.h"

#include <string>
#include <vector>

namespace soro::mesh::detail {

// Cells in the VTK 5.1 / XML layout: cell i has the nodes connectivity[offsets[i] .. offsets[i+1]).
struct VtkCellArrays {
    std::vector<long long> offsets;  // numCells + 1 entries, offsets[0] = 0
    std::vector<long long> connectivity;
    std::vector<long long> types;  // VTK cell type of each cell (10 tetra, 5 triangle, ...)
};

// VTK cell type codes that are kept
constexpr long long vtkTriangle = 5;
constexpr long long vtkTetra = 10;

// Fills offsets and connectivity from the legacy "CELLS n size" list "k i0 .. ik-1 k i0 ...".
void splitCountPrefixed(const std::vector<long long>& list, std::size_t numCells, VtkCellArrays& cells,
                        const std::string& path, const char* section);

// Checks the arrays and adds the tetrahedra and triangles to the builder, dropping the other cells.
// Node indices are local to a piece of `numPoints` points starting at point `pointBase`.
void addVtkCells(MeshBuilder& builder, const VtkCellArrays& cells, std::size_t pointBase, std::size_t numPoints);

}  // namespace soro::mesh::detail
