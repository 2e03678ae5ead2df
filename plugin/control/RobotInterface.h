#pragma once
// The controller-robot boundary: what a hardware bridge implements (design.md, "The real robot").
// Commands go out (one per cable: a displacement target delta_a, mm, or a tension lambda, mN);
// measurements come in (time-stamped effector positions, mm). soro's simulated robot
// (ServoCablePlant + MotionCaptureSensor) implements both; a real robot's driver would implement
// the same two components (in a plugin) and the scene would link them from its controller:
//
//   <ObserverClosedLoopController name="controller" plant="@/Robot/plant" sensor="@/Robot/mocap"/>
//
// Per sample k (t_k = k T): the observer (the controller's ConstraintSolver) and the plant's own
// solvers compute sample k (Phase::Solve, commands of sample k-1 applied); the controller
// (Phase::Control) takes the measurement y_k from its MeasurementSource, computes its commands and
// sends them to the observer (setCommand) and, through the CommandSink, to the plant, which applies
// them over [t_k, t_k+1]. See docs/control.md, "The simulated robot".
//
// Model / state: the components (ActuatorDriver, EffectorSensor) hold attributes only; what a
// run changes (a noise generator, a connection) lives in the per-run CommandSink / MeasurementSource.
#include "constraint/Actuator.h"
#include "constraint/ConstraintSpace.h"
#include "core/Component.h"
#include "core/Sample.h"

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace soro {

// ---- Measurements in ----

// What the controller is told the effector is: positions of the effector rows (the layout of
// ConstraintSpace::deltaE: 3 rows per point, or one per used direction, effectors in scene order).
struct EffectorMeasurement {
    double time = 0;       // s, when it was measured
    Eigen::VectorXd rows;  // mm
};

// Where measurements come from (per run): the boundary a sensor driver implements.
class MeasurementSource {
public:
    virtual ~MeasurementSource() = default;
    // "ideal plant (the observer's delta_e)", for messages.
    virtual std::string describe() const = 0;
    // The measurement at sample k; `observer` is the model's constraint space at k (a real sensor
    // ignores it; the ideal plant returns its delta_e).
    virtual EffectorMeasurement measure(const SampleInfo& sample, const ConstraintSpace& observer) = 0;
};

// The ideal plant: plant = observer, no noise. The measurement is the observer's delta_e.
class ObserverAsPlant final : public MeasurementSource {
public:
    std::string describe() const override { return "ideal plant (the observer's delta_e)"; }
    EffectorMeasurement measure(const SampleInfo& sample, const ConstraintSpace& observer) override {
        return {sample.time, observer.deltaE};
    }
};

// A sensor component (motion capture, or a real tracker's driver): the controller's `sensor` link.
class EffectorSensor : public Component {
public:
    // Effector rows per measurement (must equal the observer's).
    virtual int getRowCount() const = 0;
    virtual std::unique_ptr<MeasurementSource> makeMeasurementSource(const RunContext& context) const = 0;
};

// ---- Commands out ----

// The commands issued after sample k, to hold over [t_k, t_k+1]: one per cable, in the order of
// the observer's actuators. Kind::Displacement: a shortening target delta_a (mm); Kind::Force: a
// tension target lambda (mN), only to drivers that acceptForces().
//
// Displacement targets are in the model's frame (delta_a = L0 - L of the observer's cables).
// `reference` is the observer's delta_a,k (mm) at the sample: a driver whose cable zero is not the
// model's (any real servo, or a plant tensioned by force before control starts) calibrates at its
// first command, offset = its own delta_a - reference, and adds the offset to every target; the
// robot then follows the model's increments delta_a target - delta_a,k (Eq. 8).
struct RobotCommand {
    long sample = 0;   // k
    double time = 0;   // t_k, s
    std::vector<ActuatorCommand> cables;
    Eigen::VectorXd reference;  // observer's delta_a,k (mm), one per cable
};

// Where commands go (per run): the boundary an actuator driver implements.
class CommandSink {
public:
    virtual ~CommandSink() = default;
    virtual std::string describe() const = 0;
    virtual void send(const RobotCommand& command) = 0;
};

// An actuator component (the simulated plant's servos, or a real robot's driver): the
// controller's `plant` link.
class ActuatorDriver : public Component {
public:
    virtual int getActuatorCount() const = 0;
    // false (servo-driven cables): the controller converts force-mode commands into displacement
    // targets delta_a,k + W_aa (lambda_cmd - lambda_k) with the observer's W_aa (Eq. 8) before
    // sending, so the driver needs no model.
    virtual bool acceptsForces() const = 0;
    virtual std::unique_ptr<CommandSink> makeCommandSink(const RunContext& context) const = 0;
};

}  // namespace soro
