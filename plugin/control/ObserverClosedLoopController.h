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
    Attr<double> mismatchGain{this, "mismatchGain", 1.0, "",
                              "beta: the law sees y = delta_e + d, d the model's mismatch with the measurement filtered, "
                              "d += beta (y_meas - delta_e - d): the model goes to the goal at the rate mu, its mismatch is "
                              "corrected at the rate beta (internal model control; for an adaptive observer, whose model fits). "
                              "1: y = y_meas, Eq. 18 / 23 as they are",
                              Check().range(0, 1).positive()};
    double getMismatchGain() const override { return mismatchGain.get(); }
    const Eigen::VectorXd& selectOutput(const ControlContext& context) const override;
};

}  // namespace soro
