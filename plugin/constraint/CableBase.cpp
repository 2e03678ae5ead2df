#include "constraint/CableBase.h"

#include "core/Scene.h"

#include <optional>

namespace soro {

void CableBase::init(Scene& scene) {
    points_ = ConstraintPoints::find(*this, scene);
    selected_ = selectPoints(*this, indices, points_);
    if (selected_.empty()) fail(indices, "a cable needs at least one point");
    if (hasPullPoint.get() && !pullPoint.isSet()) fail("missing pullPoint (or set hasPullPoint=\"false\")");
    if (!hasPullPoint.get() && pullPoint.isSet()) fail(pullPoint, "a pullPoint is given but hasPullPoint is false");
    if (!hasPullPoint.get() && selected_.size() < 2) fail(indices, "without a pull point a cable needs at least two points");
    if (minForce.get() > maxForce.get())
        fail(maxForce, "contradictory limits: minForce (" + formatValue(minForce.get()) + ") > maxForce (" + formatValue(maxForce.get()) + ")");
    std::optional<Vec3> pull;
    if (hasPullPoint.get()) pull = pullPoint.get();
    geometry_ = std::make_unique<fem::CableGeometry>(pull, static_cast<int>(selected_.size()));
    // The rest length, which also rejects zero-length segments at rest.
    std::vector<Vec3> rest;
    for (int i : selected_) rest.push_back(points_.getRestPositions()[i]);
    try {
        restLength_ = geometry_->calcLength(rest);
    } catch (const std::invalid_argument& e) {
        fail(hasPullPoint.get() ? static_cast<const AttributeBase&>(pullPoint) : indices,
             std::string("zero-length cable segment at rest: ") + e.what());
    }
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
    return geometry_->calcLength(p);
}

void CableBase::addRow(const Eigen::VectorXd& x, Eigen::Ref<Eigen::MatrixXd> row) const {
    std::vector<Vec3> p;
    cablePoints(x, p);
    Eigen::VectorXd onCable(3 * p.size());
    geometry_->calcRow(p, onCable);
    // Scatter the cable row onto the whole point set, then map it to the body.
    Eigen::MatrixXd onPoints = Eigen::MatrixXd::Zero(1, 3 * points_.size());
    for (size_t k = 0; k < selected_.size(); ++k) onPoints.block<1, 3>(0, 3 * selected_[k]) += onCable.segment<3>(3 * k).transpose();
    points_.addRowsToBody(onPoints, row);
}

}  // namespace soro

namespace soro {

void CableBase::calcGeometricStiffness(const Eigen::VectorXd& x, double tension, Eigen::Ref<Eigen::MatrixXd> J,
                                       Eigen::Ref<Eigen::MatrixXd> G) const {
    std::vector<Vec3> p;
    cablePoints(x, p);
    geometry_->calcLengthHessian(p, G);
    G *= tension;
    // J: one 3-row block per cable point, the mapping of that point to the body.
    J.setZero();
    for (size_t k = 0; k < selected_.size(); ++k) {
        Eigen::MatrixXd onPoints = Eigen::MatrixXd::Zero(3, 3 * points_.size());
        onPoints.block<3, 3>(0, 3 * selected_[k]).setIdentity();
        points_.addRowsToBody(onPoints, J.middleRows(3 * static_cast<Eigen::Index>(k), 3));
    }
}

}  // namespace soro
