#pragma once
// Small-strain isotropic linear elasticity on linear tetrahedra (SOFA's TetrahedronFEMForceField
// method "small"). Numerics layer, no Simbody.
//
// With u = x - x0 the nodal displacement, H = grad u = F - I and eps = sym(H):
//   W = 1/2 u^T K0 u = sum_e V0 (mu eps:eps + lambda/2 tr(eps)^2)     (mN.mm)
//   f = -K0 u: per element f_a = -V0 sigma g_a, sigma = 2 mu eps + lambda tr(eps) I   (mN)
//   K = K0 constant: K0_ab = V0 (lambda g_a g_b^T + mu g_b g_a^T + mu (g_a.g_b) I)    (mN/mm)
// Not rotation invariant: a rigid rotation produces spurious forces (use the corotational model).
#include "fem/TetForceField.h"

namespace soro::fem {

class LinearTetrahedronFEM : public TetForceField {
public:
    // One Lame pair per element (see Material.h). Throws std::invalid_argument on a size mismatch.
    LinearTetrahedronFEM(TetElements elements, std::vector<Lame> lame);
    // From rest positions (mm), tetrahedra, E (kPa) and nu: one value or one per element.
    LinearTetrahedronFEM(const std::vector<Vec3>& rest, const std::vector<Tet>& tets, const ElementValues& youngModulus,
                         const ElementValues& poissonRatio);
    // Same with the rest positions as a flat 3n vector (mm).
    LinearTetrahedronFEM(const Eigen::VectorXd& rest, const std::vector<Tet>& tets, const ElementValues& youngModulus,
                         const ElementValues& poissonRatio);

    const std::vector<Lame>& getLame() const { return lame_; }

protected:
    double calcEnergyDensity(int e, const Mat3& F) const override;
    Mat3 calcFirstPiola(int e, const Mat3& F) const override;
    Mat9 calcTangent(int e, const Mat3& F) const override;
    // Von Mises of the small-strain stress sigma.
    double calcElementVonMises(int e, const Mat3& F) const override;

private:
    std::vector<Lame> lame_;
};

}  // namespace soro::fem
