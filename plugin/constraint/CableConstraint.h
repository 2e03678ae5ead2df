#pragma once
// Direct cable actuation (SoftRobots' CableConstraint): at every sample the cable is shortened by
// `value` mm (valueType="displacement") or pulled with a tension of `value` mN
// (valueType="force"), within the limits of CableBase. Results per sample (delta_a, lambda,
// length, saturation) are reported by the ConstraintSolver (ConstraintMonitor).
#include "constraint/CableBase.h"

namespace soro {

class CableConstraint : public CableBase {
public:
    Attr<std::string> valueType{this, "valueType", "displacement", "", "displacement (value in mm) or force (value in mN)",
                                Check().oneOf({"displacement", "force"})};
    Attr<double> value{this, "value", 0.0, "mm|mN", "Imposed shortening delta_a or tension lambda"};

    ActuatorCommand getInitialCommand() const override {
        return {valueType.get() == "force" ? ActuatorCommand::Kind::Force : ActuatorCommand::Kind::Displacement, value.get()};
    }
};

// The same cable, driven by a controller (which sets force increments or displacement targets
// through the ConstraintSpace interface). Without a command it holds its tension.
class CableActuator : public CableBase {
public:
    Attr<double> initialForce{this, "initialForce", 0.0, "mN", "Tension at the start of the run"};
    ActuatorCommand getInitialCommand() const override { return {ActuatorCommand::Kind::Force, initialForce.get()}; }
};

}  // namespace soro
