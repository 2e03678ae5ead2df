#pragma once
// The constraint pipeline of its node's soft body (SOFA's constraint solver + constraint
// correction, in soro one component), at every sample k >= 1, in the order of design.md:
//   1. free motion under f_ext + H_a(x_k)^T lambda_k (the current tensions held), by the node's
//      StaticSolver or EulerImplicitSolver -> x_free (quasi-static: one Newton correction z);
//   2. rows H_a (cables: H = -dL/dx) and H_e (effectors), mapped to the body's DOFs;
//   3. Y = A^-1 H_a^T (one multi-column solve with the operator factored at x_free),
//      W_aa = H_a Y, W_ea = H_e Y, delta_free at x_free;
//   4. lambda from each actuator's command (displacement target, force, or held force) and its
//      bounds: an exact box-constrained QP (fem/BoxQP.h) whose KKT conditions are the cable
//      conditions (target met, or tension at a bound with the cable slack / overloaded);
//   5. correction x = x_free + Y (lambda - lambda_k) (Eq. 9); for dynamics v += dx / h.
// Quasi-static bodies repeat 1-5 as Newton iterations on the coupled problem
// f_ext + f(x) + H(x)^T lambda = 0 with the actuator conditions until the correction is below
// `tolerance`, so each sample ends at the exact nonlinear equilibrium; their W includes the
// cables' geometric stiffness (lambda d2L/dx2, by Woodbury). The corotational tangent leaves out
// the derivative of the rotations, so Newton converges linearly at large rotations and can
// overshoot: a line search on the residual norm of the coupled problem shortens the step, and a
// sample where Newton still does not converge is walked in pieces of adaptive size
// (continuationPieces, CoupledNewton.h); newtonRefactorEvery = k > 1
// refactors the tangent every k iterations only (modified Newton). Dynamic bodies take one linearized
// implicit step (as SOFA does) and their W excludes it, as SoftRobots' does; sub-stepped ones
// (EulerImplicitSolver substeps > 1) repeat 1-5 on every substep with the sample's commands. lambda is kept in the
// Simbody State (so a copied State restores it). Results: ConstraintSpace.
// Factor reuse (fast mode, dynamic bodies with one linearized step per sample): with
// refactorEvery = k > 1 the operator A is factored at most every k samples (and whenever a node
// moved more than refactorDisplacement since the last factorization); in between, the free motion
// and Y = A^-1 H_a^T use the factor held, so W is that of A at the last refresh with the rows of
// the current sample (the paper's assumption: W constant between samples). complianceTolerance
// chooses the refreshes from the drift of W_ea itself: at each factorization the held point
// compliance and the new one (or, with heldCompliance=solve, two solves at the rows of x_k) give
// the relative change of W_ea at that sample's rows, which,
// divided by the largest change of an element's deformation gradient since the held factor
// (rotations and strains: what A depends on), is the drift rate; the next factorization comes
// when rate x change would reach 0.8 x the tolerance (the change allowed at most doubling from one
// factor to the next). Measured against the exact W_ea (checkCompliance) in docs/constraints.md.
// Actuators and effectors are found in this node and the nodes below it.
// The run (ConstraintSolver.cpp) orchestrates three pieces: ConstraintStep.h (rows, W and the
// actuation bound to this solver's cables and effectors; the equations in fem/Compliance.h and
// fem/Actuation.h), CoupledNewton.h (the quasi-static sample) and FactorReuse.h (the dynamic sample
// with one linearized step, exact or on a held factor); sub-stepped dynamic bodies are solved in
// ConstraintSolver.cpp itself.
#include "constraint/ConstraintSpace.h"
#include "core/Component.h"
#include "core/Sample.h"
#include "solver/SoftBodyStepper.h"

#include <memory>

