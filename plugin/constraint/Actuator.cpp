#include "constraint/Actuator.h"

namespace soro {

void Actuator::bindPoints(Scene& scene) {
    requireOneConstraintSolver(*this);
    points_ = ConstraintPoints::find(*this, scene);
}

void Actuator::addRow(const Eigen::VectorXd& x, Eigen::Ref<Eigen::MatrixXd> row) const {
    const Eigen::VectorXd onSelected = calcPointRow(x);
    // Scatter the row onto the whole point set, then map it to the body.
    Eigen::MatrixXd onPoints = Eigen::MatrixXd::Zero(1, 3 * points_.size());
    for (size_t k = 0; k < selected_.size(); ++k) onPoints.block<1, 3>(0, 3 * selected_[k]) += onSelected.segment<3>(3 * k).transpose();
    points_.addRowsToBody(onPoints, row);
}

void Actuator::calcPointMap(Eigen::Ref<Eigen::MatrixXd> J) const {
    J.setZero();
    for (size_t k = 0; k < selected_.size(); ++k) {
        Eigen::MatrixXd onPoints = Eigen::MatrixXd::Zero(3, 3 * points_.size());
        onPoints.block<3, 3>(0, 3 * selected_[k]).setIdentity();
        points_.addRowsToBody(onPoints, J.middleRows(3 * static_cast<Eigen::Index>(k), 3));
    }
}

}  // namespace soro
