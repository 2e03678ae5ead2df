#include "softbody/TetrahedronFEMForceField.h"

#include "core/Scene.h"
#include "fem/CorotationalTetrahedronFEM.h"
#include "fem/HyperelasticTetrahedronFEM.h"
#include "fem/LinearTetrahedronFEM.h"
#include "softbody/MechanicalObject.h"
#include "softbody/MeshTopology.h"

#include <algorithm>

namespace soro {

namespace {

std::string formatPoint(const Vec3& p) { return formatValue(p.x()) + " " + formatValue(p.y()) + " " + formatValue(p.z()); }

// A force field in a child node of its body: its mesh numbers the body's nodes, so its positions
// are the body's, at rest (after the MechanicalObject's transform) or as in the mesh of the body's
// node (before it, e.g. both position="@loader.position"), to 1e-9 of the body's size.
void checkSameNodes(const Component& user, const MeshSource& mesh, const MechanicalObject& body, Scene& scene) {
    const std::vector<Vec3>& points = mesh.getPositions();
    const Eigen::VectorXd& rest = body.getRestPositions();
    std::string ambiguity;  // no single mesh in the body's node: compare with the rest positions only
    const MeshSource* bodyMesh = findNodeMesh(body, scene, ambiguity);
    const bool withBodyMesh = bodyMesh && bodyMesh->getPositions().size() == points.size();
    Vec3 lo = rest.head<3>(), hi = lo;
    for (int i = 0; i < body.getNodeCount(); ++i) lo = lo.cwiseMin(rest.segment<3>(3 * i)), hi = hi.cwiseMax(rest.segment<3>(3 * i));
    const double tolerance = 1e-9 * std::max((hi - lo).norm(), 1.0);
    for (size_t i = 0; i < points.size(); ++i) {
        const Vec3 atRest = rest.segment<3>(3 * static_cast<Eigen::Index>(i));
        if ((points[i] - atRest).norm() <= tolerance) continue;
        if (withBodyMesh && (points[i] - bodyMesh->getPositions()[i]).norm() <= tolerance) continue;
        user.fail("node " + std::to_string(i) + " of its node's mesh is at (" + formatPoint(points[i]) + ") but node " + std::to_string(i) +
                  " of " + body.describe() + " is at (" + formatPoint(atRest) +
                  ") at rest: a force field in a child node uses the body's nodes (e.g. position=\"@../loader.position\")");
    }
}

// The rest shape of the body (the MechanicalObject of the node, or of the nearest ancestor node for
// a force field in a child node) and the node's tetrahedra, checked against each other.
fem::TetElements nodeElements(const Component& user, Scene& scene) {
    MechanicalObject& body = findBodyMechanicalObject(user, scene);
    const MeshSource* mesh = &findNodeTetrahedra(user, scene);
    const bool inChildNode = body.getNode() != user.getNode();
    if (static_cast<int>(mesh->getPositions().size()) != body.getNodeCount())
        user.fail("the mesh has " + std::to_string(mesh->getPositions().size()) + " nodes but " + body.describe() + " has " +
                  std::to_string(body.getNodeCount()) +
                  (inChildNode ? " (in " + body.getNode()->getPath() +
                                     "): a force field in a child node numbers the tetrahedra with the body's nodes, so its mesh holds "
                                     "all of them (e.g. position=\"@../loader.position\")"
                               : std::string()));
    if (inChildNode) checkSameNodes(user, *mesh, body, scene);
    try {
        return fem::TetElements(body.getRestPositions(), mesh->getTetrahedra());
    } catch (const std::invalid_argument& e) {
        user.fail(e.what());
    }
}

// Per-element values: one for all or one per tetrahedron.
void checkPerElement(const Component& user, const Attr<std::vector<double>>& values, int elements) {
    size_t n = values.get().size();
    if (n != 1 && n != static_cast<size_t>(elements))
        user.fail(values, "expected 1 value or one per tetrahedron (" + std::to_string(elements) + "), got " + std::to_string(n));
}

}  // namespace

void TetrahedronFEMForceField::init(Scene& scene) {
    fem::TetElements elements = nodeElements(*this, scene);
    checkPerElement(*this, youngModulus, elements.getNumElements());
    checkPerElement(*this, poissonRatio, elements.getNumElements());
    std::vector<fem::Lame> lame = fem::lameFromYoungPoisson(youngModulus.get(), poissonRatio.get(), elements.getNumElements());
    // The choices, parsed once
    using Co = fem::CorotationalTetrahedronFEM;
    const Co::Formulation kind = formulation.get() == "energy" ? Co::Formulation::Energy : Co::Formulation::Sofa;
    if (method.get() == "small") {
        if (kind != Co::Formulation::Sofa)
            fail(formulation, "method=\"small\" has no corotational formulation: remove formulation=\"" + formulation.get() +
                                  "\" or use method=\"large\" or \"polar\"");
        forceField_ = std::make_unique<fem::LinearTetrahedronFEM>(std::move(elements), lame);
        return;
    }
    forceField_ = std::make_unique<Co>(std::move(elements), lame, method.get() == "large" ? Co::Method::Large : Co::Method::Polar, kind);
}

void TetrahedronHyperelasticFEMForceField::init(Scene& scene) {
    fem::TetElements elements = nodeElements(*this, scene);
    const int n = elements.getNumElements();
    bool young = youngModulus.isSet() || poissonRatio.isSet(), shear = mu.isSet() || bulk.isSet();
    if (young == shear) fail("give either youngModulus and poissonRatio, or mu and bulk");
    std::vector<fem::Lame> lame;
    if (young) {
        if (!youngModulus.isSet() || !poissonRatio.isSet()) fail("youngModulus and poissonRatio go together");
        checkPerElement(*this, youngModulus, n);
        checkPerElement(*this, poissonRatio, n);
        lame = fem::lameFromYoungPoisson(youngModulus.get(), poissonRatio.get(), n);
    } else {
        if (!mu.isSet() || !bulk.isSet()) fail("mu and bulk go together");
        checkPerElement(*this, mu, n);
        checkPerElement(*this, bulk, n);
        try {
            lame = fem::lameFromShearBulk(mu.get(), bulk.get(), n);
        } catch (const std::invalid_argument& e) {
            fail(bulk, e.what());
        }
    }
    auto kind = material.get() == "NeoHookean" ? fem::HyperelasticTetrahedronFEM::Material::NeoHookean
                                               : fem::HyperelasticTetrahedronFEM::Material::StVenantKirchhoff;
    forceField_ = std::make_unique<fem::HyperelasticTetrahedronFEM>(std::move(elements), std::move(lame), kind);
}

}  // namespace soro
