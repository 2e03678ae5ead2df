#include "fem/TetElements.h"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

namespace soro::fem {

namespace {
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
    const Mat3 g = r.DmInv.transpose();  // column b = g_{b+1}
    // AB(iJ, 3b+k) = sum_L A(iJ, k+3L) g_bL: the tangent applied to dF = dx_b g_b^T.
    Mat9 AB;
    for (int b = 0; b < 3; ++b)
        for (int k = 0; k < 3; ++k)
            AB.col(3 * b + k) = A.col(k) * g(0, b) + A.col(k + 3) * g(1, b) + A.col(k + 6) * g(2, b);
    // K9(3a+i, 3b+k) = V0 sum_J g_aJ AB(i+3J, 3b+k): nodes 1..3.
    Mat9 K9;
    for (int a = 0; a < 3; ++a)
        for (int i = 0; i < 3; ++i)
            K9.row(3 * a + i) = r.volume * (AB.row(i) * g(0, a) + AB.row(i + 3) * g(1, a) + AB.row(i + 6) * g(2, a));
    // Node 0 rows/columns from g_0 = -(g_1 + g_2 + g_3).
    Ke.bottomRightCorner<9, 9>() = K9;
    for (int b = 0; b < 3; ++b) {
        const Mat3 col = -(K9.block<3, 3>(0, 3 * b) + K9.block<3, 3>(3, 3 * b) + K9.block<3, 3>(6, 3 * b));
        Ke.block<3, 3>(0, 3 * b + 3) = col;
    }
    for (int a = 0; a < 3; ++a) {
        const Mat3 row = -(K9.block<3, 3>(3 * a, 0) + K9.block<3, 3>(3 * a, 3) + K9.block<3, 3>(3 * a, 6));
        Ke.block<3, 3>(3 * a + 3, 0) = row;
    }
    Ke.block<3, 3>(0, 0) = -(Ke.block<3, 3>(0, 3) + Ke.block<3, 3>(0, 6) + Ke.block<3, 3>(0, 9));
}

}  // namespace soro::fem
