#include "softbody/TetrahedronFEMForceField.h"

#include "core/Scene.h"
#include "fem/CorotationalTetrahedronFEM.h"
#include "fem/HyperelasticTetrahedronFEM.h"
#include "fem/LinearTetrahedronFEM.h"
#include "softbody/MechanicalObject.h"
#include "softbody/MeshTopology.h"

namespace soro {

namespace {

// The rest shape of the node's body and the node's tetrahedra, checked against each other.
fem::TetElements nodeElements(const Component& user, Scene& scene) {
    MechanicalObject& body = findNodeMechanicalObject(user, scene);
    const MeshSource* mesh = &findNodeTetrahedra(user, scene);
    if (static_cast<int>(mesh->getPositions().size()) != body.getNodeCount())
        user.fail("the mesh has " + std::to_string(mesh->getPositions().size()) + " nodes but " + body.describe() + " has " +
                  std::to_string(body.getNodeCount()));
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
