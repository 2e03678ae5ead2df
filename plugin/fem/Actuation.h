#pragma once
// The actuation problem of a sample (numerics layer), step 4 of the quasi-static step (design
// notes), Eq. 4-8 of the seed paper: the tensions lambda (m, mN) of m actuators from their
// commands and limits, with the constraint space linearized at the free configuration,
//
//   delta_a(lambda) = delta_a_free + W_aa (lambda - lambda_prev)      (Eq. 5/8; shortening, mm)
//
// An actuator's command is a displacement target (delta_a_i = target, with minForce <= lambda_i
// <= maxForce), an imposed force (lambda_i = force) or a held force (lambda_i = lambda_prev,i),
// forces clamped to [minForce, maxForce]. Targets are first clamped to the displacement limits
// [minDisplacement, maxDisplacement] and to delta_a_prev +- maxDisplacementVariation (delta_a_prev:
// the shortening at the last sample). The tensions are then the box QP (fem/BoxQP.h)
//
//   min 1/2 lambda^T W_aa lambda - lambda^T b,   b_i = target_i - delta_a_free,i + (W_aa lambda_prev)_i,
//   lo_i <= lambda_i <= hi_i   ([minForce, maxForce] for targets; lo_i = hi_i = the force otherwise)
//
// whose KKT conditions are the cable conditions: target met (w_i = delta_a,i - target_i = 0) with
// the tension inside its bounds, or the tension at a bound with the cable slack (w_i >= 0 at
// minForce) or overloaded (w_i <= 0 at maxForce). An actuator is saturated when its command was
// clamped, or when a displacement target ends with its tension at a bound.
#include "fem/BoxQP.h"

#include <Eigen/Core>

#include <vector>

namespace soro::fem {

// What an actuator is asked to do at a sample.
struct ActuatorCommand {
    enum class Kind { Displacement, Force, HoldForce };
    Kind kind = Kind::HoldForce;
    double value = 0;  // mm (Displacement) or mN (Force)
};

// The limits of an actuator (infinite when not given).
struct ActuatorLimits {
    double minForce = 0, maxForce = 0;                // mN
    double minDisplacement = 0, maxDisplacement = 0;  // mm: -maxNegativeDisp, maxPositiveDisp
    double maxDisplacementVariation = 0;              // mm per sample
};

// A displacement target within [minDisplacement, maxDisplacement] and within
// deltaAPrev +- maxDisplacementVariation.
double clampDisplacementTarget(double value, const ActuatorLimits& limits, double deltaAPrev);

// The box QP of a sample: b, lo, hi as above; which commands were clamped.
struct ActuationProblem {
    Eigen::VectorXd b, lo, hi;
    std::vector<bool> clamped;       // the command was clamped to a limit
    std::vector<bool> displacement;  // a displacement target
};
// Throws std::invalid_argument on sizes that do not match.
ActuationProblem setUpActuation(const Eigen::MatrixXd& Waa, const Eigen::VectorXd& deltaAFree, const Eigen::VectorXd& lambdaPrev,
                                const Eigen::VectorXd& deltaAPrev, const std::vector<ActuatorCommand>& commands,
                                const std::vector<ActuatorLimits>& limits);

// Displacement targets need W_aa nonsingular on the actuators they drive (tension free between its
// bounds, lo < hi). The block of W_aa on those is checked by its eigenvalues mu (ascending):
// dependent when mu_0 <= 1e-10 |mu|_max; indefinite (rather than singular) when mu_0 < -1e-10
// |mu|_max. `along`: the driven actuators with a component above 0.1 in the eigenvector of mu_0.
struct TargetDependence {
    bool dependent = false;
    bool indefinite = false;
    double smallest = 0, largest = 0;  // mu_0, |mu|_max (mm/mN)
    std::vector<int> along;            // actuator indices
};
TargetDependence findDependentTargets(const Eigen::MatrixXd& Waa, const ActuationProblem& problem);

struct Actuation {
    Eigen::VectorXd lambda;       // mN
    std::vector<bool> saturated;  // clamped command, or a displacement target with its tension at a bound
    BoxQPResult qp;               // the KKT data (w = delta_a - target on the targets), iterations, convergence
};
// The QP from lambda_prev (warm start). Throws what solveBoxQP throws (std::invalid_argument);
// qp.converged is false when maxIterations was reached.
Actuation solveActuation(const Eigen::MatrixXd& Waa, const ActuationProblem& problem, const Eigen::VectorXd& lambdaPrev,
                         int maxIterations = 1000);

}  // namespace soro::fem
