#pragma once
// Something that provides a tetrahedral mesh to the components of its node: a MeshLoader, or a
// MeshTopology (SOFA's `src="@loader"` idiom). Values are valid after the provider's init().
#include "core/Attribute.h"
#include "fem/ForceField.h"

namespace soro {

class MeshSource {
public:
    virtual ~MeshSource() = default;
    virtual const std::vector<Vec3>& getPositions() const = 0;       // mm
    virtual const std::vector<fem::Tet>& getTetrahedra() const = 0;  // 0-based
    virtual const std::vector<std::array<int, 3>>& getTriangles() const = 0;
};

// Flat index lists (4 per tetrahedron, 3 per triangle) <-> arrays, for the scene attributes.
std::vector<int> flattenTetrahedra(const std::vector<fem::Tet>& tets);
std::vector<int> flattenTriangles(const std::vector<std::array<int, 3>>& triangles);

}  // namespace soro
