#pragma once
// Goals of the controllers (y_d of Eq. 17-18 of the seed paper): World positions (mm) of the
// effector points at time t. A controller links one with goal="@name"; without it, it uses the
// PositionEffectors' own effectorGoal (which may itself be a data link to an EffectorGoal's
// `position`, e.g. effectorGoal="@../goal.position"). A goal gives one position per effector point,
// the effectors' points in scene order; the controller turns them into effector rows (the used
// directions of each PositionEffector).
//
// origin="start" makes the positions offsets from where the effector is measured at the first
// control sample (y_0 of the run): y_d(t) = y_0 + p(t). That is how an experimenter sets a goal on
// a real robot ("move 20 mm up from where it rests"), and it keeps a goal at the same distance
// from the start when the robot's rest position changes (another stiffness, a load). With a
// startWindow the origin is the mean of the measurements over that time up to the first control
// sample (samples k0 - n ... k0, n = round(startWindow / dt)).
#include "core/Component.h"

#include <vector>

namespace soro {

class Goal : public Component {
public:
    Attr<std::string> origin{this, "origin", "world", "",
                             "What the positions are relative to: world (World coordinates) or start (offsets from the "
                             "effector points' measured positions at the first control sample)",
                             Check().oneOf({"world", "start"})};

    Attr<double> startWindow{this, "startWindow", 0.0, "s",
                             "With origin=\"start\": the origin is the mean measured position over this time up to the first "
                             "control sample (0: that sample's measurement alone), e.g. to average a sway or the sensor's noise out",
                             Check().nonNegative()};

    bool isRelativeToStart() const { return origin.get() == "start"; }
    // Number of positions calcPositions returns (fixed once the scene is built).
    virtual int getPointCount() const = 0;
    // The goal positions at time t (s), mm: World, or offsets from the start (origin).
    virtual std::vector<Vec3> calcPositions(double time) const = 0;
};

}  // namespace soro
