#pragma once
// Corotational linear elasticity on linear tetrahedra (SOFA's TetrahedronFEMForceField methods
// "large" and "polar"), with forces that are the exact gradient of the energy and the consistent
// (exact) tangent stiffness. Numerics layer, no Simbody.
//
// Each element has a rotation R(x) and the linear energy of its unrotated displacement:
//   W_e = 1/2 (R^T x_e - x0_e)^T K0_e (R^T x_e - x0_e) = V0 psi_Hooke(H),  H = R^T F - I
// (K0_e is the linear stiffness of LinearTetrahedronFEM.h; translations drop out).
//
// Polar: F = R S, the polar decomposition (det R = +1; for det F <= 0 the SVD F = U Sigma V^T is
// used with the sign of the smallest singular value flipped, R = U diag(1,1,-1) V^T, so S may have
// a negative eigenvalue and nothing is NaN). H = S - I is symmetric and
//   W_e = V0 (mu |F - R|^2 + lambda/2 tr(S - I)^2)     (the standard corotated energy)
//   P   = R sigma(S - I)                                (the SOFA force f = -R K0 (R^T x - x0) is exact)
//   dP  = R (Omega sigma + C(dS)),  Omega = R^T dR = [w]x,  dS = R^T dF - Omega S,
//         (tr(S) I - S) w = vee(R^T dF - dF^T R)       (derivative of the polar rotation)
// where tr(S) I - S is singular (rotation not unique: s_i + s_j = 0), that part of w is dropped.
//
// Large: R = Q Q0^T with Q = [a b c] the orthonormal frame of the first two current edges
// e1 = x1 - x0, e2 = x2 - x0: a = e1/|e1|, c = e1 x e2 / |e1 x e2|, b = c x a; Q0 the same frame
// at rest. Q is the Q factor of [e1 e2 *] = Q U (U upper triangular, U2 its leading 2x2 block), so
// Omega = Q^T dQ has strictly lower part that of Q^T dF [d1 d2] U2^-1 (d1, d2 the rest edges), and
//   P = R sigma(sym H) + Q Z U2^-T [d1 d2]^T,  Z = strictly lower part of (N - N^T)
//   (first two columns), N = Q^T F sigma Q0,
// the second term being the derivative of R at fixed sigma (it vanishes at rest). dP/dF
// (calcTangent) is computed exactly by forward-mode automatic differentiation of P over the 9
// entries of F (Eigen's AutoDiffScalar, fixed size, no heap). If the first edge or the first face
// degenerates (|e1| or |e1 x e2| below 1e-9 of its rest value) the element falls back to the Polar
// rotation.
//
// Stiffness blocks (addStiffness) are built in closed form, not by contracting dP/dF:
// Polar, with h_a = R g_a, G = tr(S) I - S and beta = 2 mu - lambda tr(S - I):
//   K_ab = V0 (lambda h_a h_b^T + 2 mu (h_a.h_b) I + beta [h_a]x R G^-1 R^T [h_b]x)
// (R K0 R^T plus the rotation terms; with the pseudo-inverse of G where it is singular, see the .cpp).
// Large: F Q0 = Q Fh is a QR factorization (Fh upper triangular, W = V0 psi_Hooke(Fh - I)); the
// tangent is tabulated in the element frames on the 9 unit directions of Q^T dF Q0 Fh^-1 and
// contracted with the frame gradients (the AD tangent is used where Fh has a diagonal entry below
// 1e-3: nearly flat elements). Both equal the contraction of calcTangent to round-off.
// Von Mises stress: of the corotated small-strain stress sigma(sym H) (rotation invariant).
#include "fem/LinearTetrahedronFEM.h"
#include "fem/TetForceField.h"

#include <memory>

namespace soro::fem {

class CorotationalTetrahedronFEM : public TetForceField {
public:
    enum class Method { Large, Polar };

    // One Lame pair per element (see Material.h). Throws std::invalid_argument on a size mismatch.
    CorotationalTetrahedronFEM(TetElements elements, std::vector<Lame> lame, Method method);
    // From rest positions (mm), tetrahedra, E (kPa) and nu: one value or one per element.
    CorotationalTetrahedronFEM(const std::vector<Vec3>& rest, const std::vector<Tet>& tets,
                               const ElementValues& youngModulus, const ElementValues& poissonRatio, Method method);
    // Same with the rest positions as a flat 3n vector (mm).
    CorotationalTetrahedronFEM(const Eigen::VectorXd& rest, const std::vector<Tet>& tets,
                               const ElementValues& youngModulus, const ElementValues& poissonRatio, Method method);

    Method getMethod() const { return method_; }
    const std::vector<Lame>& getLame() const { return lame_; }
    // Rotation R of element e at positions x (3n).
    Mat3 calcRotation(const Eigen::Ref<const Eigen::VectorXd>& x, int e) const;
    // SOFA's corotational tangent R K0 R^T per element (positive semi-definite; the exact tangent
    // without the derivative of R), used where the exact one is indefinite.
    void addPositiveStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const override;
    // Large: the forces in the element frames, fused over each element (see the .cpp); the same
    // P as calcFirstPiola to round-off. Polar: the default.
    void addForce(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f) const override;

protected:
    double calcEnergyDensity(int e, const Mat3& F) const override;
    Mat3 calcFirstPiola(int e, const Mat3& F) const override;
    Mat9 calcTangent(int e, const Mat3& F) const override;
    double calcElementVonMises(int e, const Mat3& F) const override;
    // K_e in closed form (Polar: structured R K0 R^T plus the rotation terms; Large: the tangent of
    // the edge frame in the element's frames), equal to contracting calcTangent.
    void calcElementStiffnessMatrix(int e, const Mat3& F, Mat12& Ke) const override;
    // Large: P from the quantities of the stiffness (P = Q (sh Q0^T + Z U2^-T [d1 d2]^T), sh the
    // corotated stress in the element frames); otherwise the default.
    void calcElementForceAndStiffness(int e, const Mat3& F, Mat3& P, Mat12& Ke) const override;

private:
    bool useEdgeFrame(int e, const Mat3& F) const;  // Large and not degenerate
    Mat3 calcElementRotation(int e, const Mat3& F) const;

    std::vector<Lame> lame_;
    Method method_;
    std::vector<Mat3> restFrame_;                   // Q0 per element (Large)
    // Large, per element for addForce: U0^-1 (upper triangular, Dm = Q0 U0) as (11, 12, 13, 22,
    // 23, 33), V0, and the squared |e1|, |e1 x e2| below which the edge frame is degenerate
    // (useEdgeFrame and addForce).
    struct LargeRest {
        double U0inv[6];
        double volume, e1Min2, nMin2;
    };
    std::vector<LargeRest> largeRest_;
    std::unique_ptr<LinearTetrahedronFEM> linear_;  // the same elements, linear: K0_e
};

}  // namespace soro::fem
