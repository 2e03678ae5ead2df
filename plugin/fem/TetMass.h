#pragma once
// Nodal masses of tetrahedral bodies (numerics layer, no Simbody). Units: kg, mm; a density is
// in kg/mm^3 (1000 kg/m^3 = 1e-6 kg/mm^3).
//
// Uniform mass (SOFA's UniformMass): every node gets the same mass, given per node (vertexMass)
// or as the body total (totalMass / n).
//
// Mesh mass (SOFA's MeshMatrixMass) of linear tetrahedra with density rho:
//   consistent element matrix  M_e,ab = rho V0 / 20 (1 + d_ab) I3   (a, b = 0..3; sums to rho V0)
//   lumped (row sums)          m_a   += rho V0 / 4 for each node a of the element
#include "fem/TetElements.h"

namespace soro::fem {

// n nodes of mass vertexMass each (kg). Throws std::invalid_argument unless vertexMass > 0.
std::vector<double> calcUniformVertexMass(int numNodes, double vertexMass);
// n nodes sharing totalMass (kg) equally. Throws std::invalid_argument unless totalMass > 0, n > 0.
std::vector<double> calcUniformTotalMass(int numNodes, double totalMass);

class MeshMatrixMass {
public:
    // massDensity (kg/mm^3): one value or one per element; throws std::invalid_argument unless > 0.
    // With lumping the mass matrix is diagonal (the row sums of the consistent one).
    MeshMatrixMass(TetElements elements, const ElementValues& massDensity, bool lumping);

    bool isLumped() const { return lumping_; }
    const TetElements& getElements() const { return elements_; }
    // sum_e rho_e V0_e (kg)
    double calcTotalMass() const;
    // Lumped nodal masses m_a = sum over elements of rho V0 / 4 (kg), whatever the lumping flag.
    std::vector<double> calcLumpedMass() const;
    // Mass matrix as 12x12 element blocks (kg): consistent rho V0/20 (1 + d_ab) I3, or with
    // lumping the diagonal rho V0/4 I12.
    void addMassMatrix(ElementMatrixSink& M) const;

private:
    TetElements elements_;
    std::vector<double> density_;
    bool lumping_;
};

}  // namespace soro::fem
