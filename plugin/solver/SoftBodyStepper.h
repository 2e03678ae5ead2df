#pragma once
// How a soft-body solver advances its body by one sample, split for the constraint solver
// (design.md, "The step"): free motion under given loads, then a factor of the system operator
// at the free configuration for compliance solves, then a correction dx (Eq. 9).
//   static  (StaticSolver):        operator K(x_free);           correction x += dx
//   dynamic (EulerImplicitSolver): operator A = M/h^2 + D/h + K;  correction x += dx, v += dx/h
// A stepper is a per-run workspace (sparse pattern, CHOLMOD analysis and factor).
#include "fem/CholmodSolver.h"
#include "fem/ImplicitEuler.h"

#include <Eigen/Core>

#include <stdexcept>
#include <vector>

namespace soro {

class SoftBodyStepper {
public:
    virtual ~SoftBodyStepper() = default;
    // Advances (x, v) over one sample under `load` (f_ext plus constraint forces, 3n, mN).
    // Throws std::runtime_error naming the solver when it fails (the state is then unchanged).
    virtual void freeMotion(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& load) = 0;
    // Sub-stepped steppers (EulerImplicitSolver substeps > 1): the sample as getSubsteps() steps,
    // each advanced by freeMotionSubstep, so that the constraint solver can solve the actuation and
    // correct after every one (the tensions then act on every substep, not only the last).
    virtual int getSubsteps() const { return 1; }
    virtual void freeMotionSubstep(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& load) { freeMotion(x, v, load); }
    // The factor of the operator at the configuration freeMotion reached (refactoring if needed).
    virtual fem::CholmodSolver& updOperatorFactor(const Eigen::VectorXd& x) = 0;
    // The factor of the last updOperatorFactor, without refactoring (quasi-static modified Newton:
    // ConstraintSolver newtonRefactorEvery > 1). Only after an updOperatorFactor in this run.
    virtual fem::CholmodSolver& updLastFactor() { throw std::logic_error("this soft-body stepper holds no factor"); }
    // Point masses moving with points of the body (fem::PointMass: a hanging ball's inertia along
    // its string), from the next step on. Only dynamic steppers have inertia to add them to.
    virtual void setPointMasses(const std::vector<fem::PointMass>& /*masses*/) {
        throw std::logic_error("a point mass needs a dynamic soft-body solver (EulerImplicitSolver)");
    }
    // Applies a correction dx found in constraint space.
    virtual void correct(Eigen::VectorXd& x, Eigen::VectorXd& v, const Eigen::VectorXd& dx) const = 0;
    // Factor reuse (ConstraintSolver refactorEvery > 1), for steppers whose sample is one
    // linearized implicit step: refactorAt(x) factors the operator at x; stepWithHeldFactor takes
    // that step with the factor held (of the last refactorAt, possibly samples ago), after which
    // updOperatorFactor returns that same factor. Others return false and do not implement them.
    virtual bool canReuseFactor() const { return false; }
    virtual void refactorAt(const Eigen::VectorXd& /*x*/) { throw std::logic_error("this soft-body stepper cannot reuse factors"); }
    virtual void stepWithHeldFactor(Eigen::VectorXd& /*x*/, Eigen::VectorXd& /*v*/, const Eigen::VectorXd& /*load*/) {
        throw std::logic_error("this soft-body stepper cannot reuse factors");
    }
    // Quasi-static steppers: the equilibrium residual r = load + f_int(x) (fixed DOFs zeroed), for
    // the constraint solver's Newton iterations on the coupled problem. Dynamic ones return false.
    virtual bool calcResidual(const Eigen::VectorXd& /*x*/, const Eigen::VectorXd& /*load*/, Eigen::VectorXd& /*r*/) const {
        return false;
    }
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
