#pragma once
// What the soft-body solvers know about one body, fixed once the scene is built (numerics layer).
//
//   W(x)      = sum of the force fields' strain energies + 1/2 sum_i k_i (x_i - x_rest,i)^2
//   f_int(x)  = -dW/dx                     (elastic and rest-spring forces on the nodes, mN)
//   K(x)      = d2W/dx2                    (tangent stiffness, mN/mm)
//   Pi(x)     = W(x) - f_ext . x           (total potential energy, mN.mm)
// Equilibrium (Eq. 1 of the seed paper without actuators): r(x) = f_ext + f_int(x) = 0 on the free
// DOFs. Fixed DOFs (FixedConstraint) keep their value; vectors are 3n, node-major (3*node + axis).
#include "fem/ForceField.h"
#include "fem/SparseAssembler.h"
#include "fem/TetMass.h"

#include <Eigen/Core>

namespace soro::fem {

struct SoftBodyModel {
    int nodeCount = 0;
    std::vector<Tet> tetrahedra;                    // the element pattern shared by force fields and masses
    // Not owned. Each one's elements are tetrahedra of `tetrahedra`: all of them, or a subset (a
    // stiffer layer) in any order; their energies, forces and stiffnesses add up.
    std::vector<const ForceField*> forceFields;
    Eigen::VectorXd lumpedMass;                     // 3n, kg per DOF (empty: no mass)
    const MeshMatrixMass* consistentMass = nullptr; // used instead of lumpedMass in M when set and not lumped
    std::vector<int> fixedDofs;                     // 3*node + axis
    Eigen::VectorXd restPositions;                  // 3n, mm (for rest springs)
    Eigen::VectorXd restSpringStiffness;            // 3n, mN/mm per DOF (empty: none)
    std::vector<NodePair> couplings;                // node pairs coupled outside the tetrahedra (a cavity's pressure stiffness), in the pattern

    int size() const { return 3 * nodeCount; }
    bool hasMass() const { return lumpedMass.size() > 0; }
    // true when every force field's force is the gradient of its energy (ForceField::hasPotential):
    // then f_int = -dW/dx and Pi(x) is a merit function for Newton's line search.
    bool hasPotential() const;
    // Strain energy W(x) (+infinity where a force field is undefined, e.g. an inverted NeoHookean element).
    double calcStrainEnergy(const Eigen::VectorXd& x) const;
    // f = f_int(x); throws what the force fields throw (InvertedElementError).
    void calcInternalForce(const Eigen::VectorXd& x, Eigen::VectorXd& f) const;
    // df = (df_int/dx)(x) v, the exact derivative of f_int along v (ForceField::addForceDerivative,
    // + the rest springs), for Newton on the exact Jacobian.
    void calcForceDerivative(const Eigen::VectorXd& x, const Eigen::VectorXd& v, Eigen::VectorXd& df) const;
    // A = kScale * K(x) (+ the rest springs), into an assembler built by makeAssembler() (values set, not added).
    // positive: the force fields' positive semi-definite approximations instead of the exact K.
    void assembleStiffness(const Eigen::VectorXd& x, double kScale, SparseAssembler& A, bool positive = false) const;
    // The tangent for quasi-static Newton iterations (ForceField::addNewtonStiffness, + the rest
    // springs), into an assembler built by makeAssembler() (values set, not added).
    // projected: each element block projected onto its positive semi-definite part
    // (projectOntoPositive), for where the tangent is indefinite: closer to the exact Jacobian than
    // the positive approximations (R K0 R^T), so that Newton on the exact one (GMRES) converges
    // in few products with it as the preconditioner.
    void assembleNewtonStiffness(const Eigen::VectorXd& x, SparseAssembler& A, bool projected = false) const;
    // Both of the above at the same x (kScale 1, exact K) in one pass over each force field's elements.
    void assembleStiffnessAndForce(const Eigen::VectorXd& x, SparseAssembler& A, Eigen::VectorXd& f) const;
    // The assembler of this body's pattern and fixed DOFs.
    SparseAssembler makeAssembler() const;
    // Zeroes the fixed DOFs of v.
    void zeroFixed(Eigen::VectorXd& v) const;
    // The first tetrahedron inverted at x (det F <= 0, F = Ds Dm^-1: the current edge matrix Ds has
    // a determinant of the opposite sign to the rest one, or zero), or -1; its det F in J. One
    // determinant per element (rest elements have det Dm > 0: TetElements checks it at load).
    int findInvertedElement(const Eigen::VectorXd& x, double& J) const;
};

}  // namespace soro::fem