namespace soro {

template <class T>
class DiscreteState;
class MechanicalObject;
class SoftBodySolver;

// The part of the constraint state that lives in the Simbody State.
struct ConstraintState {
    Eigen::VectorXd lambda;   // mN
    Eigen::VectorXd deltaA;   // mm, at the last sample (for maxDispVariation)
};
std::ostream& operator<<(std::ostream& out, const ConstraintState& s);

class ConstraintSolver : public Component, public SoftBodyDriver {
public:
    Attr<int> maxIterations{this, "maxIterations", 1000, "", "Iteration cap of the actuation QP (exact active-set; it stops far earlier)",
                            Check().atLeast(1)};
    Attr<int> newtonIterations{this, "newtonIterations", 50, "", "Quasi-static bodies: most Newton iterations per sample on the coupled problem",
                               Check().atLeast(1)};
    Attr<int> newtonRefactorEvery{this, "newtonRefactorEvery", 1, "",
                                  "Quasi-static bodies: refactor the tangent at every this many Newton iterations of a sample (1: "
                                  "every one, full Newton); in between, the held factor (modified Newton: cheaper iterations; W "
                                  "then uses the tangent of the sample's first iteration)",
                                  Check().atLeast(1)};
    Attr<int> continuationPieces{this, "continuationPieces", 32, "",
                                 "Quasi-static bodies: when Newton does not converge on a sample's commands, walk the commands "
                                 "from the start of the sample to them in pieces (adaptive continuation: a piece that fails is "
                                 "retried at half its size from the last converged one, the piece after a converged one is twice as "
                                 "large; the same equilibrium), up to this many pieces tried, converged or not; 1: fail at once",
                                 Check().range(1, 4096)};
    Attr<int> refactorEvery{this, "refactorEvery", 1, "",
                            "Dynamic bodies: factor the operator A at most every this many samples (1: every sample, exact); "
                            "in between the free motion and W use the last factor",
                            Check().atLeast(1)};
    Attr<double> refactorDisplacement{this, "refactorDisplacement", 0.0, "mm",
                                      "With refactorEvery > 1: refactor as well when a node moved more than this since the "
                                      "last factorization (0: no such test)",
                                      Check().nonNegative()};
    Attr<double> complianceTolerance{this, "complianceTolerance", 0.0, "",
                                     "With refactorEvery > 1: refactor as well before the held W_ea is expected to differ from "
                                     "the exact one by more than this (relative, Frobenius): each factorization measures the "
                                     "change of W_ea it made per unit of the largest change of an element's deformation "
                                     "gradient since the last one, which sets the change allowed until the next (free with the "
                                     "point compliance, two m-column solves per factorization with heldCompliance=solve; 0: no "
                                     "such test)",
                                     Check().range(0, 1)};
    Attr<std::string> heldCompliance{this, "heldCompliance", "auto", "",
                                     "With refactorEvery > 1, how W uses the held factor: points (A^-1 on the constraint points, "
                                     "made once per factorization: one solve with 3 columns per point), solve (A^-1 H_a^T solved at "
                                     "every sample), or auto (points when 3 x points <= 4 x actuators)",
                                     Check().oneOf({"auto", "points", "solve"})};
    Attr<bool> checkCompliance{this, "checkCompliance", false, "",
                               "With refactorEvery > 1: compute the exact W_ea as well at every sample (one more factorization, "
                               "not counted in the timings) and report the relative difference (ConstraintSpace::complianceError)"};
    Attr<double> tolerance{this, "tolerance", 1e-8, "mm", "Quasi-static bodies: converged when a Newton correction moves no node more than this",
                           Check().positive()};
    Attr<std::string> stabilityCheck{this, "stabilityCheck", "end", "",
                                     "Quasi-static bodies: check that the equilibrium reached is stable (the body's tangent with the "
                                     "cables' geometric stiffness positive definite on the motions that keep the held cables' lengths; "
                                     "an unstable one is where a dynamic simulation would not stay): at the run's last sample (end: "
                                     "reported on stderr), at every sample (every: ConstraintSpace and the monitor's output; one "
                                     "factorization more per sample), or none",
                                     Check().oneOf({"end", "every", "none"})};

