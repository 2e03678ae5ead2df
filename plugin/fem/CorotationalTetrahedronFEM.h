#pragma once
// Corotational linear elasticity on linear tetrahedra (SOFA's TetrahedronFEMForceField methods
// "large" and "polar"), in two formulations. Numerics layer, no Simbody.
//
// Each element has a rotation R(x) (Method, below) and the linear stiffness K0_e of
// LinearTetrahedronFEM.h; x_e are its current nodes, x0_e its rest nodes, u_e = R^T x_e - x0_e
// its unrotated displacement (translations drop out: K0_e annihilates them).
//
// Formulation::Sofa (SOFA's TetrahedronFEMForceField, what the scene component uses by default):
//   f_e = -R K0_e (R^T x_e - x0_e),  i.e. P = R sigma(sym H), H = R^T F - I,  f_a = -V0 P g_a
//   K_e = R K0_e R^T                 (R held fixed: no derivative of R; symmetric PSD), in
//         blocks K_ab = V0 (lambda h_a h_b^T + mu h_b h_a^T + mu (h_a.h_b) I), h_a = R g_a
//   W_e = 1/2 u_e^T K0_e u_e         (calcEnergy: the corotated energy)
// For Large this force is NOT the gradient of W (nor of any energy): W is a reporting quantity,
// hasPotential() is false, and K_e is not the Jacobian of f (it omits the rotation terms), so
// Newton converges linearly. For Polar the force equals the gradient of W (see below; hasPotential()
// is true) and only the tangent is approximate. Cost: one rotation and one rotated K0 per element.
//
// Formulation::Energy (energy-consistent): the same W_e, with the force its exact gradient and
// the stiffness its exact Hessian, including the derivative of R (Newton converges quadratically,
// forces conserve energy; the tangent can be indefinite under strong compression, where
// addPositiveStiffness = R K0_e R^T serves). Cost: the rotation derivative terms (Large: about
// twice the force and stiffness time of Sofa, see docs/fem.md).
//   W_e = 1/2 (R^T x_e - x0_e)^T K0_e (R^T x_e - x0_e) = V0 psi_Hooke(H),  H = R^T F - I
// The rotations below (Polar, Large, the fallback) are those of both formulations; the
// derivatives dP, Omega, Z and the closed-form blocks are the Energy formulation's.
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
// Von Mises stress (both formulations): of the corotated small-strain stress sigma(sym H)
// (rotation invariant).
#include "fem/TetForceField.h"

namespace soro::fem {

class CorotationalTetrahedronFEM : public TetForceField {
public:
    enum class Method { Large, Polar };
    enum class Formulation { Sofa, Energy };  // see the top of this header

    // One Lame pair per element (see Material.h). Throws std::invalid_argument on a size mismatch.
    // Without a formulation: Energy (the numerics layer's historical model; the scene component
    // TetrahedronFEMForceField passes Sofa by default).
    CorotationalTetrahedronFEM(TetElements elements, std::vector<Lame> lame, Method method,
                               Formulation formulation = Formulation::Energy);
    // From rest positions (mm), tetrahedra, E (kPa) and nu: one value or one per element.
    CorotationalTetrahedronFEM(const std::vector<Vec3>& rest, const std::vector<Tet>& tets,
                               const ElementValues& youngModulus, const ElementValues& poissonRatio, Method method,
                               Formulation formulation = Formulation::Energy);
    // Same with the rest positions as a flat 3n vector (mm).
    CorotationalTetrahedronFEM(const Eigen::VectorXd& rest, const std::vector<Tet>& tets,
                               const ElementValues& youngModulus, const ElementValues& poissonRatio, Method method,
                               Formulation formulation = Formulation::Energy);

