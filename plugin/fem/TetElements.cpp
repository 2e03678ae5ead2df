#include "fem/TetElements.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace soro::fem {

namespace {
// Full unrolling of the fixed-size loops of the contraction.
#if defined(__GNUC__) && !defined(__clang__)
#define SORO_PRAGMA(x) _Pragma(#x)
#define SORO_UNROLL SORO_PRAGMA(GCC unroll 9)
#else
#define SORO_UNROLL
#endif

std::vector<Vec3> toPoints(const Eigen::Ref<const Eigen::VectorXd>& x) {
    if (x.size() % 3 != 0)
        throw std::invalid_argument("TetElements: rest position vector size " + std::to_string(x.size()) +
                                    " is not a multiple of 3");
    std::vector<Vec3> p(x.size() / 3);
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = x.segment<3>(3 * i);
    return p;
}
}  // namespace

TetElements::TetElements(const Eigen::Ref<const Eigen::VectorXd>& restPositions, std::vector<Tet> tetrahedra)
    : TetElements(toPoints(restPositions), std::move(tetrahedra)) {}

TetElements::TetElements(const std::vector<Vec3>& restPositions, std::vector<Tet> tetrahedra)
    : rest_(restPositions), tets_(std::move(tetrahedra)), data_(tets_.size()) {
    const int n = getNumNodes();
    for (std::size_t e = 0; e < tets_.size(); ++e) {
        const Tet& t = tets_[e];
        // Node indices must address the rest positions.
        for (int a = 0; a < 4; ++a)
            if (t[a] < 0 || t[a] >= n)
                throw std::invalid_argument("TetElements: element " + std::to_string(e) + " has node index " +
                                            std::to_string(t[a]) + " outside [0, " + std::to_string(n) + ")");
        // Rest edge matrix, volume and orientation (relative to the edge length scale).
        TetRest& r = data_[e];
        for (int a = 0; a < 3; ++a) r.Dm.col(a) = rest_[t[a + 1]] - rest_[t[0]];
        const double det = r.Dm.determinant();
        const double scale = r.Dm.colwise().norm().maxCoeff();
        if (!(det > 1e-12 * scale * scale * scale))
            throw std::invalid_argument("TetElements: element " + std::to_string(e) + " is " +
                                        (det < 0 ? "inverted" : "degenerate") + " (6 V0 = " + std::to_string(det) +
                                        " mm^3)");
        // Shape-function gradients: rows of Dm^-1, and g_0 = -(g_1 + g_2 + g_3).
        r.volume = det / 6;
        r.DmInv = r.Dm.inverse();
        r.G.rightCols<3>() = r.DmInv.transpose();
        r.G.col(0) = -r.G.rightCols<3>().rowwise().sum();
    }
}

Eigen::VectorXd TetElements::getRestVector() const {
    Eigen::VectorXd x(3 * rest_.size());
    for (std::size_t i = 0; i < rest_.size(); ++i) x.segment<3>(3 * i) = rest_[i];
    return x;
}

double TetElements::getTotalVolume() const {
    double v = 0;
    for (const auto& r : data_) v += r.volume;
    return v;
}

void TetElements::checkSize(Eigen::Index size, const char* what) const {
    if (size != 3 * static_cast<Eigen::Index>(rest_.size()))
        throw std::invalid_argument(std::string(what) + ": expected size 3n = " + std::to_string(3 * rest_.size()) +
                                    ", got " + std::to_string(size));
}

Mat3 TetElements::calcDeformationGradient(const Eigen::Ref<const Eigen::VectorXd>& x, int e) const {
    const Tet& t = tets_[e];
    const Vec3 x0 = x.segment<3>(3 * t[0]);
    Mat3 Ds;
    for (int a = 0; a < 3; ++a) Ds.col(a) = x.segment<3>(3 * t[a + 1]) - x0;
    return Ds * data_[e].DmInv;
}

double TetElements::calcLargestDeformationChange(const Eigen::Ref<const Eigen::VectorXd>& x, const std::vector<Mat3>& reference) const {
    checkSize(x.size(), "calcLargestDeformationChange: x");
    if (reference.size() != tets_.size()) throw std::invalid_argument("calcLargestDeformationChange: expected one reference per element");
    const double* X = x.data();
    double largest = 0;
    for (size_t e = 0; e < tets_.size(); ++e) {
        const Tet& t = tets_[e];
        const Mat3& G = data_[e].DmInv;
        const Mat3& R = reference[e];
        double d[3][3];  // d[a] = x_{a+1} - x_0
        loadEdgeVectors(X, t, d);
        SORO_UNROLL
        for (int j = 0; j < 3; ++j)
            SORO_UNROLL
            for (int i = 0; i < 3; ++i)
                largest = std::max(largest, std::abs(d[0][i] * G(0, j) + d[1][i] * G(1, j) + d[2][i] * G(2, j) - R(i, j)));
    }
    return largest;
}

void TetElements::addElementForce(int e, const Mat3& P, Eigen::Ref<Eigen::VectorXd> f) const {
    const Tet& t = tets_[e];
    const TetRest& r = data_[e];
    // [f_1 f_2 f_3] = -V0 P Dm^-T; f_0 balances them.
    const Mat3 f123 = (-r.volume) * P * r.DmInv.transpose();
    for (int a = 0; a < 3; ++a) f.segment<3>(3 * t[a + 1]) += f123.col(a);
    f.segment<3>(3 * t[0]) -= f123.rowwise().sum();
}

void TetElements::calcElementStiffness(int e, const Mat9& A, Mat12& Ke) const {
    const TetRest& r = data_[e];
    contractElementTangent(A, r.DmInv.transpose(), r.volume, Ke);  // column b of Dm^-T is g_{b+1}
}

void contractElementTangent(const Mat9& A, const Mat3& g, double V0, Mat12& Ke) {
    // AB(iJ, 3b+k) = V0 sum_L A(iJ, k+3L) g_bL: the tangent applied to dF = dx_b g_b^T (nodes
    // 1..3), column by column (contiguous, vectorized).
    Mat9 AB;
    for (int b = 0; b < 3; ++b) {
        const double g0 = V0 * g(0, b), g1 = V0 * g(1, b), g2 = V0 * g(2, b);
        for (int k = 0; k < 3; ++k) AB.col(3 * b + k) = A.col(k) * g0 + A.col(k + 3) * g1 + A.col(k + 6) * g2;
    }
    // Blocks a <= b of nodes 1..3: K_ab(:, k) = sum_J g_aJ AB(3J..3J+2, 3b+k); K_ba = K_ab^T.
    double K[3][3][3][3];  // [a][b][i][k]
    SORO_UNROLL
    for (int b = 0; b < 3; ++b)
        SORO_UNROLL
        for (int c = 0; c <= b; ++c)
            SORO_UNROLL
            for (int k = 0; k < 3; ++k) {
                const double* col = AB.col(3 * b + k).data();
                SORO_UNROLL
                for (int i = 0; i < 3; ++i) {
                    const double v = g(0, c) * col[i] + g(1, c) * col[i + 3] + g(2, c) * col[i + 6];
                    K[c][b][i][k] = v;
                    K[b][c][k][i] = v;
                }
            }
    // Node 0 from g_0 = -(g_1 + g_2 + g_3): K_0b = -sum_a K_ab, K_00 = -sum_b K_0b.
    double* ke = Ke.data();  // Ke(r, c) = ke[r + 12 c]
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

}  // namespace soro::fem
