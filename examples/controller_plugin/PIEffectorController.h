#pragma once
// An example controller plugin: a PI controller on the effector error through the Jacobian
// J = W_ea W_aa^+ (Eq. 12 of the seed paper), in displacement mode. At sample k, with the error
// e_k = y_d - y_k (effector rows, mm; y_k the measurement, y_d the goal) and T the sampling period:
//   I_k = I_{k-1} + T e_k                        (mm.s; I_{-1} = 0; frozen when saturated, below)
//   delta_a target = delta_a,k + J^+ (kp e_k + ki I_k)   (mm, Displacement commands)
// kp is per sample (kp = mu and ki = 0 give the observer law of Eq. 23), ki in 1/s. ^+ is the
// minimum-norm pseudo-inverse (soro::calcPseudoInverse). On the model of Eq. 7 with full-row-rank
// J: e_{k+1} = (1 - kp) e_k - ki I_k, stable for small ki T (e.g. kp = 0.5, ki T = 0.02).
//
// Anti-wind-up (conditional integration): I_k takes the new term T e_k only when the sample is not
// saturated by ControllerTask's rule, i.e. when no target computed with it would be clamped to the
// actuator limits ([-maxNegativeDisp, maxPositiveDisp], delta_a,k +- maxDispVariation) and the
// solver held no actuator at a limit at sample k (a displacement it could not reach within
// [minForce, maxForce]). On a saturated sample I_k = I_{k-1}: the integral stays frozen, so it
// cannot grow while the actuators cannot follow it.
//
// It uses only the public interface of plugin/control/Controller.h (Controller, ControlLaw,
// ControlContext); docs/control.md describes it, the test is tests/examples/test_controller_plugin.cpp.
#include "control/Controller.h"

namespace example {

class PIEffectorController : public soro::Controller {
public:
    soro::Attr<double> kp{this, "kp", 0.5, "", "Proportional gain, per sample (kp = mu, ki = 0: the law of Eq. 23)",
                          soro::Check().positive()};
    soro::Attr<double> ki{this, "ki", 0.0, "1/s", "Integral gain on I = sum of T e (frozen on saturated samples)",
                          soro::Check().nonNegative()};
    soro::Attr<double> rankTolerance{this, "rankTolerance", 1e-9, "",
                                     "Pseudo-inverses drop singular values at or below rankTolerance x the largest one",
                                     soro::Check().range(0, 1)};

    std::unique_ptr<soro::ControlLaw> makeLaw() const override;
};

// The per-run part: the integral I of the error lives here, not in the component.
class PIEffectorLaw final : public soro::ControlLaw {
public:
    explicit PIEffectorLaw(const PIEffectorController& controller) : controller_(controller) {}
    void calcCommands(const soro::ControlContext& context, std::vector<soro::ActuatorCommand>& commands) override;
    const Eigen::VectorXd& getIntegral() const { return integral_; }  // I_k, mm.s

private:
    const PIEffectorController& controller_;
    Eigen::VectorXd integral_;
};

}  // namespace example
