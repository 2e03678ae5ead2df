#pragma once
// The observer-based control laws of the seed paper (Sec. III), shared by
// ObserverClosedLoopController (y from the measurement) and OpenLoopController (y from the model).
// With e = y_k - y_d (effector rows, mm) and the observer's W_ea (e x m), W_aa (m x m) at sample k:
//   force mode (Eq. 18):        dlambda = -mu W_ea^+ e,   lambda_{k+1} = lambda_k + dlambda  (Force commands, mN)
//   displacement mode (Eq. 23): ddelta_a = -mu J^+ e,     J = W_ea W_aa^+ (Eq. 12),
//                               delta_a,{k+1} = delta_a,k + ddelta_a   (Displacement targets, mm)
// ^+ is the minimum-norm SVD pseudo-inverse (calcPseudoInverse, singular values <= rankTolerance x
// the largest dropped). On the model of Eq. 7 the error obeys e_{k+1} = (1 - mu) e_k when W_ea
// (or J) has full row rank, so V = e^T e decreases by mu (2 - mu) V (Eq. 22): stable for 0 < mu < 2.
// lambda_k and delta_a,k are the solver's current values (not a sum kept by the law), so clamped
// targets never wind up.
//
// Limits in force mode (tensionDistribution="bounded", the default): the paper assumes no
// saturation. With one-sided cables, W_ea^+ e often asks a slack cable to push (lambda < 0); the
// clamp then changes W_ea dlambda and the error no longer contracts as Eq. 22 says. With m > 3
// cables W_ea has a null space (a pretension of all cables that does not move the effector), so
// the law instead solves the small bounded least-squares problem
//   min |W_ea dlambda + mu e|^2 + eps |dlambda|^2   s.t.  minForce <= lambda_k + dlambda <= maxForce
// (fem::solveBoxQP on W_ea^T W_ea + eps I, eps = 1e-9 trace / m), whenever the minimum-norm
// increment leaves the limits; it equals Eq. 18 where Eq. 18 stays inside them. A sample where
// even that cannot give W_ea dlambda = -mu e (residual above 1e-6 |mu e|) is reported saturated.
//
// Effector weights (PositionEffector weight w, per row): the law sees the rows of W_ea (and of J)
// and of e scaled by sqrt(w), S = diag(sqrt(w)): dlambda = -mu (S W_ea)^+ S e, the weighted
// least-squares increment min |S (W_ea dlambda + mu e)|^2 (of least norm); ddelta_a = -mu (S J)^+ S e.
// Weights matter only when the rows cannot all be met (rank(W_ea) < e, e.g. fewer cables than
// effector rows): a heavier effector is then followed more closely. All weights 1: Eq. 18 / 23.
#include "control/Controller.h"

namespace soro {

class ObserverController : public Controller {
public:
    Attr<double> mu{this, "mu", 0.5, "", "Gain mu of Eq. 18 / 23; the ideal loop is stable for 0 < mu < 2", Check().positive()};
    Attr<std::string> mode{this, "mode", "force", "",
                           "force: tension increments dlambda = -mu W_ea^+ e (Eq. 18); displacement: shortening increments "
                           "ddelta_a = -mu J^+ e (Eq. 23)",
                           Check().oneOf({"force", "displacement"})};
    Attr<double> rankTolerance{this, "rankTolerance", 1e-9, "",
                               "Pseudo-inverses drop singular values at or below rankTolerance x the largest one", Check().range(0, 1)};
    Attr<std::string> tensionDistribution{
        this, "tensionDistribution", "bounded", "",
        "Force mode: bounded: where lambda_k - mu W_ea^+ e leaves [minForce, maxForce], the increment closest to W_ea dlambda = "
        "-mu e (then of least norm) within the limits, using the actuators' redundancy; minimumNorm: W_ea^+ always, then clamped",
        Check().oneOf({"bounded", "minimumNorm"})};

    std::unique_ptr<ControlLaw> makeLaw() const override;
    // y_k as this controller takes it: the measurement (closed loop) or the model (open loop).
    virtual const Eigen::VectorXd& selectOutput(const ControlContext& context) const = 0;
    // beta of the filtered model mismatch (ObserverClosedLoopController.h); 1: the output as it is.
    virtual double getMismatchGain() const { return 1.0; }
};

// The law of one run. It starts from the solver's lambda_k, delta_a,k (no sum of its own); its only
// state is the filtered model mismatch d of a mismatchGain below 1.
class ObserverLaw final : public ControlLaw {
public:
    explicit ObserverLaw(const ObserverController& controller);
    void calcCommands(const ControlContext& context, std::vector<ActuatorCommand>& commands) override;
    bool wereCommandsLimited() const override { return limited_; }

private:
    const ObserverController& controller_;
    bool forceMode_ = true;  // mode, parsed once
    bool bounded_ = true;    // tensionDistribution, parsed once
    bool limited_ = false;
    Eigen::VectorXd mismatch_;  // d (mismatchGain < 1), empty before the first control sample
    // The bounded increment (ObserverController.h) for the wanted step W dlambda = step (W: W_ea
    // with its rows weighted), or minimumNorm when that stays inside the force limits.
    Eigen::VectorXd distributeWithinLimits(const ControlContext& context, const Eigen::MatrixXd& W, const Eigen::VectorXd& step,
                                           const Eigen::VectorXd& minimumNorm);
};

}  // namespace soro
