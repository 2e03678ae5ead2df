#pragma once
// The quasi-static sample of a ConstraintSolver: Newton iterations on the coupled problem
//   f_ext + f(x) + H_a(x)^T lambda = 0   with the actuator conditions (fem/Actuation.h)
// from x_k. Each iteration is the step of design.md on the linearization at x: the correction z
// of the force residual and Y = K^-1 H_a^T with the cables' geometric stiffness in K (by Woodbury,
// fem/Compliance.h), the tensions from the box QP on delta_a_free + W_aa (lambda_new - lambda),
// then dx = z + Y (lambda_new - lambda). Converged when ||dx||_inf <= tolerance; W and delta_free
// are those of the last iteration. A correction larger than the previous one is halved, with the
// tension change (the approximate corotational tangent overshooting).
// Continuation: when Newton does not converge on the sample's commands, the sample is solved
// again from x_k in 2, 4, ... 2^newtonSubdivisions pieces, the commands interpolated from the
// actuators' state at x_k (displacement targets, within their limits, from delta_a,k; forces from
// lambda_k), each piece a Newton solve from the previous one's equilibrium. The equilibrium is the
// same (it depends on the final commands only); the path to it is shorter per piece, where the
// approximate tangent still converges.
#include "constraint/ConstraintStep.h"

namespace soro {

class CoupledNewton {
public:
    CoupledNewton(ConstraintStep& step, QuasiStaticStepper& stepper) : step_(step), stepper_(stepper) {}
    // Solves the sample from (x, lambda) = (x_k, lambda_k) with the step's commands; delta_a_prev
    // = delta_a,k. Throws StepFailure when no subdivision converges, std::runtime_error as
    // ConstraintStep::solveTensions.
    void solveWithContinuation(Eigen::VectorXd& x, Eigen::VectorXd& lambda, const Eigen::VectorXd& deltaAPrev, const SampleInfo& sample);

private:
    // One Newton solve on the step's current commands.
    void solveCoupled(Eigen::VectorXd& x, Eigen::VectorXd& lambda, const Eigen::VectorXd& deltaAPrev, const SampleInfo& sample);

    ConstraintStep& step_;
    QuasiStaticStepper& stepper_;
};

}  // namespace soro