    void init(Scene& scene) override;
    void addToSystem(SystemBuilder& builder) override;
    std::unique_ptr<SampleTask> makeSampleTask(const RunContext& context) const override;

    const std::vector<const Actuator*>& getActuators() const { return actuators_; }
    const std::vector<const PositionEffector*>& getEffectors() const { return effectors_; }
    // Rows of delta_e: the effectors' rows (3 per point, or their used directions) in order.
    int getEffectorRowCount() const;
    const SoftBodySolver& getSolver() const { return *solver_; }
    // heldCompliance, parsed at init.
    enum class HeldCompliance { Auto, Points, Solve };
    HeldCompliance getHeldCompliance() const { return heldCompliance_; }
    enum class StabilityCheck { End, Every, None };
    StabilityCheck getStabilityCheck() const { return stabilityCheck_; }
    const ConstraintState& getState(const SimTK::State& state) const;
    ConstraintState& updState(SimTK::State& state) const;

private:
    const SoftBodySolver* solver_ = nullptr;
    std::vector<const Actuator*> actuators_;
    std::vector<const PositionEffector*> effectors_;
    const DiscreteState<ConstraintState>* variable_ = nullptr;
    HeldCompliance heldCompliance_ = HeldCompliance::Auto;
    StabilityCheck stabilityCheck_ = StabilityCheck::End;
};

// The per-run side: computes and holds the ConstraintSpace; controllers set commands on it.
class ConstraintSolverTask : public SampleTask {
public:
    virtual const ConstraintSpace& getConstraintSpace() const = 0;
    // The same, shared: the reader's copy-free view of it, which the task never changes (the next
    // sample writes into a new space while one is shared) and which outlives the task.
    virtual std::shared_ptr<const ConstraintSpace> shareConstraintSpace() const = 0;
    // The command of actuator i for the next samples (until changed).
    virtual void setCommand(int actuator, const ActuatorCommand& command) = 0;
    // A nodal load f (3n, mN, the body's DOFs) added to the solver's f_ext from the next sample on
    // (until changed), for loads that vary during a run (control/RigidBallDisturbance.h). Zero
    // at the start of a run.
    virtual void setExternalLoad(const Eigen::VectorXd& f) = 0;
    // Point masses moving with points of the body (fem::PointMass), added to the body's inertia
    // from the next sample on (a held factor is refreshed). Throws std::runtime_error naming the
    // solver when its body is quasi-static or a mass is invalid.
    virtual void setPointMasses(const std::vector<fem::PointMass>& masses) = 0;
    // true: from the next sample on (until set false) the solver leaves its body and constraint
    // space as they are: a quasi-static observer sampled at a controller's period, longer than
    // the scene's dt (control/Controller.h). Commands set meanwhile wait for the next solve.
    virtual void setHold(bool hold) = 0;

    // A model that corrects itself (control/AdaptiveObserver.h), quasi-static bodies only (others
    // throw std::runtime_error naming the solver): from the next sample on, the stiffness of one
    // of the body's force fields times `scale` (E -> scale E), and a constant load on the effector
    // rows (e, mN; ConstraintStep::setEffectorLoad).
    virtual void setStiffnessScale(const fem::ForceField& field, double scale) = 0;
    virtual void setEffectorLoad(const Eigen::VectorXd& rows) = 0;
    // d delta_e / d theta at the equilibrium of the last sample (ConstraintStep::calcSensitivity,
    // with the last factor held): one column per field in `fields` (d/d scale, mm), then, with
    // effectorLoads, one per effector row's load (mm/mN). e x (fields + e).
    virtual Eigen::MatrixXd calcParameterSensitivity(const std::vector<const fem::ForceField*>& fields, bool effectorLoads) = 0;
};

}  // namespace soro
