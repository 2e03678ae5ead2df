#include "io/MeshLoader.h"

#include "core/Scene.h"
#include "mesh/MeshReader.h"

namespace soro {

std::vector<int> flattenTetrahedra(const std::vector<fem::Tet>& tets) {
    std::vector<int> flat;
    flat.reserve(4 * tets.size());
    for (const auto& t : tets) flat.insert(flat.end(), t.begin(), t.end());
    return flat;
}

std::vector<int> flattenTriangles(const std::vector<std::array<int, 3>>& triangles) {
    std::vector<int> flat;
    flat.reserve(3 * triangles.size());
    for (const auto& t : triangles) flat.insert(flat.end(), t.begin(), t.end());
    return flat;
}

std::string MeshLoader::getResolvedPath() const { return filename.getLocation().resolvePath(filename.get()); }

void MeshLoader::init(Scene& scene) {
    mesh::VolumeMesh mesh;
    mesh::ValidationReport report;
    try {
        mesh = mesh::readMesh(getResolvedPath());
        report = mesh::validateMesh(mesh, getResolvedPath(), reorient.get());
    } catch (const mesh::MeshError& e) {
        fail(filename, e.what());
    }
    if (report.reoriented > 0)
        scene.addNote(getLocation(), describe() + ": reoriented " + std::to_string(report.reoriented) + " inverted tetrahedra");
    mesh::transformPoints(mesh.points, scale.get() * scale3d.get(), rotation.get(), translation.get());
    if (mesh.droppedCells > 0)
        scene.addNote(getLocation(), describe() + ": kept " + std::to_string(mesh.tetrahedra.size()) + " tetrahedra and " +
                                         std::to_string(mesh.triangles.size()) + " triangles, dropped " +
                                         std::to_string(mesh.droppedCells) + " other cells (" + mesh.droppedSummary + ")");
    tets_ = mesh.tetrahedra;
    triangles_ = mesh.triangles;
    position.set(std::move(mesh.points));
    tetrahedra.set(flattenTetrahedra(tets_));
    triangles.set(flattenTriangles(triangles_));
}

}  // namespace soro
