#include "fem/HyperelasticTetrahedronFEM.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <limits>

namespace soro::fem {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

HyperelasticTetrahedronFEM::HyperelasticTetrahedronFEM(TetElements elements, std::vector<Lame> lame, Material material)
    : TetForceField(std::move(elements)), lame_(std::move(lame)), material_(material) {
    if (static_cast<int>(lame_.size()) != getElements().getNumElements())
        throw std::invalid_argument("HyperelasticTetrahedronFEM: expected one Lame pair per element");
}

HyperelasticTetrahedronFEM::HyperelasticTetrahedronFEM(const std::vector<Vec3>& rest, const std::vector<Tet>& tets,
                                                       Material material, const ElementValues& E,
                                                       const ElementValues& nu)
    : HyperelasticTetrahedronFEM(TetElements(rest, tets), lameFromYoungPoisson(E, nu, tets.size()), material) {}

HyperelasticTetrahedronFEM::HyperelasticTetrahedronFEM(const Eigen::VectorXd& rest, const std::vector<Tet>& tets,
                                                       Material material, const ElementValues& E,
                                                       const ElementValues& nu)
    : HyperelasticTetrahedronFEM(TetElements(rest, tets), lameFromYoungPoisson(E, nu, tets.size()), material) {}

int HyperelasticTetrahedronFEM::findInvertedElement(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    getElements().checkSize(x.size(), "findInvertedElement: x");
    for (int e = 0; e < getElements().getNumElements(); ++e)
        if (!(getElements().calcDeformationGradient(x, e).determinant() > 0)) return e;
    return -1;
}

double HyperelasticTetrahedronFEM::calcEnergyDensity(int e, const Mat3& F) const {
    const Lame& m = lame_[e];
    if (material_ == Material::StVenantKirchhoff) {
        // psi = mu tr(E^2) + lambda/2 tr(E)^2
        const Mat3 E = 0.5 * (F.transpose() * F - Mat3::Identity());
        const double trE = E.trace();
        return m.mu * E.squaredNorm() + 0.5 * m.lambda * trE * trE;
    }
    // NeoHookean: psi = mu/2 (J^-2/3 I1 - 3) + K/2 (J - 1)^2, +inf when inverted
    const double J = F.determinant();
    if (!(J > 0)) return kInf;
    return 0.5 * m.mu * (std::pow(J, -2.0 / 3.0) * F.squaredNorm() - 3) + 0.5 * m.bulk() * (J - 1) * (J - 1);
}

Mat3 HyperelasticTetrahedronFEM::calcFirstPiola(int e, const Mat3& F) const {
    const Lame& m = lame_[e];
    if (material_ == Material::StVenantKirchhoff) {
        // P = F S, S = 2 mu E + lambda tr(E) I
        const Mat3 E = 0.5 * (F.transpose() * F - Mat3::Identity());
        return F * (2 * m.mu * E + m.lambda * E.trace() * Mat3::Identity());
    }
    // NeoHookean: P = mu J^-2/3 (F - I1/3 F^-T) + K J (J - 1) F^-T
    const double J = F.determinant();
    if (!(J > 0)) throw InvertedElementError(e, J);
    const Mat3 H = F.inverse().transpose();
    const double I1 = F.squaredNorm();
    return m.mu * std::pow(J, -2.0 / 3.0) * (F - I1 / 3 * H) + m.bulk() * J * (J - 1) * H;
}

Mat9 HyperelasticTetrahedronFEM::calcTangent(int e, const Mat3& F) const {
    const Lame& m = lame_[e];
    Mat9 A;
    if (material_ == Material::StVenantKirchhoff) {
        // A(i+3M, k+3L) = d_ik S_ML + mu ((F F^T)_ik d_ML + F_iL F_kM) + lambda F_iM F_kL
        const Mat3 E = 0.5 * (F.transpose() * F - Mat3::Identity());
        const Mat3 S = 2 * m.mu * E + m.lambda * E.trace() * Mat3::Identity();
        const Mat3 FFt = F * F.transpose();
        for (int M = 0; M < 3; ++M)
            for (int i = 0; i < 3; ++i)
                for (int L = 0; L < 3; ++L)
                    for (int k = 0; k < 3; ++k)
                        A(i + 3 * M, k + 3 * L) = (i == k ? S(M, L) : 0) + m.mu * F(i, L) * F(k, M) +
                                                  (M == L ? m.mu * FFt(i, k) : 0) + m.lambda * F(i, M) * F(k, L);
        return A;
    }
    // NeoHookean (see the header for the closed form)
    const double J = F.determinant();
    if (!(J > 0)) throw InvertedElementError(e, J);
    const Mat3 H = F.inverse().transpose();
    const double I1 = F.squaredNorm();
    const double a = m.mu * std::pow(J, -2.0 / 3.0);
    const double K = m.bulk();
    const double cHH = a * 2.0 / 9.0 * I1 + K * J * (2 * J - 1);  // coefficient of H_iJ H_kL
    const double cSwap = a * I1 / 3 - K * J * (J - 1);            // coefficient of H_iL H_kJ
    for (int Jc = 0; Jc < 3; ++Jc)
        for (int i = 0; i < 3; ++i)
            for (int L = 0; L < 3; ++L)
                for (int k = 0; k < 3; ++k)
                    A(i + 3 * Jc, k + 3 * L) = (i == k && Jc == L ? a : 0) -
                                               a * 2.0 / 3.0 * (F(i, Jc) * H(k, L) + H(i, Jc) * F(k, L)) +
                                               cHH * H(i, Jc) * H(k, L) + cSwap * H(i, L) * H(k, Jc);
    return A;
}

void HyperelasticTetrahedronFEM::addPositiveStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const {
    const TetElements& el = getElements();
    el.checkSize(x.size(), "addPositiveStiffness: x");
    Mat12 Ke;
    for (int e = 0; e < el.getNumElements(); ++e) {
        calcElementStiffnessMatrix(e, el.calcDeformationGradient(x, e), Ke);
        projectOntoPositive(Ke);
        K.addElementMatrix(el.getTet(e), Ke);
    }
}

double HyperelasticTetrahedronFEM::calcElementVonMises(int e, const Mat3& F) const {
    // Cauchy stress sigma = P F^T / J
    const double J = F.determinant();
    if (!(J > 0)) return kInf;
    return vonMises(calcFirstPiola(e, F) * F.transpose() / J);
}

}  // namespace soro::fem
