#pragma once
// Isotropic elastic constants of tetrahedral force fields (numerics layer, no Simbody).
//
// Units: Young's modulus E, shear modulus mu, Lame lambda and bulk modulus K in kPa (= mN/mm^2);
// Poisson's ratio nu dimensionless. Conversions (textbook isotropic elasticity):
//   mu = E / (2 (1 + nu)),  lambda = E nu / ((1 + nu)(1 - 2 nu)),  K = E / (3 (1 - 2 nu)) = lambda + 2 mu / 3.
// Accepted range: E > 0 and 0 <= nu < 0.5 (equivalently mu > 0 and K >= 2 mu / 3).
//
// Small-strain Hooke law used by the linear and corotational models, with H a displacement
// gradient and eps = sym(H):
//   psi(H)   = mu eps:eps + lambda/2 tr(eps)^2           (energy density, kPa = mN.mm/mm^3)
//   sigma(H) = 2 mu eps + lambda tr(eps) I               (= d psi / d H, kPa)
//   C_iJkL   = lambda d_iJ d_kL + mu (d_ik d_JL + d_iL d_Jk)  (= d sigma_iJ / d H_kL)
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace soro::fem {

using Mat9 = Eigen::Matrix<double, 9, 9>;

// One value for every element, or one value per element.
class ElementValues {
public:
    ElementValues(double value) : values_{value} {}  // NOLINT: implicit on purpose
    ElementValues(std::vector<double> values) : values_(std::move(values)) {}  // NOLINT
    // Value of element e; a single value applies to all elements.
    double operator()(std::size_t e) const { return values_.size() == 1 ? values_[0] : values_[e]; }
    std::size_t size() const { return values_.size(); }
    // Throws std::invalid_argument unless size() is 1 or numElements; `what` names the quantity.
    void checkSize(std::size_t numElements, const char* what) const;

private:
    std::vector<double> values_;
};

// Lame constants of one element (kPa).
struct Lame {
    double mu = 0;
    double lambda = 0;
    double bulk() const { return lambda + 2.0 * mu / 3.0; }
};

// Per-element Lame constants from E and nu. Throws std::invalid_argument (naming the element and
// the value) if E <= 0, nu outside [0, 0.5), or a per-element list has the wrong size.
std::vector<Lame> lameFromYoungPoisson(const ElementValues& youngModulus, const ElementValues& poissonRatio,
                                       std::size_t numElements);
// Per-element Lame constants from the shear and bulk moduli (lambda = K - 2 mu / 3). Throws
// std::invalid_argument if mu <= 0 or K < 2 mu / 3 (that is nu < 0), or on a size mismatch.
std::vector<Lame> lameFromShearBulk(const ElementValues& shearModulus, const ElementValues& bulkModulus,
                                    std::size_t numElements);

// Hooke stress sigma(H) = 2 mu sym(H) + lambda tr(H) I for a displacement gradient H (any scalar type).
template <class Matrix3>
Matrix3 hookeStress(const Matrix3& H, const Lame& m) {
    Matrix3 s = m.mu * (H + H.transpose());
    const typename Matrix3::Scalar tr = m.lambda * H.trace();  // not auto: AD expression templates
    for (int i = 0; i < 3; ++i) s(i, i) += tr;
    return s;
}
// Hooke energy density psi(H) = mu |sym H|^2 + lambda/2 tr(H)^2 (kPa).
double hookeEnergyDensity(const Eigen::Matrix3d& H, const Lame& m);
// The constant Hooke tangent C (9x9, index i + 3 J of column-major vec(H)).
Mat9 hookeTangent(const Lame& m);

// Von Mises equivalent stress of a Cauchy stress (kPa):
//   sqrt(((s11-s22)^2 + (s22-s33)^2 + (s33-s11)^2) / 2 + 3 (s12^2 + s23^2 + s31^2)), using sym(s).
double vonMises(const Eigen::Matrix3d& sigma);

}  // namespace soro::fem
