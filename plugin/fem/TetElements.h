#pragma once
// Rest geometry of a linear tetrahedral mesh, shared by every tetrahedral force field and the
// mass (numerics layer, no Simbody). Precomputed once at construction.
//
// For a tetrahedron with rest nodes X0..X3 and current nodes x0..x3 (mm):
//   Dm = [X1-X0, X2-X0, X3-X0]        rest edge matrix,   V0 = det(Dm) / 6 > 0   (mm^3)
//   Ds = [x1-x0, x2-x0, x3-x0]        current edge matrix
//   F  = Ds Dm^-1 = sum_a x_a g_a^T    deformation gradient (constant per element)
//   g_a = grad N_a: g_1..g_3 are the rows of Dm^-1, g_0 = -(g_1 + g_2 + g_3)   (1/mm)
// An element with energy V0 psi(F) then has (P = d psi/dF, first Piola-Kirchhoff stress, kPa)
//   nodal forces      f_a = -V0 P g_a                                           (mN)
//   stiffness block   K_ab,ik = V0 sum_JL g_aJ (dP_iJ/dF_kL) g_bL                (mN/mm)
// dP/dF is stored as a 9x9 matrix on column-major vec(F): index i + 3 J for F_iJ.
#include "fem/ForceField.h"
#include "fem/Material.h"

namespace soro::fem {

// Per-element rest quantities.
struct TetRest {
    Mat3 Dm;      // rest edge matrix (mm)
    Mat3 DmInv;   // its inverse (1/mm); row a-1 is g_a for a = 1..3
    Eigen::Matrix<double, 3, 4> G;  // shape-function gradients, column a = g_a (1/mm)
    double volume = 0;  // V0 (mm^3)
};

// The edge vectors d[a] = x_{a+1} - x_0 of tetrahedron t at positions X (flat 3n), for the
// kernels that work on raw arrays (the columns of Ds).
inline void loadEdgeVectors(const double* X, const Tet& t, double (&d)[3][3]) {
    for (int a = 0; a < 3; ++a)
        for (int i = 0; i < 3; ++i) d[a][i] = X[3 * t[a + 1] + i] - X[3 * t[0] + i];
}

class TetElements {
public:
    // Throws std::invalid_argument if a node index is out of range or an element is degenerate or
    // negatively oriented (V0 <= 1e-12 |Dm|^3), naming the element.
    TetElements(const std::vector<Vec3>& restPositions, std::vector<Tet> tetrahedra);
    // Same with the rest positions as a flat 3n vector (node-major).
    TetElements(const Eigen::Ref<const Eigen::VectorXd>& restPositions, std::vector<Tet> tetrahedra);

    int getNumNodes() const { return static_cast<int>(rest_.size()); }
    int getNumElements() const { return static_cast<int>(tets_.size()); }
    const std::vector<Vec3>& getRestPositions() const { return rest_; }
    Eigen::VectorXd getRestVector() const;  // flat 3n
    const std::vector<Tet>& getTetrahedra() const { return tets_; }
    const Tet& getTet(int e) const { return tets_[e]; }
    const TetRest& getRest(int e) const { return data_[e]; }
    double getTotalVolume() const;  // sum of V0 (mm^3)

    // Throws std::invalid_argument if v is not 3n long (`what` names the vector).
    void checkSize(Eigen::Index size, const char* what) const;
    // Deformation gradient F = Ds Dm^-1 of element e at positions x (3n).
    Mat3 calcDeformationGradient(const Eigen::Ref<const Eigen::VectorXd>& x, int e) const;
    // max_e max_ij |F_e(x) - reference_e| (one reference F per element), in one pass.
    double calcLargestDeformationChange(const Eigen::Ref<const Eigen::VectorXd>& x, const std::vector<Mat3>& reference) const;
    // f_a += -V0 P g_a for the four nodes of element e.
    void addElementForce(int e, const Mat3& P, Eigen::Ref<Eigen::VectorXd> f) const;
    // K_e = V0 B^T (dP/dF) B (12x12, node-major over getTet(e)), using g_0 = -(g_1+g_2+g_3).
    void calcElementStiffness(int e, const Mat9& dPdF, Mat12& Ke) const;

private:
    std::vector<Vec3> rest_;
    std::vector<Tet> tets_;
    std::vector<TetRest> data_;
};

// The contraction behind calcElementStiffness, for any gradients: with g = [g_1 g_2 g_3] (columns,
// g_0 = -(g_1+g_2+g_3)) and a 9x9 tangent A on column-major vec (index i + 3J),
//   Ke_ab,ik = V0 sum_JL g_aJ A(i+3J, k+3L) g_bL      (12x12, node-major; A need not be symmetric,
// but only the blocks a <= b are computed and the others are their transposes, so Ke is symmetric
// exactly when A(iJ,kL) = A(kL,iJ), as for every tangent d2psi/dF2).
void contractElementTangent(const Mat9& A, const Mat3& g, double V0, Mat12& Ke);

}  // namespace soro::fem
