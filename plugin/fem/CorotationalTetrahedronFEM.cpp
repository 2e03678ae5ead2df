#include "fem/CorotationalTetrahedronFEM.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

namespace soro::fem {

namespace {

// Full unrolling of the fixed-size loops below (their branches on the indices then vanish).
#if defined(__GNUC__) && !defined(__clang__)
#define SORO_PRAGMA(x) _Pragma(#x)
#define SORO_UNROLL SORO_PRAGMA(GCC unroll 9)
#else
#define SORO_UNROLL
#endif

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

// Cofactor matrix of X: its columns are the cross products of the other columns, X^-T = cof(X) / det X.
inline Mat3 cofactor(const Mat3& X) {
    Mat3 C;
    C.col(0) = X.col(1).cross(X.col(2));
    C.col(1) = X.col(2).cross(X.col(0));
    C.col(2) = X.col(0).cross(X.col(1));
    return C;
}

// Fast path for det F > 0: Newton iteration X <- (g X + X^-T / g) / 2 (X^-T from the cofactors),
// quadratically convergent to the rotation of F = R S, with the determinant scaling
// g = |det X|^-1/3 while det X is far from 1 (large compression or stretch). S = sym(R^T F).
// Falls back to the SVD for det F <= 0, ill-conditioned F or no convergence. Ginv is only set by
// the SVD path (the stiffness of a regular F inverts tr(V) I - V itself, V = F R^T).
Polar calcPolar(const Mat3& F, bool& bySvd) {
    bySvd = false;
    const double scale = F.squaredNorm();
    Mat3 C = cofactor(F);
    double det = F.col(0).dot(C.col(0));
    if (!(det > 1e-6 * scale * std::sqrt(scale))) {
        bySvd = true;
        return calcPolarBySvd(F);
    }
    Mat3 X = F;
    bool converged = false;
    for (int it = 0; it < 30; ++it) {
        const bool scaled = std::abs(det - 1) > 0.05;
        const double g = scaled ? 1 / std::cbrt(det) : 1.0;
        const Mat3 next = (0.5 * g) * X + (0.5 / (g * det)) * C;
        // Unscaled, |X_k+1 - X_k| ~ error of X_k and error(X_k+1) ~ error(X_k)^2 / 2: stop at
        // |step| < 1e-7 (error of X_k+1 ~ 5e-15)
        const double step = (next - X).squaredNorm();
        X = next;
        if (!scaled && step < 1e-14) {
            converged = true;
            break;
        }
        C = cofactor(X);
        det = X.col(0).dot(C.col(0));
    }
    if (!converged) {
        bySvd = true;
        return calcPolarBySvd(F);
    }
    Polar p;
    p.R = X;
    p.Ginv.setZero();  // not needed on this path (see above)
    const Mat3 S = X.transpose() * F;
    p.S = 0.5 * (S + S.transpose());
    return p;
}

Polar calcPolar(const Mat3& F) {
    bool bySvd;
    return calcPolar(F, bySvd);
}

// Inverse of an upper-triangular 3x3 matrix.
Mat3 inverseUpperTriangular(const Mat3& U) {
    Mat3 I = Mat3::Zero();
    I(0, 0) = 1 / U(0, 0);
    I(1, 1) = 1 / U(1, 1);
    I(2, 2) = 1 / U(2, 2);
    I(0, 1) = -U(0, 1) * I(0, 0) * I(1, 1);
    I(1, 2) = -U(1, 2) * I(1, 1) * I(2, 2);
    I(0, 2) = -(U(0, 1) * I(1, 2) + U(0, 2) * I(2, 2)) * I(0, 0);
    return I;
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


// Polar stiffness in closed form. With h_a = R g_a, M = R G^-1 R^T (G = tr(S) I - S) and
// beta = 2 mu - lambda tr(S - I), the exact Hessian of V0 psi_Hooke(S - I) is
//   K_ab = V0 (lambda h_a h_b^T + mu h_b h_a^T + mu (h_a.h_b) I + [h_a]x N [h_b]x),
//   N = R (beta G^-1 - mu G G^-1) R^T   (= beta M - mu I when G is invertible),
// which is the contraction of dP/dF = R (Omega sigma + C(dS)) (the tangent of calcTangent) with
// the gradients, simplified with sigma = 2 mu (S - I) + lambda tr(S - I) I and
// S [g]x + [g]x S = [G g]x (see docs/fem.md). Only blocks a <= b are computed; K_ba = K_ab^T.
// Writes the 12x12 block from the blocks K[a][b] (nodes 1..3, all nine filled, symmetric as a
// whole), node 0 from sum_a K_ab = 0. Ke(r, c) = ke[r + 12 c].
void writeElementBlocks(const double (&K)[3][3][3][3], Mat12& Ke) {
    double* ke = Ke.data();
    double K00[3][3] = {};
    SORO_UNROLL
    for (int b = 0; b < 3; ++b)
        SORO_UNROLL
        for (int k = 0; k < 3; ++k)
            SORO_UNROLL
            for (int i = 0; i < 3; ++i) {
                const double v = -(K[0][b][i][k] + K[1][b][i][k] + K[2][b][i][k]);  // K_0b(i, k)
                ke[i + 12 * (3 * b + 3 + k)] = v;
                ke[3 * b + 3 + k + 12 * i] = v;
                K00[i][k] -= v;
                SORO_UNROLL
                for (int c = 0; c < 3; ++c) ke[3 * c + 3 + i + 12 * (3 * b + 3 + k)] = K[c][b][i][k];
            }
    SORO_UNROLL
    for (int k = 0; k < 3; ++k)
        SORO_UNROLL
        for (int i = 0; i < 3; ++i) ke[i + 12 * k] = K00[i][k];
}

template <bool kGeneral>
void polarStiffness(const TetRest& r, const Lame& m, const Mat3& R, const Mat3& Nm, Mat12& Ke) {
    // Plain arrays (fixed trip counts, unrolled by the compiler). Nodes 1..3: h_a = R g_a (the
    // columns of R Dm^-T); node 0 from sum_a K_ab = 0.
    const Mat3 hm = R * r.DmInv.transpose();
    double h[3][3], hv[3][3], N[3][3];
    SORO_UNROLL
    for (int a = 0; a < 3; ++a)
        SORO_UNROLL
        for (int i = 0; i < 3; ++i) {
            h[a][i] = hm(i, a);
            hv[a][i] = r.volume * hm(i, a);
            N[a][i] = Nm(a, i);
        }
    // Y_a = [V0 h_a]x N; then ([h_a]x N [h_b]x)(i, :) = Y_a(i, :) x h_b
    double Y[3][3][3];
    SORO_UNROLL
    for (int a = 0; a < 3; ++a)
        SORO_UNROLL
        for (int j = 0; j < 3; ++j) {
            const double x = hv[a][0], y = hv[a][1], z = hv[a][2];
            Y[a][0][j] = y * N[2][j] - z * N[1][j];
            Y[a][1][j] = z * N[0][j] - x * N[2][j];
            Y[a][2][j] = x * N[1][j] - y * N[0][j];
        }
    // regular: K_ab = V0 (lambda h_a h_b^T + 2 mu (h_a.h_b) I + [h_a]x N [h_b]x), N = beta M
    // general: K_ab = V0 (lambda h_a h_b^T + mu h_b h_a^T + mu (h_a.h_b) I + [h_a]x N [h_b]x)
    const double cDot = kGeneral ? m.mu : 2 * m.mu;
    double K[3][3][3][3];  // [a][b][i][k]
    SORO_UNROLL
    for (int b = 0; b < 3; ++b)
        SORO_UNROLL
        for (int a = 0; a <= b; ++a) {
            const double* hb = h[b];
            const double* ha = hv[a];
            const double d = cDot * (ha[0] * hb[0] + ha[1] * hb[1] + ha[2] * hb[2]);
            double B[3][3];
            SORO_UNROLL
            for (int i = 0; i < 3; ++i) {
                const double* y = Y[a][i];
                B[i][0] = m.lambda * ha[i] * hb[0] + (y[1] * hb[2] - y[2] * hb[1]);
                B[i][1] = m.lambda * ha[i] * hb[1] + (y[2] * hb[0] - y[0] * hb[2]);
                B[i][2] = m.lambda * ha[i] * hb[2] + (y[0] * hb[1] - y[1] * hb[0]);
                if (kGeneral)
                    SORO_UNROLL
                    for (int k = 0; k < 3; ++k) B[i][k] += m.mu * hb[i] * ha[k];
                B[i][i] += d;
            }
            SORO_UNROLL
            for (int i = 0; i < 3; ++i)
                SORO_UNROLL
                for (int k = 0; k < 3; ++k) {
                    // diagonal blocks: symmetric in exact arithmetic, symmetrized here
                    const double v = a == b ? 0.5 * (B[i][k] + B[k][i]) : B[i][k];
                    K[a][b][i][k] = v;
                    K[b][a][k][i] = v;
                }
        }
    writeElementBlocks(K, Ke);
}

// SOFA's corotational stiffness R K0 R^T in blocks: with h_a = R g_a (the columns of R Dm^-T),
//   K_ab = V0 (lambda h_a h_b^T + mu h_b h_a^T + mu (h_a.h_b) I)
// (K0_ab of LinearTetrahedronFEM.h with g rotated to h). Only blocks a <= b are computed.
void rotatedLinearStiffness(const TetRest& r, const Lame& m, const Mat3& R, Mat12& Ke) {
    const Mat3 hm = R * r.DmInv.transpose();
    double h[3][3], hv[3][3];
    SORO_UNROLL
    for (int a = 0; a < 3; ++a)
        SORO_UNROLL
        for (int i = 0; i < 3; ++i) {
            h[a][i] = hm(i, a);
            hv[a][i] = r.volume * hm(i, a);
        }
    double K[3][3][3][3];  // [a][b][i][k]
    SORO_UNROLL
    for (int b = 0; b < 3; ++b)
        SORO_UNROLL
        for (int a = 0; a <= b; ++a) {
            const double* hb = h[b];
            const double* ha = hv[a];
            const double d = m.mu * (ha[0] * hb[0] + ha[1] * hb[1] + ha[2] * hb[2]);
            SORO_UNROLL
            for (int i = 0; i < 3; ++i)
                SORO_UNROLL
                for (int k = 0; k < 3; ++k) {
                    double v = m.lambda * ha[i] * hb[k] + m.mu * hb[i] * ha[k] + (i == k ? d : 0.0);
                    if (a == b) v = 0.5 * (m.lambda + m.mu) * (ha[i] * hb[k] + ha[k] * hb[i]) + (i == k ? d : 0.0);
                    K[a][b][i][k] = v;
                    K[b][a][k][i] = v;
                }
        }
    writeElementBlocks(K, Ke);
}

// Symmetric 3x3 inverse by cofactors.
Mat3 inverseSymmetric(const Mat3& A) {
    const Mat3 C = cofactor(A);
    return C / A.col(0).dot(C.col(0));
}

// Large stiffness in the frames of the element. F Q0 = Q Fh is the QR factorization of F Q0
// (Fh upper triangular), and W = V0 psi_Hooke(Fh - I). For dF, X = Q^T dF Q0 Fh^-1 splits into
// Omega = Q^T dQ = L - L^T (L = strictly lower part of X) and the upper-triangular
// Ups = dFh Fh^-1 = X - Omega. With sh = sigma(Fh - I), N = Fh sh and Ss = Ups*(N^T) (Ups* the
// adjoint of X -> Ups: Ss(i,j) = N(max(i,j), min(i,j)), symmetric), P = Q Ss Fh^-T Q0^T and
//   Q^T dP Q0 Fh^T = Omega Ss + Ups*(C(Ups Fh) Fh^T + N^T Ups^T) - Ss Ups^T =: Xi(X).
// Xi is tabulated on the basis X = e_j e_p^T (Ups = one unit entry at (min, max)), giving the
// symmetric 9x9 A(i+3q, j+3p) = Xi(e_j e_p^T)(i, q); it is contracted with the gradients seen by
// X, k_a = Fh^-T Q0^T g_a = U^-T e_(a-1) (U = Q^T Ds upper triangular, so k_a(p) = 0 for
// p < a-1), and the 3x3 blocks are rotated by Q: K_ab = V0 Q (sum_qp k_a(q) A_qp k_b(p)) Q^T.
// Fh^-1 only cancels analytically: returns false (Ke untouched) when a diagonal stretch of Fh is
// below 1e-3 (a nearly flat or collapsing element), where the caller uses the AD tangent instead.
// With `P`, also the first Piola stress of largeFirstPiola from the same quantities:
//   R sigma = Q sh Q0^T (sigma(H) = Q0 sh Q0^T with H = Q0 (Fh - I) Q0^T), N = Q^T F sigma Q0 = Fh sh,
//   P = Q (sh Q0^T + Z U2^-T [d1 d2]^T).
bool largeStiffness(const TetRest& r, const Mat3& Q0, const Lame& m, const Mat3& F, Mat12& Ke, Mat3* P = nullptr) {
    const Vec3 e1 = F * r.Dm.col(0), e2 = F * r.Dm.col(1), e3 = F * r.Dm.col(2);
    const Mat3 Q = edgeFrame<double>(e1, e2);
    Mat3 Fhm = Q.transpose() * F * Q0;
    double Fh[3][3];
    SORO_UNROLL
    for (int i = 0; i < 3; ++i)
        SORO_UNROLL
        for (int j = 0; j < 3; ++j) Fh[i][j] = j >= i ? Fhm(i, j) : 0.0;  // upper triangular (round-off)
    if (!(std::min(std::min(std::abs(Fh[0][0]), std::abs(Fh[1][1])), std::abs(Fh[2][2])) > 1e-3)) return false;
    // sh = sigma(Fh - I), N = Fh sh, B = Fh Fh^T, Ss(i,j) = N(max, min)
    const double trH = Fh[0][0] + Fh[1][1] + Fh[2][2] - 3;
    double sh[3][3], N[3][3], B[3][3], Ss[3][3];
    SORO_UNROLL
    for (int i = 0; i < 3; ++i)
        SORO_UNROLL
        for (int j = 0; j < 3; ++j) sh[i][j] = m.mu * (Fh[i][j] + Fh[j][i]) + (i == j ? m.lambda * trH - 2 * m.mu : 0.0);
    SORO_UNROLL
    for (int i = 0; i < 3; ++i)
        SORO_UNROLL
        for (int j = 0; j < 3; ++j) {
            double n = 0, b = 0;
            SORO_UNROLL
            for (int l = i; l < 3; ++l) {
                n += Fh[i][l] * sh[l][j];
                b += Fh[i][l] * Fh[j][l];
            }
            N[i][j] = n;
            B[i][j] = b;
        }
    SORO_UNROLL
    for (int i = 0; i < 3; ++i)
        SORO_UNROLL
        for (int j = 0; j < 3; ++j) Ss[i][j] = i >= j ? N[i][j] : N[j][i];
    // A[i+3q][j+3p] for q <= p (the rest by symmetry)
    double A[9][9];
    SORO_UNROLL
    for (int p = 0; p < 3; ++p)
        SORO_UNROLL
        for (int j = 0; j < 3; ++j) {
            const int lo = std::min(j, p), hi = std::max(j, p);
            // T(i,c) = mu d(i,lo) B(c,hi) + mu Fh(hi,i) Fh(c,lo) + lambda Fh(hi,lo) Fh(c,i) + d(c,lo) N(hi,i)
            double T[3][3];
            SORO_UNROLL
            for (int i = 0; i < 3; ++i)
                SORO_UNROLL
                for (int c = i; c < 3; ++c)
                    T[i][c] = m.mu * ((i == lo ? B[c][hi] : 0.0) + Fh[hi][i] * Fh[c][lo]) + m.lambda * Fh[hi][lo] * Fh[c][i] +
                              (c == lo ? N[hi][i] : 0.0);
            SORO_UNROLL
            for (int c = 0; c <= p; ++c)
                SORO_UNROLL
                for (int i = 0; i < 3; ++i) {
                    double xi = i <= c ? T[i][c] : T[c][i];
                    if (c == lo) xi -= Ss[i][hi];
                    if (p < j) {  // Omega = e_j e_p^T - e_p e_j^T
                        if (i == j) xi += Ss[p][c];
                        if (i == p) xi -= Ss[j][c];
                    }
                    A[i + 3 * c][j + 3 * p] = xi;
                }
        }
    SORO_UNROLL
    for (int p = 0; p < 3; ++p)
        SORO_UNROLL
        for (int q = p + 1; q < 3; ++q)
            SORO_UNROLL
            for (int i = 0; i < 3; ++i)
                SORO_UNROLL
                for (int j = 0; j < 3; ++j) A[i + 3 * q][j + 3 * p] = A[j + 3 * p][i + 3 * q];
    // k_a = row a-1 of U^-1, U = Q^T [e1 e2 e3]; times V0 on one side
    Mat3 U = Mat3::Zero();
    U(0, 0) = Q.col(0).dot(e1);
    U(0, 1) = Q.col(0).dot(e2);
    U(1, 1) = Q.col(1).dot(e2);
    SORO_UNROLL
    for (int i = 0; i < 3; ++i) U(i, 2) = Q.col(i).dot(e3);
    const Mat3 Ui = inverseUpperTriangular(U);
    if (P) {
        // Z U2^-T [d1 d2]^T, Z the strictly lower part of N - N^T (first two columns)
        const double z10 = N[1][0] - N[0][1], z20 = N[2][0] - N[0][2], z21 = N[2][1] - N[1][2];
        const double u00 = 1.0 / U(0, 0), u10 = -U(0, 1) / (U(0, 0) * U(1, 1)), u11 = 1.0 / U(1, 1);
        Mat3 inner;  // sh Q0^T + Z U2^-T D2^T
        SORO_UNROLL
        for (int i = 0; i < 3; ++i) {
            // row i of Z U2^-T: (Z(i,0) u00 + Z(i,1) u10, Z(i,1) u11)
            const double zi0 = i == 1 ? z10 : i == 2 ? z20 : 0.0, zi1 = i == 2 ? z21 : 0.0;
            const double w0 = zi0 * u00 + zi1 * u10, w1 = zi1 * u11;
            SORO_UNROLL
            for (int j = 0; j < 3; ++j)
                inner(i, j) = sh[i][0] * Q0(j, 0) + sh[i][1] * Q0(j, 1) + sh[i][2] * Q0(j, 2) + w0 * r.Dm(j, 0) + w1 * r.Dm(j, 1);
        }
        *P = Q * inner;
    }
    // C[b][i+3q][j] = V0 sum_{p >= b} A(i+3q, j+3p) k_b(p)   (b = a-1 = 0..2 here)
    double C[3][9][3];
    SORO_UNROLL
    for (int b = 0; b < 3; ++b)
        SORO_UNROLL
        for (int j = 0; j < 3; ++j)
            SORO_UNROLL
            for (int row = 0; row < 9; ++row) {
                double v = 0;
                SORO_UNROLL
                for (int p = b; p < 3; ++p) v += A[row][j + 3 * p] * Ui(b, p);
                C[b][row][j] = r.volume * v;
            }
    // K_ab = Q (sum_{q >= a} k_a(q) C_b(q)) Q^T for a <= b, mirrored
    double K[3][3][3][3];
    SORO_UNROLL
    for (int b = 0; b < 3; ++b)
        SORO_UNROLL
        for (int a = 0; a <= b; ++a) {
            Mat3 Kh;
            SORO_UNROLL
            for (int j = 0; j < 3; ++j)
                SORO_UNROLL
                for (int i = 0; i < 3; ++i) {
                    double v = 0;
                    SORO_UNROLL
                    for (int q = a; q < 3; ++q) v += Ui(a, q) * C[b][i + 3 * q][j];
                    Kh(i, j) = v;
                }
            if (a == b) Kh = 0.5 * (Kh + Kh.transpose());
            const Mat3 Kg = Q * Kh * Q.transpose();
            SORO_UNROLL
            for (int k = 0; k < 3; ++k)
                SORO_UNROLL
                for (int i = 0; i < 3; ++i) {
                    K[a][b][i][k] = Kg(i, k);
                    K[b][a][k][i] = Kg(i, k);
                }
        }
    writeElementBlocks(K, Ke);
    return true;
}

}  // namespace

CorotationalTetrahedronFEM::CorotationalTetrahedronFEM(TetElements elements, std::vector<Lame> lame, Method method,
                                                       Formulation formulation)
    : TetForceField(std::move(elements)), lame_(std::move(lame)), method_(method), formulation_(formulation) {
    const TetElements& el = getElements();
    if (static_cast<int>(lame_.size()) != el.getNumElements())
        throw std::invalid_argument("CorotationalTetrahedronFEM: expected one Lame pair per element");
    // Rest edge frames (Large)
    restFrame_.resize(el.getNumElements());
    largeRest_.resize(el.getNumElements());
    for (int e = 0; e < el.getNumElements(); ++e) {
        const Mat3& Dm = el.getRest(e).Dm;
        restFrame_[e] = edgeFrame<double>(Dm.col(0), Dm.col(1));
        const Mat3 U0inv = inverseUpperTriangular(restFrame_[e].transpose() * Dm);
        LargeRest& r = largeRest_[e];
        // |e1| > 1e-9 |d1| and |e1 x e2| > 1e-9 |d1 x d2|, compared squared (no square roots)
        r = {{U0inv(0, 0), U0inv(0, 1), U0inv(0, 2), U0inv(1, 1), U0inv(1, 2), U0inv(2, 2)},
             el.getRest(e).volume,
             1e-18 * Dm.col(0).squaredNorm(),
             1e-18 * Dm.col(0).cross(Dm.col(1)).squaredNorm()};
    }
}

// Large, in the element frames. With Ds = [e1 e2 e3] = Q Us (its QR factorization: Q the edge
// frame, Us upper triangular) and Dm = Q0 U0 at rest, F Q0 = Ds Dm^-1 Q0 = Q Fh with
// Fh = Us U0^-1 upper triangular, so R = Q Q0^T, R^T F - I = Q0 (Fh - I) Q0^T and
//   sigma = Q0 sh Q0^T,  sh = sigma(Fh - I),  N = Q^T F sigma Q0 = Fh sh,
//   P = Q (sh Q0^T + Z U2^-T [d1 d2]^T),  U2 = leading 2x2 block of Us.
// The nodal forces [f1 f2 f3] = -V0 P Dm^-T, with Dm^-1 Q0 = U0^-1 and Dm^-1 [d1 d2] = the first
// two columns of I, are
//   [f1 f2 f3] = -V0 Q (sh U0^-T + [Z U2^-T, 0]),  f0 = -(f1 + f2 + f3):
// about 150 flops per element against some 400 through F and P. Sofa (kSofa) drops the rotation
// derivative Z: [f1 f2 f3] = -V0 Q sh U0^-T, which is -R K0 (R^T x - x0) with R = Q Q0^T.
void CorotationalTetrahedronFEM::addForce(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f) const {
    // Polar: R sigma(S - I) in both formulations (the Sofa force is the energy gradient there)
    if (method_ != Method::Large) TetForceField::addForce(x, f);
    else if (formulation_ == Formulation::Sofa) addLargeForce<true>(x, f);
    else addLargeForce<false>(x, f);
}

template <bool kSofa>
void CorotationalTetrahedronFEM::addLargeForce(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> f) const {
    const TetElements& el = getElements();
    el.checkSize(x.size(), "addForce: x");
    el.checkSize(f.size(), "addForce: f");
    const double* X = x.data();
    double* out = f.data();
    for (int e = 0; e < el.getNumElements(); ++e) {
        const Tet& t = el.getTet(e);
        const LargeRest& r = largeRest_[e];
        double d[3][3];  // d[a] = x_{a+1} - x_0
        loadEdgeVectors(X, t, d);
        const double n[3] = {d[0][1] * d[1][2] - d[0][2] * d[1][1], d[0][2] * d[1][0] - d[0][0] * d[1][2],
                             d[0][0] * d[1][1] - d[0][1] * d[1][0]};
        const double e1Sq = d[0][0] * d[0][0] + d[0][1] * d[0][1] + d[0][2] * d[0][2];
        const double nSq = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        if (!(e1Sq > r.e1Min2 && nSq > r.nMin2)) {
            // Degenerate edge frame: the Polar rotation (calcFirstPiola falls back to it).
            el.addElementForce(e, calcFirstPiola(e, el.calcDeformationGradient(x, e)), f);
            continue;
        }
        // The frame Q = [a b c] and Us = Q^T Ds
        const double u11 = std::sqrt(e1Sq), nNorm = std::sqrt(nSq);
        double q[3][3];  // q[j] = column j of Q
        SORO_UNROLL
        for (int i = 0; i < 3; ++i) {
            q[0][i] = d[0][i] / u11;
            q[2][i] = n[i] / nNorm;
        }
        q[1][0] = q[2][1] * q[0][2] - q[2][2] * q[0][1];
        q[1][1] = q[2][2] * q[0][0] - q[2][0] * q[0][2];
        q[1][2] = q[2][0] * q[0][1] - q[2][1] * q[0][0];
        auto dot = [](const double* u, const double* v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; };
        const double u12 = dot(q[0], d[1]), u22 = nNorm / u11, u13 = dot(q[0], d[2]), u23 = dot(q[1], d[2]),
                     u33 = dot(q[2], d[2]);
        // Fh = Us U0^-1 (upper triangular)
        const double* w = r.U0inv;  // (11, 12, 13, 22, 23, 33)
        const double f11 = u11 * w[0], f12 = u11 * w[1] + u12 * w[3], f13 = u11 * w[2] + u12 * w[4] + u13 * w[5];
        const double f22 = u22 * w[3], f23 = u22 * w[4] + u23 * w[5], f33 = u33 * w[5];
        // sh = mu (H + H^T) + lambda tr(H) I, H = Fh - I
        const Lame& m = lame_[e];
        const double tr = m.lambda * (f11 + f22 + f33 - 3);
        const double s11 = 2 * m.mu * (f11 - 1) + tr, s22 = 2 * m.mu * (f22 - 1) + tr, s33 = 2 * m.mu * (f33 - 1) + tr;
        const double s12 = m.mu * f12, s13 = m.mu * f13, s23 = m.mu * f23;
        // S = sh U0^-T (+ [Z U2^-T, 0] for Energy); U0^-T is lower triangular
        double S[3][3] = {{s11 * w[0] + s12 * w[1] + s13 * w[2], s12 * w[3] + s13 * w[4], s13 * w[5]},
                          {s12 * w[0] + s22 * w[1] + s23 * w[2], s22 * w[3] + s23 * w[4], s23 * w[5]},
                          {s13 * w[0] + s23 * w[1] + s33 * w[2], s23 * w[3] + s33 * w[4], s33 * w[5]}};
        if (!kSofa) {
            // Z from N = Fh sh: Z10 = N10 - N01, Z20 = N20 - N02, Z21 = N21 - N12; row 0 of Z U2^-T is zero
            const double z10 = f22 * s12 + f23 * s13 - (f11 * s12 + f12 * s22 + f13 * s23);
            const double z20 = f33 * s13 - (f11 * s13 + f12 * s23 + f13 * s33);
            const double z21 = f33 * s23 - (f22 * s23 + f23 * s33);
            S[1][0] += z10 / u11;
            S[2][0] += z20 / u11 - z21 * u12 / (u11 * u22);
            S[2][1] += z21 / u22;
        }
        // [f1 f2 f3] = -V0 Q S
        double sum[3] = {0, 0, 0};
        SORO_UNROLL
        for (int b = 0; b < 3; ++b)
            SORO_UNROLL
            for (int i = 0; i < 3; ++i) {
                const double fb = -r.volume * (q[0][i] * S[0][b] + q[1][i] * S[1][b] + q[2][i] * S[2][b]);
                out[3 * t[b + 1] + i] += fb;
                sum[i] += fb;
            }
        SORO_UNROLL
        for (int i = 0; i < 3; ++i) out[3 * t[0] + i] -= sum[i];
    }
}

CorotationalTetrahedronFEM::CorotationalTetrahedronFEM(const std::vector<Vec3>& rest, const std::vector<Tet>& tets,
                                                       const ElementValues& E, const ElementValues& nu,
                                                       Method method, Formulation formulation)
    : CorotationalTetrahedronFEM(TetElements(rest, tets), lameFromYoungPoisson(E, nu, tets.size()), method, formulation) {}

CorotationalTetrahedronFEM::CorotationalTetrahedronFEM(const Eigen::VectorXd& rest, const std::vector<Tet>& tets,
                                                       const ElementValues& E, const ElementValues& nu,
                                                       Method method, Formulation formulation)
    : CorotationalTetrahedronFEM(TetElements(rest, tets), lameFromYoungPoisson(E, nu, tets.size()), method, formulation) {}

bool CorotationalTetrahedronFEM::useEdgeFrame(int e, const Mat3& F) const {
    if (method_ != Method::Large) return false;
    // Edge frame defined: |e1| and |e1 x e2| not collapsed relative to rest (the bounds of
    // largeRest_, which addForce applies to the edges directly)
    const Mat3& Dm = getElements().getRest(e).Dm;
    const Vec3 e1 = F * Dm.col(0), e2 = F * Dm.col(1);
    return e1.squaredNorm() > largeRest_[e].e1Min2 && e1.cross(e2).squaredNorm() > largeRest_[e].nMin2;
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

void CorotationalTetrahedronFEM::addForceDerivative(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& v,
                                                    Eigen::Ref<Eigen::VectorXd> df) const {
    if (!(formulation_ == Formulation::Sofa && method_ == Method::Large)) return TetForceField::addForceDerivative(x, v, df);
    const TetElements& el = getElements();
    el.checkSize(x.size(), "addForceDerivative: x");
    el.checkSize(v.size(), "addForceDerivative: v");
    el.checkSize(df.size(), "addForceDerivative: df");
    using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
    using DualMat3 = Eigen::Matrix<Dual, 3, 3>;
    using DualVec3 = Eigen::Matrix<Dual, 3, 1>;
    for (int e = 0; e < el.getNumElements(); ++e) {
        const Tet& t = el.getTet(e);
        const Mat3 F = el.calcDeformationGradient(x, e);
        const TetRest& rest = el.getRest(e);
        if (!useEdgeFrame(e, F)) {
            // The Polar fallback: its force is the corotated energy's gradient, its Hessian the exact derivative.
            Mat12 Ke;
            calcEnergyElementStiffness(e, F, Ke);
            subtractElementProduct(t, Ke, v, df);
            continue;
        }
        // dF = sum_a v_a g_a^T, then dP = d/ds P(F + s dF) at s = 0 for P = R(F) sigma(sym(R^T F - I)).
        Mat3 dF = Mat3::Zero();
        for (int a = 0; a < 4; ++a) dF += v.segment<3>(3 * t[a]) * rest.G.col(a).transpose();
        DualMat3 Fd;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) Fd(i, j) = Dual(F(i, j), Eigen::Matrix<double, 1, 1>(dF(i, j)));
        const DualVec3 e1 = Fd * rest.Dm.col(0).cast<Dual>(), e2 = Fd * rest.Dm.col(1).cast<Dual>();
        const DualMat3 R = edgeFrame<Dual>(e1, e2) * restFrame_[e].transpose().cast<Dual>();
        const DualMat3 P = R * hookeStress<DualMat3>(R.transpose() * Fd - DualMat3::Identity(), lame_[e]);
        Mat3 dP;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) dP(i, j) = P(i, j).derivatives()[0];
        el.addElementForce(e, dP, df);  // df_a += -V0 dP g_a
    }
}

Mat3 CorotationalTetrahedronFEM::calcSofaFirstPiola(int e, const Mat3& R, const Mat3& F) const {
    // P = R sigma(sym(R^T F - I)): the nodal forces -V0 P g_a are -R K0 (R^T x - x0)
    return R * hookeStress<Mat3>(R.transpose() * F - Mat3::Identity(), lame_[e]);
}

void CorotationalTetrahedronFEM::calcRotatedLinearStiffness(int e, const Mat3& R, Mat12& Ke) const {
    rotatedLinearStiffness(getElements().getRest(e), lame_[e], R, Ke);
}

Mat3 CorotationalTetrahedronFEM::calcFirstPiola(int e, const Mat3& F) const {
    const bool edgeFrame = useEdgeFrame(e, F);
    // Sofa, Large: R sigma(sym H) with R = Q Q0^T, without the derivative of R
    if (edgeFrame && formulation_ == Formulation::Sofa) return calcSofaFirstPiola(e, calcElementRotation(e, F), F);
    // Energy, Large: closed-form gradient including dR/dF
    if (edgeFrame) return largeFirstPiola<double>(F, getElements().getRest(e).Dm, restFrame_[e], lame_[e]);
    // Polar (both formulations, and Large's fallback): P = R sigma(S - I)
    const Polar p = calcPolar(F);
    return p.R * hookeStress<Mat3>(p.S - Mat3::Identity(), lame_[e]);
}

Mat9 CorotationalTetrahedronFEM::calcTangent(int e, const Mat3& F) const {
    const Lame& m = lame_[e];
    Mat9 A;
    if (formulation_ == Formulation::Sofa) {
        // dP = R C(R^T dF) at frozen R: A = (I x R) C (I x R^T), block by block
        const Mat3 R = calcElementRotation(e, F);
        const Mat9 C = hookeTangent(m);
        for (int J = 0; J < 3; ++J)
            for (int L = 0; L < 3; ++L) A.block<3, 3>(3 * J, 3 * L) = R * C.block<3, 3>(3 * J, 3 * L) * R.transpose();
        return A;
    }
    return calcEnergyTangent(e, F);
}

Mat9 CorotationalTetrahedronFEM::calcEnergyTangent(int e, const Mat3& F) const {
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
    bool bySvd;
    Polar p = calcPolar(F, bySvd);
    if (!bySvd) p.Ginv = (p.S.trace() * Mat3::Identity() - p.S).inverse();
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

void CorotationalTetrahedronFEM::calcElementStiffnessMatrix(int e, const Mat3& F, Mat12& Ke) const {
    if (formulation_ == Formulation::Sofa) calcRotatedLinearStiffness(e, calcElementRotation(e, F), Ke);  // R K0 R^T
    else calcEnergyElementStiffness(e, F, Ke);
}

void CorotationalTetrahedronFEM::addNewtonStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const {
    if (formulation_ == Formulation::Energy) {
        addStiffness(x, K);
        return;
    }
    const TetElements& el = getElements();
    el.checkSize(x.size(), "addNewtonStiffness: x");
    Mat12 Ke;
    for (int e = 0; e < el.getNumElements(); ++e) {
        calcEnergyElementStiffness(e, el.calcDeformationGradient(x, e), Ke);
        K.addElementMatrix(el.getTet(e), Ke);
    }
}

void CorotationalTetrahedronFEM::calcEnergyElementStiffness(int e, const Mat3& F, Mat12& Ke) const {
    const TetRest& r = getElements().getRest(e);
    const Lame& m = lame_[e];
    if (useEdgeFrame(e, F)) {
        if (!largeStiffness(r, restFrame_[e], m, F, Ke)) {
            // The AD tangent of the Energy formulation's P (calcTangent gives Sofa's for Sofa).
            getElements().calcElementStiffness(e, calcEnergyTangent(e, F), Ke);
        }
        return;
    }
    bool bySvd;
    const Polar p = calcPolar(F, bySvd);
    const double trS = p.S.trace();
    const double beta = 2 * m.mu - m.lambda * (trS - 3);
    Mat3 N;
    if (!bySvd) {
        // M = R G^-1 R^T = (tr(V) I - V)^-1 with V = R S R^T; N = beta M - mu I, whose -mu I part
    // cancels mu h_b h_a^T - mu (h_a.h_b) I (polarStiffness<false> takes N = beta M)
        const Mat3 V = F * p.R.transpose();  // = R S R^T
        Mat3 Gs = -0.5 * (V + V.transpose());
        Gs.diagonal().array() += trS;
        N = beta * inverseSymmetric(Gs);
        polarStiffness<false>(r, m, p.R, N, Ke);
    } else {
        Mat3 G = -p.S;
        G.diagonal().array() += trS;
        N = p.R * (beta * p.Ginv - m.mu * (G * p.Ginv)) * p.R.transpose();
        N = 0.5 * (N + N.transpose());
        polarStiffness<true>(r, m, p.R, N, Ke);
    }
}

void CorotationalTetrahedronFEM::calcElementForceAndStiffness(int e, const Mat3& F, Mat3& P, Mat12& Ke) const {
    if (formulation_ == Formulation::Sofa) {
        // One rotation for P = R sigma(sym(R^T F - I)) and K_e = R K0 R^T (Polar: R^T F = S)
        const Mat3 R = calcElementRotation(e, F);
        P = calcSofaFirstPiola(e, R, F);
        calcRotatedLinearStiffness(e, R, Ke);
        return;
    }
    if (useEdgeFrame(e, F) && largeStiffness(getElements().getRest(e), restFrame_[e], lame_[e], F, Ke, &P)) return;
    TetForceField::calcElementForceAndStiffness(e, F, P, Ke);
}

double CorotationalTetrahedronFEM::calcElementVonMises(int e, const Mat3& F) const {
    return vonMises(hookeStress<Mat3>(calcElementRotation(e, F).transpose() * F - Mat3::Identity(), lame_[e]));
}

void CorotationalTetrahedronFEM::addPositiveStiffness(const Eigen::Ref<const Eigen::VectorXd>& x, ElementMatrixSink& K) const {
    const TetElements& el = getElements();
    el.checkSize(x.size(), "addPositiveStiffness: x");
    // R K0_e R^T element by element (both formulations)
    Mat12 Ke;
    for (int e = 0; e < el.getNumElements(); ++e) {
        calcRotatedLinearStiffness(e, calcElementRotation(e, el.calcDeformationGradient(x, e)), Ke);
        K.addElementMatrix(el.getTet(e), Ke);
    }
}

}  // namespace soro::fem
