#pragma once
// Open-loop control (footnote 4 of the seed paper): the law of ObserverController.h with y_k
// taken from the observer model (its delta_e) instead of the measurement. On the ideal plant
// (plant = observer) it is identical to the closed loop; against a real or simulated robot the
// model's errors are never corrected.
//
//   <OpenLoopController name="controller" mu="0.5" mode="force" goal="@goal"/>
#include "control/ObserverController.h"

namespace soro {

class OpenLoopController : public ObserverController {
public:
    const Eigen::VectorXd& selectOutput(const ControlContext& context) const override;
};

}  // namespace soro
