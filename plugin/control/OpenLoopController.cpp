#include "control/OpenLoopController.h"

namespace soro {

// Open loop: y_k is the model's own effector position, whatever the plant measured.
const Eigen::VectorXd& OpenLoopController::selectOutput(const ControlContext& context) const { return context.deltaE(); }

}  // namespace soro
