#pragma once
// The roles a component can play for the soft body of its node. A solver (StaticSolver,
// EulerImplicitSolver) gathers the components of its node by role into one fem::SoftBodyModel.
#include "fem/SparseAssembler.h"
#include "fem/TetForceField.h"
#include "fem/TetMass.h"

#include <Eigen/Core>

namespace soro {

class Component;

// Elastic force field on the node's tetrahedra (TetrahedronFEMForceField, ...).
class SoftForceField {
public:
    virtual ~SoftForceField() = default;
    virtual const fem::TetForceField& getForceField() const = 0;
};

// Mass of the nodes (UniformMass, MeshMatrixMass).
class SoftMass {
public:
    virtual ~SoftMass() = default;
    // m (3n, kg per DOF) += this mass, lumped.
    virtual void addLumpedMass(Eigen::VectorXd& m) const = 0;
    // The consistent mass, when the component has one (not lumped); nullptr otherwise.
    virtual const fem::MeshMatrixMass* getConsistentMass() const { return nullptr; }
};

// Constant loads (ConstantForceField). Gravity is added by the solver from the node context.
class SoftLoad {
public:
    virtual ~SoftLoad() = default;
    virtual void addExternalForce(Eigen::VectorXd& f) const = 0;  // f (3n, mN) += load
};

// Boundary conditions that remove DOFs (FixedConstraint).
class SoftProjection {
public:
    virtual ~SoftProjection() = default;
    virtual void addFixedDofs(std::vector<int>& dofs) const = 0;  // 3*node + axis
};

// Terms of the body's operator outside its tetrahedra, added by the constraint solver (a cavity's
// pressure stiffness couples the nodes around neighbouring surface points): their node pairs go
// into the body's sparse pattern. `body`: the body whose pattern is built (a component adds pairs
// only when it acts on that body).
class SoftStiffnessCouplings {
public:
    virtual ~SoftStiffnessCouplings() = default;
    virtual void addStiffnessCouplings(const Component& body, std::vector<fem::NodePair>& pairs) const = 0;
};

// Springs to the rest shape (RestShapeSpringsForceField): k (3n, mN/mm per DOF) += stiffness.
class SoftRestSprings {
public:
    virtual ~SoftRestSprings() = default;
    virtual void addRestStiffness(Eigen::VectorXd& k) const = 0;
};

}  // namespace soro
