#include "constraint/CableBase.h"

#include "core/Scene.h"
#include "softbody/MechanicalObject.h"

#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>

namespace soro {

void CableBase::init(Scene& scene) {
    bindPoints(scene);
    selected_ = selectPoints(*this, indices, points_);
    if (selected_.empty()) fail(indices, "a cable needs at least one point");
    if (hasPullPoint.get() && !pullPoint.isSet()) fail("missing pullPoint (or set hasPullPoint=\"false\")");
    if (!hasPullPoint.get() && pullPoint.isSet()) fail(pullPoint, "a pullPoint is given but hasPullPoint is false");
    if (!hasPullPoint.get() && selected_.size() < 2)
        fail(hasPullPoint, "without a pull point a cable needs at least two points, got " + std::to_string(selected_.size()));
    if (minForce.get() > maxForce.get())
        fail(maxForce, "contradictory limits: minForce (" + formatValue(minForce.get()) + ") > maxForce (" + formatValue(maxForce.get()) + ")");
    std::optional<Vec3> pull;
    if (hasPullPoint.get()) pull = pullPoint.get();
    geometry_ = std::make_unique<fem::CableGeometry>(pull, static_cast<int>(selected_.size()));
    // The rest length, which also rejects zero-length segments at rest: located at the pull point
    // or at the point list.
    std::vector<Vec3> rest;
    for (int i : selected_) rest.push_back(points_.getRestPositions()[i]);
    try {
        restLength_ = geometry_->calcLength(rest);
    } catch (const std::invalid_argument&) {
        Segment s = findShortestSegment(rest);
        fail(s.fromPullPoint ? static_cast<const AttributeBase&>(pullPoint) : indices, "zero-length cable segment at rest: " + s.text);
    }
    restSegments_.clear();
    if (hasPullPoint.get()) restSegments_.push_back((rest[0] - pullPoint.get()).norm());
    for (size_t k = 0; k + 1 < rest.size(); ++k) restSegments_.push_back((rest[k + 1] - rest[k]).norm());
}

std::string CableBase::describeCollapsedSegment(const Eigen::VectorXd& x, double fraction) const {
    std::vector<Vec3> p;
    cablePoints(x, p);
    const bool pull = hasPullPoint.get();
    for (size_t s = 0; s < restSegments_.size(); ++s) {
        // Segment s joins the pull point and point 0 (pull, s = 0), or points k and k + 1.
        const size_t k = pull ? s - 1 : s;
        const double length = pull && s == 0 ? (p[0] - pullPoint.get()).norm() : (p[k + 1] - p[k]).norm();
        if (length >= fraction * restSegments_[s]) continue;
        const std::string ends = pull && s == 0 ? "the pull point and point " + std::to_string(selected_[0])
                                                : "points " + std::to_string(selected_[k]) + " and " + std::to_string(selected_[k + 1]);
        char lengths[64];
        std::snprintf(lengths, sizeof lengths, " are %.2g mm apart, %.3g mm at rest", length, restSegments_[s]);
        return ends + " of " + points_.getPointsObject().describe() + lengths;
    }
    return "";
}

CableBase::Segment CableBase::findShortestSegment(const std::vector<Vec3>& p) const {
    // Segments in cable order: pull point -> p_0 (if any), then p_k -> p_{k+1}.
    const std::string of = " of " + points_.getPointsObject().describe();
    Segment best{false, ""};
    double shortest = std::numeric_limits<double>::infinity();
    if (hasPullPoint.get()) {
        shortest = (p[0] - pullPoint.get()).norm();
        best = {true, "the pull point coincides with point " + std::to_string(selected_[0]) + of + " (at " + formatValue(p[0]) + " mm)"};
    }
    for (size_t k = 0; k + 1 < p.size(); ++k) {
        const double length = (p[k + 1] - p[k]).norm();
        if (length < shortest) {
            shortest = length;
            best = {false, "points " + std::to_string(selected_[k]) + " and " + std::to_string(selected_[k + 1]) + of + " coincide (at " +
                               formatValue(p[k + 1]) + " mm)"};
        }
    }
    return best;
}

void CableBase::throwZeroLengthSegment(const std::vector<Vec3>& p) const {
    throw std::runtime_error(describe() + ": zero-length cable segment: " + findShortestSegment(p).text);
}

void CableBase::cablePoints(const Eigen::VectorXd& x, std::vector<Vec3>& out) const {
    std::vector<Vec3> all;
    points_.calcPositions(x, all);
    out.clear();
    for (int i : selected_) out.push_back(all[i]);
}

double CableBase::calcLength(const Eigen::VectorXd& x) const {
    std::vector<Vec3> p;
    cablePoints(x, p);
    try {
        return geometry_->calcLength(p);
    } catch (const std::invalid_argument&) {
        throwZeroLengthSegment(p);
    }
}

Eigen::VectorXd CableBase::calcPointRow(const Eigen::VectorXd& x) const {
    std::vector<Vec3> p;
    cablePoints(x, p);
    Eigen::VectorXd onCable(3 * p.size());
    try {
        geometry_->calcRow(p, onCable);
    } catch (const std::invalid_argument&) {
        throwZeroLengthSegment(p);
    }
    return onCable;
}

void CableBase::calcGeometricStiffness(const Eigen::VectorXd& x, double tension, Eigen::Ref<Eigen::MatrixXd> J,
                                       Eigen::Ref<Eigen::MatrixXd> G) const {
    std::vector<Vec3> p;
    cablePoints(x, p);
    try {
        geometry_->calcLengthHessian(p, G);
    } catch (const std::invalid_argument&) {
        throwZeroLengthSegment(p);
    }
    G *= tension;
    calcPointMap(J);  // one 3-row block per cable point, the mapping of that point to the body
}

}  // namespace soro
