#include "constraint/SurfacePressureConstraint.h"

#include "constraint/BarycentricMapping.h"
#include "core/Scene.h"
#include "softbody/MechanicalObject.h"
#include "softbody/MeshTopology.h"

#include <algorithm>
#include <map>

namespace soro {

void SurfacePressureConstraint::init(Scene& scene) {
    bindPoints(scene);
    // The triangles: given, or those of the node's surface mesh.
    std::vector<fem::Triangle> given;
    if (triangles.isSet()) {
        const std::vector<int>& flat = triangles.get();
        if (flat.size() % 3 != 0) fail(triangles, "expected 3 point indices per triangle, got " + std::to_string(flat.size()) + " numbers");
        for (size_t k = 0; k < flat.size(); k += 3) given.push_back({flat[k], flat[k + 1], flat[k + 2]});
    } else {
        const MeshSource* mesh = findNodeMesh(*this, scene);
        if (!mesh) fail(triangles, "no triangles: give them (e.g. triangles=\"@loader.triangles\") or put the cavity's surface mesh loader in the node");
        given = mesh->getTriangles();
    }
    if (given.empty()) fail(triangles, "the cavity has no triangles");
    const int n = points_.size();
    for (const fem::Triangle& t : given)
        for (int i : t)
            if (i < 0 || i >= n)
                fail(triangles, "point index " + std::to_string(i) + " is out of range (" + points_.getPointsObject().describe() + " has " +
                                    std::to_string(n) + " points)");
    // Closed and consistently oriented (fem/CavityVolume.h).
    const fem::SurfaceCheck check = fem::checkClosedSurface(given);
    if (check.degenerateTriangles > 0 || !check.consistent || (!check.closed && !allowOpen.get()))
        fail(triangles, "the cavity's surface is not a closed, consistently oriented surface: " + check.describe +
                            (check.consistent && check.degenerateTriangles == 0
                                 ? " (if it is open on purpose, e.g. cut by symmetry planes through the origin, give allowOpen=\"true\")"
                                 : ""));
    if (check.closed && allowOpen.get()) fail(allowOpen, "the surface is closed: remove allowOpen");
    if (flipNormal.get())
        for (fem::Triangle& t : given) std::swap(t[1], t[2]);

    // The points the triangles use, renumbered 0..k-1 in ascending order.
    selected_.clear();
    for (const fem::Triangle& t : given) selected_.insert(selected_.end(), t.begin(), t.end());
    std::sort(selected_.begin(), selected_.end());
    selected_.erase(std::unique(selected_.begin(), selected_.end()), selected_.end());
    std::vector<int> local(n, -1);
    for (size_t k = 0; k < selected_.size(); ++k) local[selected_[k]] = static_cast<int>(k);
    surface_.clear();
    for (const fem::Triangle& t : given) surface_.push_back({local[t[0]], local[t[1]], local[t[2]]});

    // V0 > 0 with the normals out of the air.
    Eigen::VectorXd rest(3 * selected_.size());
    for (size_t k = 0; k < selected_.size(); ++k) rest.segment<3>(3 * k) = points_.getRestPositions()[selected_[k]];
    restVolume_ = fem::calcCavityVolume(surface_, rest);
    if (!(restVolume_ > 0))
        fail(flipNormal.get() ? static_cast<const AttributeBase&>(flipNormal) : triangles,
             "the cavity's volume at rest is " + formatValue(restVolume_) + " mm3: its triangles' normals point into the air" +
                 (flipNormal.get() ? " once flipped: remove flipNormal" : " (soro's convention is out of the air): give flipNormal=\"true\""));
    volume.set(restVolume_);
    if (minPressure.get() > maxPressure.get())
        fail(maxPressure, "contradictory limits: minPressure (" + formatValue(minPressure.get()) + ") > maxPressure (" + formatValue(maxPressure.get()) + ")");
    if (minVolumeGrowth.get() > maxVolumeGrowth.get())
        fail(maxVolumeGrowth, "contradictory limits: minVolumeGrowth (" + formatValue(minVolumeGrowth.get()) + ") > maxVolumeGrowth (" +
                                  formatValue(maxVolumeGrowth.get()) + ")");

    // The body DOFs the points move (the stiffness's support).
    std::vector<int> nodes;
    for (int k = 0; k < static_cast<int>(selected_.size()); ++k) forEachNodeOf(k, [&](int node, double) { nodes.push_back(node); });
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    stiffnessDofs_.clear();
    for (int node : nodes)
        for (int axis = 0; axis < 3; ++axis) stiffnessDofs_.push_back(3 * node + axis);
}

Eigen::VectorXd SurfacePressureConstraint::calcSurfacePositions(const Eigen::VectorXd& x) const {
    std::vector<Vec3> all;
    points_.calcPositions(x, all);
    Eigen::VectorXd p(3 * selected_.size());
    for (size_t k = 0; k < selected_.size(); ++k) p.segment<3>(3 * k) = all[selected_[k]];
    return p;
}

double SurfacePressureConstraint::calcMeasure(const Eigen::VectorXd& x) const { return fem::calcCavityVolume(surface_, calcSurfacePositions(x)); }

Eigen::VectorXd SurfacePressureConstraint::calcPointRow(const Eigen::VectorXd& x) const {
    return fem::calcCavityVolumeGradient(surface_, calcSurfacePositions(x));
}

template <class Use>
void SurfacePressureConstraint::forEachNodeOf(int k, Use&& use) const {
    const int i = selected_[static_cast<size_t>(k)];
    const BarycentricMapping* mapping = points_.getMapping();
    if (!mapping) return use(i, 1.0);
    const fem::Tet& tet = mapping->getEmbedding().getTetrahedron(i);
    const Eigen::Vector4d& w = mapping->getEmbedding().getWeights(i);
    for (int a = 0; a < 4; ++a)
        if (w[a] != 0) use(tet[a], w[a]);
}

void SurfacePressureConstraint::forEachStiffnessBlock(const Eigen::VectorXd& x, double pressure,
                                                      const std::function<void(int, int, const Eigen::Matrix3d&)>& add) const {
    // -p d2V/dx2: each point block B_ab mapped as w_u w_v B_ab onto the nodes (u, v) that move a and b.
    fem::forEachCavityVolumeHessianBlock(surface_, calcSurfacePositions(x), [&](int a, int b, const Eigen::Matrix3d& B) {
        forEachNodeOf(a, [&](int u, double wu) { forEachNodeOf(b, [&](int v, double wv) { add(u, v, -pressure * wu * wv * B); }); });
    });
}

void SurfacePressureConstraint::addStiffnessCouplings(const Component& body, std::vector<fem::NodePair>& pairs) const {
    if (&points_.getBody() != &body) return;
    std::vector<fem::NodePair> mine;
    forEachStiffnessBlock(points_.getBody().getRestPositions(), 1.0, [&](int u, int v, const Eigen::Matrix3d&) {
        if (u < v) mine.push_back({u, v});
    });
    std::sort(mine.begin(), mine.end());
    mine.erase(std::unique(mine.begin(), mine.end()), mine.end());
    pairs.insert(pairs.end(), mine.begin(), mine.end());
}

void SurfacePressureConstraint::calcGeometricStiffness(const Eigen::VectorXd& x, double pressure, Eigen::Ref<Eigen::MatrixXd> J,
                                                       Eigen::Ref<Eigen::MatrixXd> G) const {
    // J selects the support's DOFs; G holds the blocks there.
    J.setZero();
    for (size_t r = 0; r < stiffnessDofs_.size(); ++r) J(static_cast<Eigen::Index>(r), stiffnessDofs_[r]) = 1;
    std::map<int, int> slot;  // support node -> its block in G
    for (size_t r = 0; r < stiffnessDofs_.size(); r += 3) slot[stiffnessDofs_[r] / 3] = static_cast<int>(r / 3);
    G.setZero();
    forEachStiffnessBlock(x, pressure, [&](int u, int v, const Eigen::Matrix3d& B) { G.block<3, 3>(3 * slot.at(u), 3 * slot.at(v)) += B; });
}

}  // namespace soro
