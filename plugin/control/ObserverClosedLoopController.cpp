#include "control/ObserverClosedLoopController.h"

namespace soro {

// Closed loop: y_k is what the plant's sensor measured.
const Eigen::VectorXd& ObserverClosedLoopController::selectOutput(const ControlContext& context) const { return context.measured.rows; }

}  // namespace soro
