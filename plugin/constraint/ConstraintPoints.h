#pragma once
// The points a cable or an effector acts on: the mapped points of its node (a MechanicalObject
// with a BarycentricMapping into the soft body), or, in the soft body's own node, the body's
// nodes themselves. Maps positions from the body state and constraint rows back to the body.
#include "core/Component.h"

#include <Eigen/Core>

namespace soro {

class BarycentricMapping;
class MechanicalObject;

class ConstraintPoints {
public:
    // The point set of `user`'s node; throws SceneError at `user` when there is none.
    static ConstraintPoints find(const Component& user, Scene& scene);

    const MechanicalObject& getBody() const { return *body_; }
    const MechanicalObject& getPointsObject() const { return *points_; }  // == body when not mapped
    const BarycentricMapping* getMapping() const { return mapping_; }
    int size() const;
    const std::vector<Vec3>& getRestPositions() const;
    // Positions of the points for body positions x (3n).
    void calcPositions(const Eigen::VectorXd& x, std::vector<Vec3>& out) const;
    // rowsOnBody (r x 3n) += rowsOnPoints (r x 3 size()) mapped to the body's DOFs.
    void addRowsToBody(const Eigen::Ref<const Eigen::MatrixXd>& rowsOnPoints, Eigen::Ref<Eigen::MatrixXd> rowsOnBody) const;

private:
    const MechanicalObject* body_ = nullptr;
    const MechanicalObject* points_ = nullptr;
    const BarycentricMapping* mapping_ = nullptr;
};

// Checks an index list against a point set ("index 7 is out of range (4 points)"); an empty
// list means all points, in order.
std::vector<int> selectPoints(const Component& user, const Attr<std::vector<int>>& indices, const ConstraintPoints& points);

// Checks that exactly one ConstraintSolver is in `user`'s node or above: the one that will act
// on this cable or effector. Throws SceneError at `user` when there is none (nothing would act on
// it) or several (each would drive the body).
void requireOneConstraintSolver(const Component& user);

}  // namespace soro
