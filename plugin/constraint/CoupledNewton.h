#pragma once
// The quasi-static sample of a ConstraintSolver: Newton iterations on the coupled problem
//   f_ext + f(x) + H_a(x)^T lambda = 0   with the actuator conditions (fem/Actuation.h)
// from x_k. Each iteration is the step of design.md on the linearization at x: the correction z
// of the force residual and Y = K^-1 H_a^T with the cables' geometric stiffness in K (by Woodbury,
// fem/Compliance.h), the tensions from the box QP on delta_a_free + W_aa (lambda_new - lambda),
// then (dx, dlambda) = (z + Y (lambda_new - lambda), lambda_new - lambda), taken in full. Converged
// when ||a dx||_inf <= tolerance (a >= 1/2, the step taken); W and delta_free are those of the last
// iteration.
//
// A correction larger than the previous one (the corotational tangent, which leaves out the
// derivative of the rotations, overshooting at large rotations: corrections alternating instead of
// shrinking) is shortened by a line search on the residual norm of the coupled problem (the force
// field may have no potential): the merit is
//   phi(x, lambda) = sqrt(||r||^2 + ||c||^2 / w^2),   r = f_ext + f(x) + H_a^T lambda (free DOFs, mN),
// c the actuator conditions (mm: delta_a - target for a displacement target whose tension is
// inside its bounds; the wrong-signed part of it at a bound; 0 for a force), w = max_i W_aa,ii
// (mm/mN, so c / w is a tension); the step (x, lambda) += a (dx, dlambda) takes the first a = 1,
// 1/2, ..., 1/512 with phi(a) <= (1 - 1e-4 a) phi(0) (Armijo), a = 1/2 when none does (round-off,
// or no descent along an approximate tangent). The residual of the accepted point is the next
// iteration's. Corrections that shrink are taken in full without a merit evaluation (a line search
// there cost extra residuals and stalled at the round-off floor of phi near convergence).
//
// Exact Jacobian: the step above is Newton on an approximate Jacobian (the body's factored tangent
// is the corotated energy's Hessian, or SOFA's R K0 R^T where that is indefinite, e.g. a trunk
// compressed by its held cables: the corrections then shrink linearly, by 0.78 per iteration on
// the SoftRobots Trunk). For a force without a potential (SOFA's "large"; the energy-consistent
// models keep the step above and its merit line search: on the paper's observer the exact path
// reached an inverted element, not yet understood), once a correction shrank by less than 10x, the later ones
// solve the coupled linearization with the exact Jacobian for the active set of that iteration's
// QP, by GMRES (fem/Gmres.h) preconditioned by the step above and started from it:
//   unknowns (dx, dlambda); rows  -(df/dx) dx + J^T G J dx - H_a^T dlambda = r    (force, mN)
//                                  H_F dx / w = -(delta_F(x) - target_F) / w     (targets met, mN)
//                                  dlambda_B = lambda_B* - lambda_B                (at a bound / force)
// with df/dx the force fields' exact derivative (QuasiStaticStepper::calcResidualDerivative), F
// the displacement targets whose QP tension is inside its bounds, B the other actuators (lambda_B*
// their QP tension), to a relative residual of 1e-3 (an inexact Newton step). Its step length is
// then Deuflhard's natural monotonicity test instead of the merit below: the first a = 1, 1/2,
// ..., 1/512 whose simplified correction (the approximate step for the trial's right-hand side,
// same active set) has ||dx_s||_2 <= (1 - a/4) ||dx_approx||_2 (a = 1/2 when none: the residual
// norm, dominated by the forces of sliver elements, let only 1/16 steps through on the Trunk).
//
// Continuation (fem/Continuation.h, fem::AdaptiveContinuation): when Newton does not converge on
// the sample's commands and loads, the commands are interpolated from the actuators' state at x_k
// (displacement targets, within their limits, from delta_a,k; forces from lambda_k) and the
// external load from the one that holds x_k (f_ext - r_0, r_0 the residual at (x_k, lambda_k):
// the first sample starts from rest under the whole gravity load) and walked to the final ones in
// pieces: a piece that fails is retried at half its size from the last converged
// piece, the piece after a converged one is twice as large, up to continuationPieces pieces tried
// (converged or not). The equilibrium is the same (it depends on the final commands only); the
// path to it is shorter per piece, where the approximate tangent still converges.
#include "constraint/ConstraintStep.h"

namespace soro {

class CoupledNewton {
public:
    CoupledNewton(ConstraintStep& step, QuasiStaticStepper& stepper) : step_(step), stepper_(stepper) {}
    // Solves the sample from (x, lambda) = (x_k, lambda_k) with the step's commands; delta_a_prev
    // = delta_a,k. Throws StepFailure when the continuation runs out of pieces, std::runtime_error
    // as ConstraintStep::solveTensions.
    void solveWithContinuation(Eigen::VectorXd& x, Eigen::VectorXd& lambda, const Eigen::VectorXd& deltaAPrev, const SampleInfo& sample);

private:
    // One Newton solve on the step's current commands; the corrections (mm) in history.
    void solveCoupled(Eigen::VectorXd& x, Eigen::VectorXd& lambda, const Eigen::VectorXd& deltaAPrev, std::vector<double>& history);
    // The force residual r at (x, lambda) and the merit phi with the conditions' scale w.
    void calcResidual(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, Eigen::VectorXd& r) const;
    double calcMerit(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, const Eigen::VectorXd& r, const Eigen::VectorXd& deltaAPrev,
                     double w) const;

    ConstraintStep& step_;
    QuasiStaticStepper& stepper_;
    Eigen::VectorXd loadOffset_;  // -(1 - t) r_0 during a piece t < 1 (empty: none)
};

}  // namespace soro
