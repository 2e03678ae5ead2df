#include "control/ObserverController.h"

#include "constraint/JacobianAnalysis.h"
#include "fem/BoxQP.h"

#include <stdexcept>

namespace soro {

std::unique_ptr<ControlLaw> ObserverController::makeLaw() const { return std::make_unique<ObserverLaw>(*this); }

ObserverLaw::ObserverLaw(const ObserverController& controller)
    : controller_(controller), forceMode_(controller.mode.get() == "force"), bounded_(controller.tensionDistribution.get() == "bounded") {}

Eigen::VectorXd ObserverLaw::distributeWithinLimits(const ControlContext& context, const Eigen::MatrixXd& W, const Eigen::VectorXd& step,
                                                    const Eigen::VectorXd& minimumNorm) {
    limited_ = false;
    const int m = context.actuatorCount();
    Eigen::VectorXd lo(m), hi(m);
    bool inside = true;
    for (int i = 0; i < m; ++i) {
        lo[i] = context.limits[i].minForce - context.lambda()[i];
        hi[i] = context.limits[i].maxForce - context.lambda()[i];
        inside = inside && minimumNorm[i] >= lo[i] && minimumNorm[i] <= hi[i];
    }
    if (inside) return minimumNorm;  // Eq. 18 as it is
    // min |W dlambda - step|^2 + eps |dlambda|^2 within the limits (ObserverController.h).
    Eigen::MatrixXd H = W.transpose() * W;
    const double eps = 1e-9 * H.trace() / m;
    H.diagonal().array() += eps;
    const Eigen::VectorXd g = W.transpose() * step;
    const fem::BoxQPResult result = fem::solveBoxQP(H, g, lo, hi);
    if (!result.converged)
        throw std::runtime_error(controller_.describe() + ": the bounded tension distribution did not converge at sample " +
                                 std::to_string(context.sample));
    limited_ = (W * result.lambda - step).norm() > 1e-6 * step.norm();
    return result.lambda;
}

void ObserverLaw::calcCommands(const ControlContext& context, std::vector<ActuatorCommand>& commands) {
    limited_ = false;
    const double mu = controller_.mu.get(), tolerance = controller_.rankTolerance.get();
    // The error e = y_k - y_d, y_k from the measurement or from the model.
    Eigen::VectorXd output = controller_.selectOutput(context);
    if (const double beta = controller_.getMismatchGain(); beta < 1) {
        // y_k = delta_e,k + d_k, d_k the model's mismatch filtered (ObserverClosedLoopController.h).
        const Eigen::VectorXd mismatch = output - context.deltaE();
        if (mismatch_.size() != mismatch.size()) mismatch_ = mismatch;
        else mismatch_ += beta * (mismatch - mismatch_);
        output = context.deltaE() + mismatch_;
    }
    Eigen::VectorXd error = output - context.goal;
    const int m = context.actuatorCount();
    // The effector weights: rows scaled by S = diag(sqrt(w)) (none when all are 1).
    const Eigen::VectorXd& weights = context.observer.effectorWeight;
    const bool weighted = weights.size() == error.size() && (weights.array() != 1.0).any();
    const Eigen::VectorXd S = weighted ? Eigen::VectorXd(weights.cwiseSqrt()) : Eigen::VectorXd();
    if (weighted) error = S.asDiagonal() * error;
    if (forceMode_) {
        // Eq. 18: dlambda = -mu W_ea^+ e; lambda_{k+1} = lambda_k + dlambda.
        const Eigen::MatrixXd Wea = weighted ? Eigen::MatrixXd(S.asDiagonal() * context.Wea()) : context.Wea();
        Eigen::VectorXd dLambda = -mu * calcPseudoInverse(Wea, tolerance) * error;
        if (bounded_) dLambda = distributeWithinLimits(context, Wea, -mu * error, dLambda);
        for (int i = 0; i < m; ++i) commands[i] = {ActuatorCommand::Kind::Force, context.lambda()[i] + dLambda[i]};
    } else {
        // Eq. 23: ddelta_a = -mu J^+ e with J = W_ea W_aa^+ (Eq. 12); delta_a,{k+1} = delta_a,k + ddelta_a.
        Eigen::MatrixXd J = analyzeJacobian(context.Wea(), context.Waa(), tolerance).J;
        if (weighted) J = S.asDiagonal() * J;
        const Eigen::VectorXd dDelta = -mu * calcPseudoInverse(J, tolerance) * error;
        for (int i = 0; i < m; ++i) commands[i] = {ActuatorCommand::Kind::Displacement, context.deltaA()[i] + dDelta[i]};
    }
}

}  // namespace soro
