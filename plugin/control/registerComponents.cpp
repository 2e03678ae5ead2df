#include "control/registerComponents.h"

#include "control/ActuatorSchedule.h"
#include "control/AdaptiveObserver.h"
#include "control/CircleTrajectory.h"
#include "control/ControllerMonitor.h"
#include "control/EffectorGoal.h"
#include "control/MotionCaptureSensor.h"
#include "control/ObserverClosedLoopController.h"
#include "control/OpenLoopController.h"
#include "control/PythonController.h"
#include "control/RigidBallDisturbance.h"
#include "control/ServoCablePlant.h"
#include "control/WaypointTrajectory.h"

namespace soro {

void registerControlComponents(Registry& r) {
    r.setModule("control");
    r.add<ObserverClosedLoopController>("ObserverClosedLoopController",
                                        "Observer-based closed loop: dlambda = -mu W_ea^+ (y - y_d) (Eq. 18) or ddelta_a = -mu J^+ (y - y_d) (Eq. 23), y measured");
    r.add<OpenLoopController>("OpenLoopController", "The same law with y from the observer model instead of the measurement (footnote 4)");
    r.add<PythonController>("PythonController",
                            "A control law written in Python: a soro.ControlLaw subclass from a file, compute(ctx) at every control sample");
    r.add<AdaptiveObserver>("AdaptiveObserver",
                            "Corrects the observer's FEM model from the measurements while it controls: stiffness scales and an effector load by recursive least squares on the model's sensitivities");
    r.add<ActuatorSchedule>("ActuatorSchedule", "An actuator's command (force or displacement: tension, pressure, shortening, volume growth) piecewise linear in time");
    r.add<EffectorGoal>("EffectorGoal", "A fixed goal position per effector point");
    r.add<CircleTrajectory>("CircleTrajectory", "A goal moving on a circle: center + radius (cos, sin) of 2 pi t / period");
    r.add<WaypointTrajectory>("WaypointTrajectory", "A goal through CSV waypoints t,x,y,z, linearly interpolated");
    r.add<ControllerMonitor>("ControllerMonitor", "Writes a controller's samples as CSV: measured and desired effector rows, error, lambda and delta_a per cable, saturation flag");
    r.add<ServoCablePlant>("ServoCablePlant", "The simulated robot's servo-driven cables: the controller's displacement targets set on the plant's ConstraintSolver");
    r.add<MotionCaptureSensor>("MotionCaptureSensor", "Measures the plant's effector rows with seeded Gaussian noise (sigma, mm)");
    r.add<RigidBallDisturbance>("RigidBallDisturbance",
                                "An unmodelled ball on a string hanging from the plant's effector: a pendulum whose pull loads the plant");
}

}  // namespace soro
