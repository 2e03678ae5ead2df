#pragma once
// The constraint-space view of a soft body, as the ConstraintSolver computed it at the last sample
// k (Eq. 4-8 of the seed paper), for controllers and outputs. m actuators (cables, in scene
// order), e effector rows (3 per effector point, or one per used direction, in scene order).
//
//   W_aa = H_a A^-1 H_a^T   (m x m, mm/mN)   A = K (StaticSolver) or M/h^2 + D/h + K (EulerImplicitSolver)
//   W_ea = H_e A^-1 H_a^T   (e x m, mm/mN)   both at the free configuration x_free of sample k
//   delta_a = delta_a_free + W_aa (lambda - lambda_prev)   (Eq. 5/8; shortening, mm)
//   delta_e = delta_e_free + W_ea (lambda - lambda_prev)   (Eq. 4/7; positions, mm)
//   lambda: cable tensions (mN, forces, never impulses)
// deltaA and deltaE hold the values measured on the corrected configuration x_{k+1}; the
// predicted ones are deltaAFree + W_aa dlambda (they differ by the nonlinearity over one sample).
//
// A controller (phase Control, after the solver) reads this and calls
// ConstraintSolverTask::setCommand() for the next sample (see docs/control.md when it exists).
#include "constraint/Actuator.h"

#include <Eigen/Core>

#include <limits>

namespace soro {

class PositionEffector;

struct ConstraintSpace {
    long sample = -1;
    double time = 0;
    std::vector<const Actuator*> actuators;
    std::vector<const PositionEffector*> effectors;
    Eigen::MatrixXd Waa, Wea;
    Eigen::VectorXd deltaAFree, deltaEFree;
    Eigen::VectorXd deltaA, deltaE, lambda;
    Eigen::VectorXd cableLength;       // mm, measured
    Eigen::VectorXd effectorGoal;      // the goal values of the effector rows (mm)
    Eigen::VectorXd effectorWeight;    // the weight of each effector row (its PositionEffector's weight)
    std::vector<bool> saturated;       // an actuator held at a force or displacement limit
    int newtonIterations = 0;          // quasi-static: Newton iterations of the coupled problem at this sample
    std::vector<double> newtonCorrections;  // quasi-static: ||a dx||_inf of each Newton iteration at this sample (mm), in order
    int jacobianProducts = 0;          // quasi-static: products with the exact Jacobian (GMRES) at this sample
    int solverIterations = 0;          // of the actuation QP (last solve)
    // Wall time of this sample by phase (ms): free motion (forces and the step's solve; for
    // steppers that cannot reuse factors, the whole implicit step with its own factorization),
    // constraint rows, assembly + factorization of the operator, the multi-column solve of
    // Y = A^-1 H_a^T with W_aa and W_ea, the actuation QP with the correction, and the whole sample.
    struct Timing {
        double freeMotion = 0, rows = 0, factorization = 0, compliance = 0, actuation = 0, total = 0;
    } timing;
    bool refactored = false;           // the operator was factored at this sample
    // checkCompliance: ||W_ea - W_ea,exact||_F / ||W_ea,exact||_F at this sample (NaN if not checked)
    double complianceError = std::numeric_limits<double>::quiet_NaN();
    double solverResidual = 0;         // its KKT residual (mm)
    // Quasi-static bodies (ConstraintSolver stabilityCheck): whether the equilibrium at this sample
    // is stable, -1 not checked, 0 unstable (or neutral), 1 stable; the directions along which it is
    // unstable (fem/Stability.h).
    int stability = -1;
    int unstableDirections = 0;
};

}  // namespace soro
