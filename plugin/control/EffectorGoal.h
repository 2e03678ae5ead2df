#pragma once
// A fixed goal: one World position per effector point (mm). Its `position` is a list of points,
// so a PositionEffector can take it as a data link: effectorGoal="@../goal.position".
#include "control/Goal.h"

namespace soro {

class EffectorGoal : public Goal {
public:
    Attr<std::vector<Vec3>> position{this, "position", {}, "mm", "Goal position of each effector point (World), e.g. \"100 5 20\"",
                                     Check().required()};

    void init(Scene& scene) override;
    int getPointCount() const override { return static_cast<int>(position.get().size()); }
    std::vector<Vec3> calcPositions(double) const override { return position.get(); }
};

}  // namespace soro
