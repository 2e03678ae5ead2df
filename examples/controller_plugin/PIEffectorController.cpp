#include "PIEffectorController.h"

#include "constraint/JacobianAnalysis.h"
#include "core/Plugin.h"
#include "core/Registry.h"

#include <algorithm>

namespace example {

std::unique_ptr<soro::ControlLaw> PIEffectorController::makeLaw() const { return std::make_unique<PIEffectorLaw>(*this); }

void PIEffectorLaw::calcCommands(const soro::ControlContext& context, std::vector<soro::ActuatorCommand>& commands) {
    const double kp = controller_.kp.get(), ki = controller_.ki.get(), tolerance = controller_.rankTolerance.get();
    const int m = context.actuatorCount();

    // The error e_k = y_d - y_k (mm) and the candidate integral I_{k-1} + T e_k (mm.s).
    const Eigen::VectorXd error = context.goal - context.measured.rows;
    if (integral_.size() != error.size()) integral_ = Eigen::VectorXd::Zero(error.size());
    const Eigen::VectorXd candidate = integral_ + context.dt * error;

    // The step through J^+, J = W_ea W_aa^+ (Eq. 12): delta_a targets.
    const Eigen::MatrixXd Jplus = soro::calcPseudoInverse(soro::analyzeJacobian(context.Wea(), context.Waa(), tolerance).J, tolerance);
    const Eigen::VectorXd target = context.deltaA() + Jplus * (kp * error + ki * candidate);

    // Saturated by ControllerTask's rule: a target outside the limits, or an actuator held at one.
    bool saturated = false;
    for (int i = 0; i < m; ++i) {
        const soro::ActuatorLimits& l = context.limits[i];
        const double dA = context.deltaA()[i];
        const double low = std::max(l.minDisplacement, dA - l.maxDisplacementVariation);
        const double high = std::min(l.maxDisplacement, dA + l.maxDisplacementVariation);
        const bool held = i < static_cast<int>(context.observer.saturated.size()) && context.observer.saturated[i];
        saturated = saturated || held || target[i] < low || target[i] > high;
        commands[i] = {soro::ActuatorCommand::Kind::Displacement, target[i]};  // clamped by the task
    }

    // Anti-wind-up: the integral takes T e_k only on unsaturated samples.
    if (!saturated) integral_ = candidate;
}

void registerPIComponents(soro::Registry& registry) {
    registry.add<PIEffectorController>("PIEffectorController",
                                       "Example plugin controller: PI on the effector error through J^+, delta_a += J^+ (kp e + ki sum T e)");
}

}  // namespace example

SORO_PLUGIN(example::registerPIComponents)
