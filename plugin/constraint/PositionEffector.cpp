#include "constraint/PositionEffector.h"

#include "core/Scene.h"

namespace soro {

void PositionEffector::init(Scene& scene) {
    requireOneConstraintSolver(*this);
    points_ = ConstraintPoints::find(*this, scene);
    selected_ = selectPoints(*this, indices, points_);
    if (effectorGoal.get().size() != selected_.size())
        fail(effectorGoal, "expected one goal per effector point (" + std::to_string(selected_.size()) + "), got " +
                               std::to_string(effectorGoal.get().size()));
    for (int j = 0; j < 3; ++j)
        if (useDirections.get()[j]) {
            if (!(directions.get()[j].norm() > 1e-12)) fail(directions, "direction " + std::to_string(j) + " is zero");
            usedDirections_.push_back(directions.get()[j].normalized());
        }
    if (usedDirections_.empty()) fail(useDirections, "no direction is used");
}

std::vector<Vec3> PositionEffector::calcPositions(const Eigen::VectorXd& x) const {
    std::vector<Vec3> all, out;
    points_.calcPositions(x, all);
    for (int i : selected_) out.push_back(all[i]);
    return out;
}

Eigen::VectorXd PositionEffector::calcValues(const Eigen::VectorXd& x) const {
    std::vector<Vec3> p = calcPositions(x);
    Eigen::VectorXd values(getRowCount());
    int row = 0;
    for (const Vec3& point : p)
        for (const Vec3& d : usedDirections_) values[row++] = d.dot(point);
    return values;
}

Eigen::VectorXd PositionEffector::getGoalValues() const {
    Eigen::VectorXd values(getRowCount());
    int row = 0;
    for (const Vec3& goal : effectorGoal.get())
        for (const Vec3& d : usedDirections_) values[row++] = d.dot(goal);
    return values;
}

Eigen::MatrixXd PositionEffector::getPointRows() const {
    Eigen::MatrixXd onSelected = Eigen::MatrixXd::Zero(getRowCount(), 3 * static_cast<Eigen::Index>(selected_.size()));
    int row = 0;
    for (size_t k = 0; k < selected_.size(); ++k)
        for (const Vec3& d : usedDirections_) onSelected.block<1, 3>(row++, 3 * static_cast<Eigen::Index>(k)) = d.transpose();
    return onSelected;
}

void PositionEffector::addRows(const Eigen::VectorXd&, Eigen::Ref<Eigen::MatrixXd> rows) const {
    const Eigen::MatrixXd onSelected = getPointRows();
    Eigen::MatrixXd onPoints = Eigen::MatrixXd::Zero(getRowCount(), 3 * points_.size());
    for (size_t k = 0; k < selected_.size(); ++k)
        onPoints.middleCols<3>(3 * selected_[k]) += onSelected.middleCols<3>(3 * static_cast<Eigen::Index>(k));
    points_.addRowsToBody(onPoints, rows);
}

}  // namespace soro
