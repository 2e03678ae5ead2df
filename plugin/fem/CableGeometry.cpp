#include "fem/CableGeometry.h"

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace soro::fem {

CableGeometry::CableGeometry(std::optional<Vec3> pullPoint, int numPoints)
    : pullPoint_(std::move(pullPoint)), numPoints_(numPoints) {
    const int minPoints = pullPoint_ ? 1 : 2;
    if (numPoints_ < minPoints)
        throw std::invalid_argument("CableGeometry: a cable " + std::string(pullPoint_ ? "with" : "without") +
                                    " a pull point needs at least " + std::to_string(minPoints) + " points (got " +
                                    std::to_string(numPoints_) + ")");
    if (pullPoint_ && !pullPoint_->allFinite())
        throw std::invalid_argument("CableGeometry: the pull point is not finite");
}

template <class Segment>
void CableGeometry::forEachSegment(const std::vector<Vec3>& points, Segment&& segment) const {
    if (static_cast<int>(points.size()) != numPoints_)
        throw std::invalid_argument("CableGeometry: got " + std::to_string(points.size()) + " points, expected " +
                                    std::to_string(numPoints_));
    // Each segment must have a direction.
    const auto visit = [&](const Vec3& a, const Vec3& b, int iA, int iB) {
        const double length = (b - a).norm();
        if (!(length > 1e-12 * (1 + a.norm() + b.norm()))) {
            std::ostringstream s;
            if (iA < 0)
                s << "the pull point coincides with point " << iB;
            else
                s << "points " << iA << " and " << iB << " coincide";
            s << " (at " << b.x() << ' ' << b.y() << ' ' << b.z() << " mm)";
            throw std::invalid_argument(s.str());
        }
        segment(a, b, iA, iB, length);
    };
    if (pullPoint_) visit(*pullPoint_, points[0], -1, 0);
    for (int i = 0; i + 1 < numPoints_; ++i) visit(points[i], points[i + 1], i, i + 1);
}

double CableGeometry::calcLength(const std::vector<Vec3>& points) const {
    double L = 0;
    forEachSegment(points, [&](const Vec3&, const Vec3&, int, int, double length) { L += length; });
    return L;
}

void CableGeometry::calcRow(const std::vector<Vec3>& points, Eigen::Ref<Eigen::VectorXd> rowOnPoints) const {
    if (rowOnPoints.size() != 3 * static_cast<Eigen::Index>(numPoints_))
        throw std::invalid_argument("CableGeometry: row has size " + std::to_string(rowOnPoints.size()) +
                                    ", expected 3 x " + std::to_string(numPoints_) + " points");
    rowOnPoints.setZero();
    // d|b - a|/db = u, d|b - a|/da = -u with u = (b - a)/|b - a|; H = -dL/dp.
    forEachSegment(points, [&](const Vec3& a, const Vec3& b, int iA, int iB, double length) {
        const Vec3 u = (b - a) / length;
        if (iA >= 0) rowOnPoints.segment<3>(3 * iA) += u;
        rowOnPoints.segment<3>(3 * iB) -= u;
    });
}

}  // namespace soro::fem

namespace soro::fem {

void CableGeometry::calcLengthHessian(const std::vector<Vec3>& points, Eigen::Ref<Eigen::MatrixXd> hessian) const {
    const Eigen::Index size = 3 * static_cast<Eigen::Index>(numPoints_);
    if (hessian.rows() != size || hessian.cols() != size)
        throw std::invalid_argument("CableGeometry: Hessian must be " + std::to_string(size) + " square");
    hessian.setZero();
    forEachSegment(points, [&](const Vec3& a, const Vec3& b, int iA, int iB, double length) {
        const Vec3 u = (b - a) / length;
        const Eigen::Matrix3d block = (Eigen::Matrix3d::Identity() - u * u.transpose()) / length;
        hessian.block<3, 3>(3 * iB, 3 * iB) += block;
        if (iA < 0) return;
        hessian.block<3, 3>(3 * iA, 3 * iA) += block;
        hessian.block<3, 3>(3 * iA, 3 * iB) -= block;
        hessian.block<3, 3>(3 * iB, 3 * iA) -= block;
    });
}

}  // namespace soro::fem
