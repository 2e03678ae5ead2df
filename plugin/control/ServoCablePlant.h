#pragma once
// The simulated robot's actuators (design.md, "The real robot"): servo-driven cables of a second
// soft body that the controller cannot see. The plant is a node of its own with its mesh (finer,
// other constants), MechanicalObject, FEM, mass, FixedConstraint, an EulerImplicitSolver (backward
// Euler with Rayleigh damping, `substeps` steps per sample) and a ConstraintSolver with one
// CableActuator per observer cable (same order) and its PositionEffector(s). ServoCablePlant is
// that node's ActuatorDriver: every command it receives is a displacement target delta_a (mm,
// the controller converts force-mode commands by Eq. 8 with the observer's W_aa), set on the
// plant's ConstraintSolver, which meets it within the cable's force bounds and at most
// maxDispVariation (mm per sample: the servo's rate limit) away from the last delta_a.
//
// Calibration (`calibrate`, default true): the plant's cables need not have the model's zero: the
// plant may be tensioned by force (its CableActuators' initialForce) before control starts and
// reach another delta_a than the observer under the same tensions (other stiffness, gravity). At
// its first command the plant records offset_i = delta_a,i(plant) - reference_i (the observer's
// delta_a,k, RobotCommand::reference) and adds it to every target, so the servos follow the
// model's increments from where they stand, as a real servo does from its own zero. With
// calibrate="false" the targets are the plant's delta_a as they are (plant and model share their
// cables' rest lengths and start together).
//
//   <Node name="Plant">
//       ... mesh, FEM, mass, FixedConstraint ...
//       <EulerImplicitSolver rayleighMass="1" rayleighStiffness="0.02" substeps="5"/>
//       <ConstraintSolver name="constraints"/>
//       <ServoCablePlant name="plant"/>
//       <MotionCaptureSensor name="mocap" sigma="0.1" seed="1"/>
//       <Node name="north"> ... <CableActuator name="north" maxDispVariation="0.5"/> ... </Node>
//       <Node name="Tip"> ... <PositionEffector name="tip"/> ... </Node>
//   </Node>
#include "control/RobotInterface.h"

namespace soro {

class ConstraintSolver;

class ServoCablePlant : public ActuatorDriver {
public:
    Link<ConstraintSolver> solver{this, "solver", "ConstraintSolver", "The plant's ConstraintSolver, whose CableActuators are the servos (default: the one of this node)"};
    Attr<bool> calibrate{this, "calibrate", true, "",
                         "true: at the first command the servos take their current delta_a as the model's (offset = plant delta_a - "
                         "the observer's), and follow the model's increments; false: targets are the plant's delta_a as they are"};

    void init(Scene& scene) override;
    void addToSystem(SystemBuilder& builder) override;

    int getActuatorCount() const override;
    bool acceptsForces() const override { return false; }
    std::unique_ptr<CommandSink> makeCommandSink(const RunContext& context) const override;
    const ConstraintSolver& getSolver() const { return *solver_; }

private:
    const ConstraintSolver* solver_ = nullptr;
};

}  // namespace soro
