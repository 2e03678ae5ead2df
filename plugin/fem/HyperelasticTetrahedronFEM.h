#pragma once
// Hyperelastic linear tetrahedra (compressible NeoHookean, St Venant-Kirchhoff), with the exact
// tangent stiffness. Numerics layer, no Simbody.
//
// Per element: energy V0 psi(F), F = Ds Dm^-1, J = det F, I1 = tr(F^T F), H = F^-T.
//
// NeoHookean (isochoric/volumetric split), C10 = mu/2, D1 = 2/K:
//   psi = C10 (J^-2/3 I1 - 3) + (J - 1)^2 / D1
//   P   = mu J^-2/3 (F - I1/3 H) + K J (J - 1) H
//   dP_iJ/dF_kL = mu J^-2/3 [d_ik d_JL - 2/3 (F_iJ H_kL + H_iJ F_kL) + 2/9 I1 H_iJ H_kL + I1/3 H_iL H_kJ]
//                 + K J (2J - 1) H_iJ H_kL - K J (J - 1) H_iL H_kJ
// Inverted-element policy (J <= 0, where psi is undefined): calcEnergy returns +infinity (a line
// search backs off), addForce/addStiffness throw InvertedElementError carrying the element index
// and J, calcVonMisesStress gives +infinity for that element, findInvertedElement(x) tells in
// advance. No NaN is ever returned.
//
// St Venant-Kirchhoff: E = (F^T F - I)/2, S = 2 mu E + lambda tr(E) I (second Piola-Kirchhoff)
//   psi = mu tr(E^2) + lambda/2 tr(E)^2,   P = F S
//   dP_iM/dF_kL = d_ik S_ML + mu ((F F^T)_ik d_ML + F_iL F_kM) + lambda F_iM F_kL
// Defined for every F (it does not resist inversion; its tangent is indefinite under compression).
//
// Positive tangent (addPositiveStiffness, what Newton uses where the exact tangent is indefinite:
// StVK under compression, NeoHookean beyond its stability range): the element-wise projection of
// each 12x12 element Hessian K_e onto the positive semi-definite cone,
//   K_e = V diag(l_1..l_12) V^T (Eigen::SelfAdjointEigenSolver),  K_e+ = V diag(max(l_i, 0)) V^T,
// the nearest PSD matrix to K_e in the Frobenius norm; K_e+ = K_e (unchanged) where no eigenvalue
// is below -1e-12 max|l_i| (the round-off of the three null translations). The
// sum of the K_e+ is PSD, so the Newton direction K+ dx = r is a descent direction of the total
// potential wherever K+ is definite on the free DOFs. Cost: one 12x12 eigensolve per element.
//
// Both reduce to linear elasticity at F = I: the tangent at rest equals Hooke's C (lambda =
// K - 2mu/3). Von Mises stress: of the Cauchy stress sigma = P F^T / J (+infinity if J <= 0).
#include "fem/TetForceField.h"

namespace soro::fem {

class HyperelasticTetrahedronFEM : public TetForceField {
public:
    enum class Material { NeoHookean, StVenantKirchhoff };

    // One Lame pair per element: from lameFromYoungPoisson(E, nu) or lameFromShearBulk(mu, K).
    // Throws std::invalid_argument on a size mismatch.
    HyperelasticTetrahedronFEM(TetElements elements, std::vector<Lame> lame, Material material);
    // From rest positions (mm), tetrahedra, E (kPa) and nu: one value or one per element.
    HyperelasticTetrahedronFEM(const std::vector<Vec3>& rest, const std::vector<Tet>& tets, Material material,
                               const ElementValues& youngModulus, const ElementValues& poissonRatio);
    // Same with the rest positions as a flat 3n vector (mm).
    HyperelasticTetrahedronFEM(const Eigen::VectorXd& rest, const std::vector<Tet>& tets, Material material,
                               const ElementValues& youngModulus, const ElementValues& poissonRatio);

    Material getMaterial() const { return material_; }
    const std::vector<Lame>& getLame() const { return lame_; }
    // The sum of the element-wise PSD projections K_e+ (above). Throws InvertedElementError as
    // addStiffness does (NeoHookean).
    void addPositiveStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const override;
    // Index of the first element with det F <= 0 at x, or -1.
    int findInvertedElement(const Eigen::Ref<const Eigen::VectorXd>& x) const;

protected:
    double calcEnergyDensity(int e, const Mat3& F) const override;
    Mat3 calcFirstPiola(int e, const Mat3& F) const override;
    Mat9 calcTangent(int e, const Mat3& F) const override;
    double calcElementVonMises(int e, const Mat3& F) const override;

private:
    std::vector<Lame> lame_;
    Material material_;
};

}  // namespace soro::fem
