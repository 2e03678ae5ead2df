#pragma once
// An effector (SoftRobots' PositionEffector): points of its node's point set whose positions are
// observed (delta_e, Eq. 4) and driven toward effectorGoal by the controllers. Each point gives
// one row per used direction: delta_e = d . p (mm), H_e = d on the point, mapped to the body.
#include "constraint/ConstraintPoints.h"

namespace soro {

class PositionEffector : public Component {
public:
    Attr<std::vector<int>> indices{this, "indices", {}, "", "Effector points (default: all)"};
    Attr<std::vector<Vec3>> effectorGoal{this, "effectorGoal", {}, "mm", "Goal of each point (usually a link, e.g. @../goal.position)",
                                         Check().required()};
    Attr<std::vector<int>> useDirections{this, "useDirections", {1, 1, 1}, "", "Which directions are used (1) or not (0)",
                                         Check().count({3}).range(0, 1)};
    Attr<std::vector<Vec3>> directions{this, "directions", {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()}, "",
                                       "The three directions (rows) of each point", Check().count({3})};
    Attr<double> weight{this, "weight", 1.0, "",
                        "Weight w of this effector's rows for the observer controllers: their pseudo-inverses solve the "
                        "least-squares problem with the rows scaled by sqrt(w) (matters when not every row can be met)",
                        Check().positive()};

    void init(Scene& scene) override;
    const ConstraintPoints& getPoints() const { return points_; }
    int getRowCount() const { return static_cast<int>(selected_.size() * usedDirections_.size()); }
    // delta_e (rows) at body positions x, and the goal values of the same rows.
    Eigen::VectorXd calcValues(const Eigen::VectorXd& x) const;
    Eigen::VectorXd getGoalValues() const;
    // rows (getRowCount() x 3n) += H_e at x (constant on the points; the mapping is linear).
    void addRows(const Eigen::VectorXd& x, Eigen::Ref<Eigen::MatrixXd> rows) const;
    // The same rows on the effector's points (getRowCount() x 3k, point k of getSelectedPoints() at 3k).
    Eigen::MatrixXd getPointRows() const;
    const std::vector<int>& getSelectedPoints() const { return selected_; }
    // Measured positions of the points at x (for reports).
    std::vector<Vec3> calcPositions(const Eigen::VectorXd& x) const;

private:
    ConstraintPoints points_;
    std::vector<int> selected_;
    std::vector<Vec3> usedDirections_;
};

}  // namespace soro
