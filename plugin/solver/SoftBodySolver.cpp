#include "solver/SoftBodySolver.h"

#include "core/Scene.h"
#include "softbody/BodyForceFields.h"
#include "softbody/MechanicalObject.h"
#include "softbody/SoftBodyParts.h"
#include "solver/SparseLDLSolver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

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
    // The force fields: the node's, and those of child nodes without a MechanicalObject on some of
    // the body's tetrahedra (softbody/BodyForceFields.h); the body's tetrahedra are the pattern.
    BodyForceFields fields = findBodyForceFields(*body_, scene);
    model_.tetrahedra = std::move(fields.tetrahedra);
    for (const BodyForceField& f : fields.fields) model_.forceFields.push_back(f.field);
    // Couplings of the operator outside the tetrahedra (SoftStiffnessCouplings), from the node and below.
    std::vector<const Node*> nodes{getNode()};
    for (size_t k = 0; k < nodes.size(); ++k) {
        for (const auto& c : nodes[k]->getComponents())
            if (auto* coupling = dynamic_cast<const SoftStiffnessCouplings*>(c.get())) {
                scene.requireInitialized(*c);
                coupling->addStiffnessCouplings(*body_, model_.couplings);
            }
        for (const auto& child : nodes[k]->getChildren()) nodes.push_back(child.get());
    }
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

namespace soro {

namespace {

// v with `digits` significant digits, for messages.
std::string formatShort(double v, int digits) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
    return buffer;
}

// "(1.5, nan, 0)": the 3 values of a node.
std::string formatTriple(const Eigen::VectorXd& v, Eigen::Index node) {
    return "(" + formatShort(v[3 * node], 6) + ", " + formatShort(v[3 * node + 1], 6) + ", " + formatShort(v[3 * node + 2], 6) + ")";
}

}  // namespace

void SoftBodySolver::checkSolvedState(const Eigen::VectorXd& x, const Eigen::VectorXd& v, const Component& solvedBy) const {
    // Non-finite values: the first node, and how many values in all.
    auto requireFinite = [&](const Eigen::VectorXd& values, const char* what, const char* unit) {
        if (values.allFinite()) return;
        Eigen::Index first = 0;
        while (std::isfinite(values[first])) ++first;
        const long count = static_cast<long>((!values.array().isFinite()).count());
        throw std::runtime_error(solvedBy.describe() + ": the solved state of " + body_->describe() + " is not finite: " + what +
                                 " of node " + std::to_string(first / 3) + " = " + formatTriple(values, first / 3) + " " + unit + " (" +
                                 std::to_string(count) + " non-finite values); the solve diverged (a load too large for the mesh, "
                                 "or a time step too long?)");
    };
    requireFinite(x, "position", "mm");
    requireFinite(v, "velocity", "mm/s");
    // Inverted elements.
    double J = 0;
    const int e = model_.findInvertedElement(x, J);
    if (e >= 0) {
        const fem::Tet& t = model_.tetrahedra[static_cast<size_t>(e)];
        const std::string element = "tetrahedron " + std::to_string(e) + " (nodes " + std::to_string(t[0]) + " " + std::to_string(t[1]) +
                                    " " + std::to_string(t[2]) + " " + std::to_string(t[3]) + ")";
        // Finite positions so large that the element's volume overflows: diverged too.
        if (!std::isfinite(J))
            throw std::runtime_error(solvedBy.describe() + ": the solved state of " + body_->describe() + " is not finite: the volume of " +
                                     element + " overflows (positions up to " + formatShort(x.cwiseAbs().maxCoeff(), 3) +
                                     " mm); the solve diverged (a load too large for the mesh, or a time step too long?)");
        throw std::runtime_error(solvedBy.describe() + ": " + element + " of " + body_->describe() +
                                 " is inverted in the solved state (det F = " + formatShort(J, 3) +
                                 "); the deformation is beyond what the mesh can represent (a load too large, or a time step too long?)");
    }
}

}  // namespace soro
