#include "solver/SoftBodySolver.h"

#include "core/Scene.h"
#include "softbody/MechanicalObject.h"
#include "softbody/SoftBodyParts.h"
#include "solver/SparseLDLSolver.h"

#include <algorithm>

namespace soro {

void SoftBodySolver::init(Scene& scene) {
    body_ = &findNodeMechanicalObject(*this, scene);
    const int n = body_->getNodeCount();
    model_.nodeCount = n;
    model_.restPositions = body_->getRestPositions();
    externalForce_ = Eigen::VectorXd::Zero(3 * n);
    Eigen::VectorXd lumped = Eigen::VectorXd::Zero(3 * n), springs = Eigen::VectorXd::Zero(3 * n);
    bool hasMass = false, hasSprings = false;
    int solvers = 0;

    // Gather the node's components by role (each initialised first).
    for (const auto& c : getNode()->getComponents()) {
        Component& part = *c;
        if (dynamic_cast<SoftBodySolver*>(&part)) ++solvers;
        if (&part == this || dynamic_cast<SoftBodySolver*>(&part) || dynamic_cast<SoftBodyDriver*>(&part)) {
            if (dynamic_cast<SoftBodyDriver*>(&part)) drivenByConstraints_ = true;
            continue;
        }
        scene.requireInitialized(part);
        if (auto* ff = dynamic_cast<const SoftForceField*>(&part)) {
            const fem::TetForceField& field = ff->getForceField();
            if (model_.tetrahedra.empty()) model_.tetrahedra = field.getElements().getTetrahedra();
            else if (model_.tetrahedra != field.getElements().getTetrahedra())
                part.fail("its tetrahedra differ from those of the other force fields of the node");
            model_.forceFields.push_back(&field);
        }
        if (auto* mass = dynamic_cast<const SoftMass*>(&part)) {
            mass->addLumpedMass(lumped);
            model_.consistentMass = mass->getConsistentMass();
            hasMass = true;
        }
        if (auto* load = dynamic_cast<const SoftLoad*>(&part)) load->addExternalForce(externalForce_);
        if (auto* projection = dynamic_cast<const SoftProjection*>(&part)) projection->addFixedDofs(model_.fixedDofs);
        if (auto* rest = dynamic_cast<const SoftRestSprings*>(&part)) {
            rest->addRestStiffness(springs);
            hasSprings = true;
        }
        if (auto* linear = dynamic_cast<const SparseLDLSolver*>(&part)) blasThreads_ = linear->blasThreads.get();
    }
    if (solvers > 1) fail("the node has several soft-body solvers; keep one");
    if (model_.forceFields.empty() && !hasSprings)
        fail("the node has no force field (add a TetrahedronFEMForceField or TetrahedronHyperelasticFEMForceField)");
    std::sort(model_.fixedDofs.begin(), model_.fixedDofs.end());
    model_.fixedDofs.erase(std::unique(model_.fixedDofs.begin(), model_.fixedDofs.end()), model_.fixedDofs.end());
    if (hasMass) model_.lumpedMass = lumped;
    if (hasSprings) model_.restSpringStiffness = springs;

    // Gravity on the lumped masses: f = m g.
    if (hasMass) {
        const Vec3 g = getNode()->getGravity();
        for (int i = 0; i < n; ++i) externalForce_.segment<3>(3 * i) += lumped.segment<3>(3 * i).cwiseProduct(g);
    }
}

}  // namespace soro
