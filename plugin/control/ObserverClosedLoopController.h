#pragma once
// Observer-based closed-loop control (Sec. III.A-B of the seed paper, Fig. 1): the FEM model (the
// ConstraintSolver) is the observer that supplies W_ea, W_aa; the output y_k is the measurement of
// the robot (ControlContext::measured, from the run's MeasurementSource). Law: ObserverController.h.
//
//   <ObserverClosedLoopController name="controller" mu="0.5" mode="force" goal="@goal"/>
#include "control/ObserverController.h"

namespace soro {

class ObserverClosedLoopController : public ObserverController {
public:
    const Eigen::VectorXd& selectOutput(const ControlContext& context) const override;
};

}  // namespace soro
