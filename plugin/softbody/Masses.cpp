#include "softbody/Masses.h"

#include "core/Scene.h"
#include "softbody/MechanicalObject.h"
#include "softbody/MeshTopology.h"

namespace soro {

namespace {
void addPerNode(const std::vector<double>& nodeMass, Eigen::VectorXd& m) {
    for (size_t i = 0; i < nodeMass.size(); ++i) m.segment<3>(3 * i).array() += nodeMass[i];
}

// One mass per soft body: the first mass component of the node owns it.
void requireOnlyMass(const Component& mass) {
    for (const auto& c : mass.getNode()->getComponents()) {
        if (c.get() == &mass) return;
        if (dynamic_cast<const SoftMass*>(c.get()))
            mass.fail("the node already has a mass; give one mass component per soft body (the first is " + c->describe() + ")");
    }
}
}  // namespace

void UniformMass::init(Scene& scene) {
    requireOnlyMass(*this);
    int n = findNodeMechanicalObject(*this, scene).getNodeCount();
    if (totalMass.isSet() == vertexMass.isSet()) fail("give exactly one of totalMass and vertexMass");
    nodeMass_ = totalMass.isSet() ? fem::calcUniformTotalMass(n, totalMass.get()) : fem::calcUniformVertexMass(n, vertexMass.get());
}

void UniformMass::addLumpedMass(Eigen::VectorXd& m) const { addPerNode(nodeMass_, m); }

void MeshMatrixMass::init(Scene& scene) {
    requireOnlyMass(*this);
    MechanicalObject& body = findNodeMechanicalObject(*this, scene);
    const MeshSource* mesh = &findNodeTetrahedra(*this, scene);
    size_t n = massDensity.get().size();
    if (n != 1 && n != mesh->getTetrahedra().size())
        fail(massDensity, "expected 1 value or one per tetrahedron (" + std::to_string(mesh->getTetrahedra().size()) + "), got " +
                              std::to_string(n));
    try {
        mass_ = std::make_unique<fem::MeshMatrixMass>(fem::TetElements(body.getRestPositions(), mesh->getTetrahedra()),
                                                      massDensity.get(), lumping.get());
    } catch (const std::invalid_argument& e) {
        fail(e.what());
    }
}

void MeshMatrixMass::addLumpedMass(Eigen::VectorXd& m) const { addPerNode(mass_->calcLumpedMass(), m); }

}  // namespace soro
