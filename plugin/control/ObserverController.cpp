#include "control/ObserverController.h"

#include "constraint/JacobianAnalysis.h"

namespace soro {

std::unique_ptr<ControlLaw> ObserverController::makeLaw() const { return std::make_unique<ObserverLaw>(*this); }

void ObserverLaw::calcCommands(const ControlContext& context, std::vector<ActuatorCommand>& commands) {
    const double mu = controller_.mu.get(), tolerance = controller_.rankTolerance.get();
    // The error e = y_k - y_d, y_k from the measurement or from the model.
    const Eigen::VectorXd error = controller_.selectOutput(context) - context.goal;
    const int m = context.actuatorCount();
    if (controller_.mode.get() == "force") {
        // Eq. 18: dlambda = -mu W_ea^+ e; lambda_{k+1} = lambda_k + dlambda.
        const Eigen::VectorXd dLambda = -mu * calcPseudoInverse(context.Wea(), tolerance) * error;
        for (int i = 0; i < m; ++i) commands[i] = {ActuatorCommand::Kind::Force, context.lambda()[i] + dLambda[i]};
    } else {
        // Eq. 23: ddelta_a = -mu J^+ e with J = W_ea W_aa^+ (Eq. 12); delta_a,{k+1} = delta_a,k + ddelta_a.
        const Eigen::MatrixXd J = analyzeJacobian(context.Wea(), context.Waa(), tolerance).J;
        const Eigen::VectorXd dDelta = -mu * calcPseudoInverse(J, tolerance) * error;
        for (int i = 0; i < m; ++i) commands[i] = {ActuatorCommand::Kind::Displacement, context.deltaA()[i] + dDelta[i]};
    }
}

}  // namespace soro
