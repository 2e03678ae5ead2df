#include "fem/CorotationalTetrahedronFEM.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

namespace soro::fem {

namespace {

// Polar decomposition F = R S (det R = +1) with G^-1 = (tr(S) I - S)^-1 for the rotation derivative.
struct Polar {
    Mat3 R, S, Ginv;
};

// Robust path: SVD; flip the smallest singular direction when det(U V^T) < 0 (reflection or
// inversion), and drop the singular directions of tr(S) I - S (rotation not unique there).
Polar calcPolarBySvd(const Mat3& F) {
    Eigen::JacobiSVD<Mat3> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 U = svd.matrixU();
    const Mat3& V = svd.matrixV();
    Vec3 s = svd.singularValues();
    if (U.determinant() * V.determinant() < 0) {
        U.col(2) = -U.col(2);
        s(2) = -s(2);
    }
    Polar p;
    p.R = U * V.transpose();
    p.S = V * s.asDiagonal() * V.transpose();
    // tr(S) I - S = V diag(s2+s3, s1+s3, s1+s2) V^T
    const double tol = 1e-12 * (std::abs(s(0)) + std::abs(s(1)) + std::abs(s(2)));
    Vec3 ginv;
    for (int i = 0; i < 3; ++i) {
        const double gi = s.sum() - s(i);
        ginv(i) = std::abs(gi) > tol ? 1 / gi : 0;
    }
    p.Ginv = V * ginv.asDiagonal() * V.transpose();
    return p;
}

// Fast path for det F > 0: scaled Newton iteration X <- (g X + X^-T / g) / 2, g = (|X^-1| / |X|)^1/2
// (Higham), quadratically convergent to the rotation of F = R S; S = sym(R^T F). Falls back to the
// SVD for det F <= 0, ill-conditioned F or no convergence.
Polar calcPolar(const Mat3& F) {
    const double detF = F.determinant();
    const double scale = F.squaredNorm();
    if (!(detF > 1e-6 * scale * std::sqrt(scale))) return calcPolarBySvd(F);
    Mat3 X = F;
    bool converged = false;
    for (int it = 0; it < 30 && !converged; ++it) {
        const Mat3 Xinv = X.inverse();
        const double g = it < 6 ? std::sqrt(std::sqrt(Xinv.squaredNorm() / X.squaredNorm())) : 1.0;
        const Mat3 next = 0.5 * (g * X + Xinv.transpose() / g);
        // |X_k+1 - X_k| ~ error of X_k and error(X_k+1) ~ error(X_k)^2 / 2: stop at |step| < 1e-8
        converged = (next - X).squaredNorm() < 1e-16;
        X = next;
    }
    if (!converged) return calcPolarBySvd(F);
    Polar p;
    p.R = X;
    const Mat3 S = X.transpose() * F;
    p.S = 0.5 * (S + S.transpose());
    // tr(S) I - S is positive definite here (all singular values > 0)
    p.Ginv = (p.S.trace() * Mat3::Identity() - p.S).inverse();
    return p;
}

// Cross-product matrix [w]x.
Mat3 hat(const Vec3& w) {
    Mat3 W;
    W << 0, -w(2), w(1), w(2), 0, -w(0), -w(1), w(0), 0;
    return W;
}

// Orthonormal frame [a b c] of two edges: a along e1, c normal to (e1, e2), b = c x a.
template <class T>
Eigen::Matrix<T, 3, 3> edgeFrame(const Eigen::Matrix<T, 3, 1>& e1, const Eigen::Matrix<T, 3, 1>& e2) {
    using std::sqrt;
    const Eigen::Matrix<T, 3, 1> n = e1.cross(e2);
    Eigen::Matrix<T, 3, 3> Q;
    Q.col(0) = e1 / sqrt(e1.dot(e1));
    Q.col(2) = n / sqrt(n.dot(n));
    Q.col(1) = Q.col(2).cross(Q.col(0));
    return Q;
}

// Large method: P(F) = R sigma + Q Z U2^-T [d1 d2]^T (see the header), any scalar type.
template <class T>
Eigen::Matrix<T, 3, 3> largeFirstPiola(const Eigen::Matrix<T, 3, 3>& F, const Mat3& Dm, const Mat3& Q0,
                                       const Lame& m) {
    using M3 = Eigen::Matrix<T, 3, 3>;
    using V3 = Eigen::Matrix<T, 3, 1>;
    // Current edges, their frame, the element rotation and the corotated stress
    const V3 e1 = F * Dm.col(0).cast<T>();
    const V3 e2 = F * Dm.col(1).cast<T>();
    const M3 Q = edgeFrame<T>(e1, e2);
    const M3 Q0T = Q0.transpose().cast<T>();
    const M3 R = Q * Q0T;
    const M3 sigma = hookeStress<M3>(R.transpose() * F - M3::Identity(), m);
    // Derivative of R at fixed sigma: N = Q^T F sigma Q0, Z = strictly lower part of N - N^T
    const M3 N = Q.transpose() * F * sigma * Q0.cast<T>();
    Eigen::Matrix<T, 3, 2> Z;
    Z(0, 0) = T(0);
    Z(0, 1) = T(0);
    Z(1, 1) = T(0);
    Z(1, 0) = N(1, 0) - N(0, 1);
    Z(2, 0) = N(2, 0) - N(0, 2);
    Z(2, 1) = N(2, 1) - N(1, 2);
    // U2^-T with U2 = [[|e1|, a.e2], [0, b.e2]]
    const T l1 = e1.dot(Q.col(0));
    const T ae2 = e2.dot(Q.col(0));
    const T be2 = e2.dot(Q.col(1));
    Eigen::Matrix<T, 2, 2> U2invT;
    U2invT(0, 0) = T(1) / l1;
    U2invT(0, 1) = T(0);
    U2invT(1, 0) = -ae2 / (l1 * be2);
    U2invT(1, 1) = T(1) / be2;
    const Eigen::Matrix<double, 2, 3> D2T = Dm.leftCols<2>().transpose();
    return R * sigma + Q * Z * U2invT * D2T.cast<T>();
}

}  // namespace

CorotationalTetrahedronFEM::CorotationalTetrahedronFEM(TetElements elements, std::vector<Lame> lame, Method method)
    : TetForceField(std::move(elements)), lame_(std::move(lame)), method_(method) {
    const TetElements& el = getElements();
    if (static_cast<int>(lame_.size()) != el.getNumElements())
        throw std::invalid_argument("CorotationalTetrahedronFEM: expected one Lame pair per element");
    // Rest edge frames (Large)
    restFrame_.resize(el.getNumElements());
    for (int e = 0; e < el.getNumElements(); ++e) {
        const Mat3& Dm = el.getRest(e).Dm;
        restFrame_[e] = edgeFrame<double>(Dm.col(0), Dm.col(1));
    }
}

CorotationalTetrahedronFEM::CorotationalTetrahedronFEM(const std::vector<Vec3>& rest, const std::vector<Tet>& tets,
                                                       const ElementValues& E, const ElementValues& nu,
                                                       Method method)
    : CorotationalTetrahedronFEM(TetElements(rest, tets), lameFromYoungPoisson(E, nu, tets.size()), method) {}

CorotationalTetrahedronFEM::CorotationalTetrahedronFEM(const Eigen::VectorXd& rest, const std::vector<Tet>& tets,
                                                       const ElementValues& E, const ElementValues& nu,
                                                       Method method)
    : CorotationalTetrahedronFEM(TetElements(rest, tets), lameFromYoungPoisson(E, nu, tets.size()), method) {}

bool CorotationalTetrahedronFEM::useEdgeFrame(int e, const Mat3& F) const {
    if (method_ != Method::Large) return false;
    // Edge frame defined: |e1| and |e1 x e2| not collapsed relative to rest
    const Mat3& Dm = getElements().getRest(e).Dm;
    const Vec3 e1 = F * Dm.col(0), e2 = F * Dm.col(1);
    const double l1 = Dm.col(0).norm(), a2 = Dm.col(0).cross(Dm.col(1)).norm();
    return e1.norm() > 1e-9 * l1 && e1.cross(e2).norm() > 1e-9 * a2;
}

Mat3 CorotationalTetrahedronFEM::calcElementRotation(int e, const Mat3& F) const {
    if (!useEdgeFrame(e, F)) return calcPolar(F).R;
    const Mat3& Dm = getElements().getRest(e).Dm;
    return edgeFrame<double>(F * Dm.col(0), F * Dm.col(1)) * restFrame_[e].transpose();
}

Mat3 CorotationalTetrahedronFEM::calcRotation(const Eigen::Ref<const Eigen::VectorXd>& x, int e) const {
    getElements().checkSize(x.size(), "calcRotation: x");
    return calcElementRotation(e, getElements().calcDeformationGradient(x, e));
}

// psi = Hooke energy of H = R^T F - I
double CorotationalTetrahedronFEM::calcEnergyDensity(int e, const Mat3& F) const {
    return hookeEnergyDensity(calcElementRotation(e, F).transpose() * F - Mat3::Identity(), lame_[e]);
}

Mat3 CorotationalTetrahedronFEM::calcFirstPiola(int e, const Mat3& F) const {
    // Large: closed-form gradient including dR/dF
    if (useEdgeFrame(e, F)) return largeFirstPiola<double>(F, getElements().getRest(e).Dm, restFrame_[e], lame_[e]);
    // Polar: P = R sigma(S - I)
    const Polar p = calcPolar(F);
    return p.R * hookeStress<Mat3>(p.S - Mat3::Identity(), lame_[e]);
}

Mat9 CorotationalTetrahedronFEM::calcTangent(int e, const Mat3& F) const {
    const Lame& m = lame_[e];
    Mat9 A;
    if (useEdgeFrame(e, F)) {
        // Large: forward-mode AD of P over the 9 entries of F, A(iJ, kL) = dP_iJ / dF_kL
        using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 9, 1>>;
        Eigen::Matrix<AD, 3, 3> Fad;
        for (int J = 0; J < 3; ++J)
            for (int i = 0; i < 3; ++i) Fad(i, J) = AD(F(i, J), 9, i + 3 * J);
        const Eigen::Matrix<AD, 3, 3> P = largeFirstPiola<AD>(Fad, getElements().getRest(e).Dm, restFrame_[e], m);
        for (int J = 0; J < 3; ++J)
            for (int i = 0; i < 3; ++i) A.row(i + 3 * J) = P(i, J).derivatives().transpose();
        return A;
    }
    // Polar: dP = R Phi(R^T dF), Phi(M) = [w]x sigma + C(M - [w]x S), w = G^-1 vee(M - M^T).
    // For the basis M = e_k e_L^T, vee(M - M^T) = e_L x e_k = eps_Lkm e_m, so w = eps_Lkm G^-1 e_m:
    // Phi = C + eps_Lkm T_m with T_m = [G^-1 e_m]x sigma - C([G^-1 e_m]x S).
    const Polar p = calcPolar(F);
    const Mat3 sigma = hookeStress<Mat3>(p.S - Mat3::Identity(), m);
    Mat3 T[3];
    for (int c = 0; c < 3; ++c) {
        const Mat3 W = hat(p.Ginv.col(c));
        T[c] = W * sigma - hookeStress<Mat3>(W * p.S, m);
    }
    Mat9 Phi = hookeTangent(m);
    for (int L = 0; L < 3; ++L)
        for (int k = 0; k < 3; ++k) {
            if (k == L) continue;
            const int c = 3 - k - L;
            const double sign = (L + 1) % 3 == k ? 1.0 : -1.0;  // eps_Lkc
            Phi.col(k + 3 * L) += sign * Eigen::Map<const Eigen::Matrix<double, 9, 1>>(T[c].data());
        }
    // Rotate back: A = (I x R) Phi (I x R^T), block by block
    for (int J = 0; J < 3; ++J)
        for (int L = 0; L < 3; ++L) A.block<3, 3>(3 * J, 3 * L) = p.R * Phi.block<3, 3>(3 * J, 3 * L) * p.R.transpose();
    return A;
}

double CorotationalTetrahedronFEM::calcElementVonMises(int e, const Mat3& F) const {
    return vonMises(hookeStress<Mat3>(calcElementRotation(e, F).transpose() * F - Mat3::Identity(), lame_[e]));
}

}  // namespace soro::fem
