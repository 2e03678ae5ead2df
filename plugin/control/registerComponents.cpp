#include "control/registerComponents.h"

#include "control/CircleTrajectory.h"
#include "control/EffectorGoal.h"
#include "control/ObserverClosedLoopController.h"
#include "control/OpenLoopController.h"
#include "control/WaypointTrajectory.h"

namespace soro {

void registerControlComponents(Registry& r) {
    r.setModule("control");
    r.add<ObserverClosedLoopController>("ObserverClosedLoopController",
                                        "Observer-based closed loop: dlambda = -mu W_ea^+ (y - y_d) (Eq. 18) or ddelta_a = -mu J^+ (y - y_d) (Eq. 23), y measured");
    r.add<OpenLoopController>("OpenLoopController", "The same law with y from the observer model instead of the measurement (footnote 4)");
    r.add<EffectorGoal>("EffectorGoal", "A fixed goal position per effector point");
    r.add<CircleTrajectory>("CircleTrajectory", "A goal moving on a circle: center + radius (cos, sin) of 2 pi t / period");
    r.add<WaypointTrajectory>("WaypointTrajectory", "A goal through CSV waypoints t,x,y,z, linearly interpolated");
}

}  // namespace soro
