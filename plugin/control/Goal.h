#pragma once
// Goals of the controllers (y_d of Eq. 17-18 of the seed paper): World positions (mm) of the
// effector points at time t. A controller links one with goal="@name"; without it, it uses the
// PositionEffectors' own effectorGoal (which may itself be a data link to an EffectorGoal's
// `position`, e.g. effectorGoal="@../goal.position"). A goal gives one position per effector point,
// the effectors' points in scene order; the controller turns them into effector rows (the used
// directions of each PositionEffector).
#include "core/Component.h"

#include <vector>

namespace soro {

class Goal : public Component {
public:
    // Number of positions calcPositions returns (fixed once the scene is built).
    virtual int getPointCount() const = 0;
    // The goal positions at time t (s), World, mm.
    virtual std::vector<Vec3> calcPositions(double time) const = 0;
};

}  // namespace soro
