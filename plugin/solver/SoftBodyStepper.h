#pragma once
// How a soft-body solver advances its body by one sample, split for the constraint solver
// (design.md, "The step"): free motion under given loads, then a factor of the system operator
// at the free configuration for compliance solves, then a correction dx (Eq. 9). A solver is of
// one regime, and its stepper implements that regime's interface:
//   quasi-static (StaticSolver):   QuasiStaticStepper, operator K(x);              correction x += dx
//   dynamic (EulerImplicitSolver): DynamicStepper, operator A = M/h^2 + D/h + K;   correction x += dx, v += dx/h
// The constraint solver picks the regime once, when its run starts (asQuasiStatic / asDynamic).
// A stepper is a per-run workspace (sparse pattern, CHOLMOD analysis and factor).
#include "fem/CholmodSolver.h"
#include "fem/ImplicitEuler.h"
#include "fem/Stability.h"

#include <Eigen/Core>

#include <functional>
#include <memory>
#include <vector>

namespace soro {

class QuasiStaticStepper;
class DynamicStepper;

// What both regimes do.
class SoftBodyStepper {
public:
    virtual ~SoftBodyStepper() = default;
    // Advances (x, v) over one sample under `load` (f_ext plus constraint forces, 3n, mN).
    // Throws std::runtime_error naming the solver when it fails (the state is then unchanged).
    virtual void freeMotion(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& load) = 0;
    // The factor of the operator at the configuration freeMotion reached (refactoring if needed).
    virtual fem::CholmodSolver& updOperatorFactor(const Eigen::VectorXd& x) = 0;
    // The factor of the last updOperatorFactor (or DynamicStepper::refactorAt), without
    // refactoring (quasi-static modified Newton: ConstraintSolver newtonRefactorEvery > 1).
    // Only after one of those in this run.
    virtual fem::CholmodSolver& updLastFactor() = 0;
    // Applies a correction dx found in constraint space.
    virtual void correct(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& dx) const = 0;
    // This stepper in its regime: exactly one of the two is not null.
    virtual QuasiStaticStepper* asQuasiStatic() = 0;
    virtual DynamicStepper* asDynamic() = 0;
};

// Quasi-static: equilibrium at every sample; the constraint solver runs Newton on the coupled
// problem with the equilibrium residual.
class QuasiStaticStepper : public SoftBodyStepper {
public:
    using SoftBodyStepper::updOperatorFactor;  // the one-argument form, beside the one below
    // The equilibrium residual r = load + f_int(x) (fixed DOFs zeroed, 3n, mN).
    virtual void calcResidual(const Eigen::VectorXd& x, const Eigen::VectorXd& load, Eigen::VectorXd& r) const = 0;
    // Its exact derivative along v at constant load, dr = (df_int/dx)(x) v (fixed DOFs zeroed;
    // fem::SoftBodyModel::calcForceDerivative), for Newton on the exact Jacobian.
    virtual void calcResidualDerivative(const Eigen::VectorXd& x, const Eigen::VectorXd& v, Eigen::VectorXd& dr) const = 0;
    // Zeroes the fixed DOFs of v (3n).
    virtual void zeroFixed(Eigen::VectorXd& v) const = 0;
    // updOperatorFactor with further terms added to the operator before its factorization
    // (fem::StaticNewton::factorAt): false when the operator with them was not positive definite
    // and the factor is without them.
    virtual fem::CholmodSolver& updOperatorFactor(const Eigen::VectorXd& x, const std::function<void(fem::SparseAssembler&)>& addExtra,
                                                  bool& included) = 0;
    // Whether f_int is the gradient of an energy (fem::SoftBodyModel::hasPotential), so that a
    // line search may use the energy; otherwise the residual norm.
    virtual bool hasPotential() const = 0;
    // Whether the equilibrium x is stable with the constraint rows `held` (m x 3n: cables whose
    // length is held) and the low-rank term U diag(d) U^T (the cables' geometric stiffness) added
    // to the body's tangent (fem/Stability.h; the tangent of the Newton iterations,
    // fem::SoftBodyModel::assembleNewtonStiffness), with addExtra's terms added to it (the
    // cavities' sparse stiffness; empty: none).
    virtual fem::StabilityReport calcStability(const Eigen::VectorXd& x, const Eigen::MatrixXd& held, const Eigen::MatrixXd& U,
                                               const Eigen::VectorXd& d, const std::function<void(fem::SparseAssembler&)>& addExtra) = 0;
    // The stiffness of one of the body's force fields (one of SoftBodyModel::forceFields) times
    // `scale` from the next residual or factorization on (E -> scale E; fem/ScaledForceField.h).
    // Throws std::invalid_argument for a field of another body.
    virtual void setStiffnessScale(const fem::ForceField& field, double scale) = 0;
    // f = that field's force at x at scale 1 (fixed DOFs zeroed, 3n, mN): d r / d scale.
    virtual void calcUnitScaleForce(const fem::ForceField& field, const Eigen::VectorXd& x, Eigen::VectorXd& f) const = 0;
    QuasiStaticStepper* asQuasiStatic() override { return this; }
    DynamicStepper* asDynamic() override { return nullptr; }
};

// Dynamic: one or more implicit steps per sample.
class DynamicStepper : public SoftBodyStepper {
public:
    // Sub-stepped steppers (EulerImplicitSolver substeps > 1): the sample as getSubsteps() steps,
    // each advanced by freeMotionSubstep, so that the constraint solver can solve the actuation and
    // correct after every one (the tensions then act on every substep, not only the last).
    virtual int getSubsteps() const = 0;
    virtual void freeMotionSubstep(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& load) = 0;
    // Point masses moving with points of the body (fem::PointMass: a hanging ball's inertia along
    // its string), from the next step on.
    virtual void setPointMasses(const std::vector<fem::PointMass>& masses) = 0;
    // A load that follows the body within the steps (fem::FollowerLoad: a cavity's pressure), from
    // the next step or factorization on (replacing an earlier one; empty: none).
    virtual void setFollowerLoad(fem::FollowerLoad load) = 0;
    // Factor reuse (ConstraintSolver refactorEvery > 1), when the sample is one linearized
    // implicit step (canReuseFactor): refactorAt(x) factors the operator at x; stepWithHeldFactor
    // takes that step with the factor held (of the last refactorAt, possibly samples ago), after
    // which updOperatorFactor returns that same factor.
    virtual bool canReuseFactor() const = 0;
    virtual void refactorAt(const Eigen::VectorXd& x) = 0;
    virtual void stepWithHeldFactor(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& load) = 0;
    QuasiStaticStepper* asQuasiStatic() override { return nullptr; }
    DynamicStepper* asDynamic() override { return this; }
};

}  // namespace soro

namespace soro {

// Marker of a component that drives its node's soft-body solver (the ConstraintSolver): the
// solver then does not step the body on its own.
class SoftBodyDriver {
public:
    virtual ~SoftBodyDriver() = default;
};

}  // namespace soro