    Method getMethod() const { return method_; }
    Formulation getFormulation() const { return formulation_; }
    // false only for Sofa with Large, whose force is not the gradient of calcEnergy.
    bool hasPotential() const override { return !(formulation_ == Formulation::Sofa && method_ == Method::Large); }
    const std::vector<Lame>& getLame() const { return lame_; }
    // Rotation R of element e at positions x (3n).
    Mat3 calcRotation(const Eigen::Ref<const Eigen::VectorXd>& x, int e) const;
    // SOFA's corotational tangent R K0 R^T per element (positive semi-definite; the exact tangent
    // without the derivative of R), used where the exact one is indefinite. For Sofa, the same as
    // addStiffness.
    void addPositiveStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const override;
    // Sofa: the Hessian of the corotated energy (the Energy formulation's exact tangent), which has
    // the geometric stiffness of the rotated stress that R K0 R^T leaves out: for Polar it is the
    // exact derivative of the same force, for Large the derivative of the force it approximates;
    // quasi-static Newton then converges in a few iterations at large rotations where R K0 R^T
    // converges linearly (the SoftRobots Trunk drooping under gravity: not at all in 25). Energy:
    // addStiffness.
    void addNewtonStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const override;
    // Sofa, Large: the exact derivative of SOFA's force along v, rotation derivative included (the
    // edge frame differentiated by forward-mode AD in the single direction dF = sum_a v_a g_a^T;
    // degenerate frames: the Polar fallback's exact tangent). Otherwise the default.
    void addForceDerivative(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& v,
                            Eigen::Ref<Eigen::VectorXd> df) const override;
    // Large: the forces in the element frames, fused over each element (see the .cpp); the same
    // P as calcFirstPiola to round-off (Sofa: without the rotation-derivative term). Polar: the
    // default (the same force in both formulations).
    void addForce(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f) const override;

protected:
    double calcEnergyDensity(int e, const Mat3& F) const override;
    Mat3 calcFirstPiola(int e, const Mat3& F) const override;
    Mat9 calcTangent(int e, const Mat3& F) const override;
    double calcElementVonMises(int e, const Mat3& F) const override;
    // K_e in closed form (Energy, Polar: structured R K0 R^T plus the rotation terms; Energy, Large:
    // the tangent of the edge frame in the element's frames; Sofa: R K0 R^T), equal to contracting
    // calcTangent.
    void calcElementStiffnessMatrix(int e, const Mat3& F, Mat12& Ke) const override;
    // Energy, Large: P from the quantities of the stiffness (P = Q (sh Q0^T + Z U2^-T [d1 d2]^T), sh
    // the corotated stress in the element frames); Sofa: one rotation for both; otherwise the default.
    void calcElementForceAndStiffness(int e, const Mat3& F, Mat3& P, Mat12& Ke) const override;

private:
    bool useEdgeFrame(int e, const Mat3& F) const;  // Large and not degenerate
    // The Energy formulation's K_e (the exact Hessian of the corotated energy), whatever the formulation.
    void calcEnergyElementStiffness(int e, const Mat3& F, Mat12& Ke) const;
    Mat9 calcEnergyTangent(int e, const Mat3& F) const;  // and its dP/dF
    Mat3 calcElementRotation(int e, const Mat3& F) const;
    // Sofa: P = R sigma(sym(R^T F - I)) and K_e = R K0_e R^T for the rotation R of F.
    Mat3 calcSofaFirstPiola(int e, const Mat3& R, const Mat3& F) const;
    void calcRotatedLinearStiffness(int e, const Mat3& R, Mat12& Ke) const;
    template <bool kSofa>
    void addLargeForce(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f) const;

    std::vector<Lame> lame_;
    Method method_;
    Formulation formulation_;
    std::vector<Mat3> restFrame_;                   // Q0 per element (Large)
    // Large, per element for addForce: U0^-1 (upper triangular, Dm = Q0 U0) as (11, 12, 13, 22,
    // 23, 33), V0, and the squared |e1|, |e1 x e2| below which the edge frame is degenerate
    // (useEdgeFrame and addForce).
    struct LargeRest {
        double U0inv[6];
        double volume, e1Min2, nMin2;
    };
    std::vector<LargeRest> largeRest_;
};

}  // namespace soro::fem
