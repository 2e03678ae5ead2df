#pragma once
// The pieces of a ConstraintSolver sample that its regimes share (ConstraintSolver.h): the rows
// and values of its actuators and effectors at body positions x, the linearization (rows H_a and
// H_e, the operator's factor, Y = A^-1 H_a^T, W_aa, W_ea and delta_free into the ConstraintSpace;
// fem/Compliance.h) and the actuation (lambda from the commands by the box QP; fem/Actuation.h).
// The numerics are in fem/; this class binds them to the scene's cables and effectors, keeps the
// run's commands and the ConstraintSpace, times the phases and words the errors. Per run.
#include "constraint/ConstraintSolver.h"
#include "core/CopyOnWrite.h"
#include "fem/Actuation.h"
#include "fem/Compliance.h"

#include <chrono>
#include <memory>
#include <stdexcept>

namespace soro {

using Clock = std::chrono::steady_clock;
inline double msSince(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

// Adds the wall time of its scope to a counter (ms).
class PhaseTimer {
public:
    explicit PhaseTimer(double& counter) : counter_(counter), start_(Clock::now()) {}
    ~PhaseTimer() { counter_ += msSince(start_); }

private:
    double& counter_;
    Clock::time_point start_;
};

// A failure that smaller steps may avoid: Newton not converging on a quasi-static sample, or
// W_aa not positive definite at an iterate (the continuation retries those; a singular W_aa,
// dependent cables, is not retried: no step size changes it).
struct StepFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class ConstraintStep {
public:
    explicit ConstraintStep(const ConstraintSolver& component);

    const ConstraintSolver& getComponent() const { return component_; }
    int getActuatorCount() const { return static_cast<int>(commands_.size()); }
    // The space of this sample, to write into; a space shared with a reader (shareSpace()) is left
    // as it is and the writes go to a copy (core/CopyOnWrite.h).
    ConstraintSpace& updSpace() { return updUnshared(space_); }
    const ConstraintSpace& getSpace() const { return *space_; }
    // The space as it is now, kept alive (and unchanged) for as long as the reader holds it.
    std::shared_ptr<const ConstraintSpace> shareSpace() const { return space_; }
    // The actuators' commands of the sample (controllers set them; the continuation scales them).
    std::vector<ActuatorCommand>& updCommands() { return commands_; }
    const std::vector<fem::ActuatorLimits>& getLimits() const { return limits_; }
    // The sample being solved (for messages).
    void setSampleIndex(long index) { sampleIndex_ = index; }

    // f_ext of the solver (gravity, constant loads) plus the run's external load, if any.
    Eigen::VectorXd calcExternalForce() const;
    void setExternalLoad(const Eigen::VectorXd& f);
    // A constant load on the effector rows (e, mN; a force along each row's direction on its
    // point), added to f_ext as H_e(x)^T f from the next sample on (an adaptive observer's
    // estimate of an unmodelled weight: control/AdaptiveObserver.h).
    void setEffectorLoad(const Eigen::VectorXd& rows, const Eigen::VectorXd& x);
    // Throws std::invalid_argument unless rows has one value per effector row.
    void checkEffectorLoadRows(const Eigen::VectorXd& rows) const;

    // The actuators whose length is held at tensions lambda: a displacement target with the
    // tension strictly inside its bounds (the others' tension is fixed: a force, or a bound).
    std::vector<Eigen::Index> findHeldActuators(const Eigen::VectorXd& lambda) const;

    // The sensitivity of the effector rows to model parameters at the equilibrium (x, lambda),
    // the columns of B (3n x p) being the parameters' generalized forces dr/dtheta (r = f_ext +
    // f(x) + H_a^T lambda): with the factor of K held (the last one of the sample), the cables'
    // geometric stiffness by Woodbury, the lengths of the held cables (a displacement target met
    // with the tension inside its bounds, as a servo holds them) fixed and the other tensions fixed,
    //   U = K^-1 B,  dlambda_H = -W_HH^-1 H_H U,  d delta_e / d theta = H_e U + W_eH dlambda_H
    // (one solve per parameter). Returns e x p (mm per unit of each parameter).
    Eigen::MatrixXd calcSensitivity(fem::CholmodSolver& factor, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda,
                                    const Eigen::MatrixXd& B) const;

    // Rows and values at body positions x (3n): H_a (m x 3n), H_e (e x 3n), delta_a = L0 - L(x)
    // (m, mm), delta_e (e, mm), cable lengths (m, mm); the goals of the effector rows (e, mm).
    Eigen::MatrixXd calcActuatorRows(const Eigen::VectorXd& x) const;
    Eigen::MatrixXd calcEffectorRows(const Eigen::VectorXd& x) const;
    Eigen::VectorXd calcShortening(const Eigen::VectorXd& x) const;
    Eigen::VectorXd calcEffectorValues(const Eigen::VectorXd& x) const;
    Eigen::VectorXd calcCableLengths(const Eigen::VectorXd& x) const;
    Eigen::VectorXd getEffectorGoals() const;
    // The actuators' stiffness -lambda d2 delta_a/dx2 at lambda in factored form, J (stacked) and G
    // (block diagonal): all of them, or (denseOnly) those without a sparse stiffness.
    void calcGeometricStiffness(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, Eigen::MatrixXd& J, Eigen::MatrixXd& G,
                                bool denseOnly = false) const;
    // K += the sparse actuators' stiffness (Actuator::hasSparseStiffness) at x and tensions lambda,
    // into the body's pattern (its couplings hold their node pairs).
    void addSparseStiffness(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, fem::SparseAssembler& K) const;
    bool hasSparseStiffness() const { return hasSparseStiffness_; }
    // out += the sparse actuators' stiffness (Actuator::hasSparseStiffness) times u, at the x and
    // tensions of the last linearize that factored it into the operator (nothing otherwise): the
    // part of the exact Jacobian that is in the factor rather than in the Compliance's J, G.
    void addSparseStiffnessProduct(const Eigen::VectorXd& u, Eigen::VectorXd& out) const;

    // A dynamic step's load at tensions lambda held over the step, with the sparse actuators (a
    // cavity's pressure) as a load that follows the body (fem::FollowerLoad: p dV/dx at the
    // configuration the step reaches, its stiffness in the step's operator), set on the stepper,
    // and the other actuators' forces H_a(x)^T lambda at the start x: returns f_ext plus those.
    Eigen::VectorXd setUpDynamicStep(DynamicStepper& stepper, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda) const;

    // Rows, operator factor and compliance at x (Eq. 4-5) into the space: W_aa, W_ea and
    // delta_free = delta(x) + H z, z = A^-1 r the Newton correction of a residual r (none: z = 0);
    // with tensions, the cables' geometric stiffness in A. The factor is the stepper's operator at
    // x (refactor) or its last one. Returns Y = A^-1 H_a^T and the Woodbury pieces (fem::Compliance;
    // its W_aa and W_ea are moved into the space).
    fem::Compliance linearize(SoftBodyStepper& stepper, const Eigen::VectorXd& x, const Eigen::VectorXd* residual = nullptr,
                              Eigen::VectorXd* z = nullptr, const Eigen::VectorXd* tensions = nullptr, bool refactor = true);
    // lambda from the commands on the space's W_aa and delta_a_free (the box QP from lambda_prev;
    // delta_a_prev for the displacement limits); sets the space's saturation flags and the QP's
    // iterations and KKT residual. Throws std::runtime_error naming the solver (QP not converging,
    // W_aa singular on the driven cables), StepFailure when W_aa is indefinite there.
    Eigen::VectorXd solveTensions(const Eigen::VectorXd& lambdaPrev, const Eigen::VectorXd& deltaAPrev);

    // The measured results at x_{k+1} into the space: lambda, delta_a, delta_e, lengths, goals.
    void setResults(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, const SampleInfo& sample);

private:
    const ConstraintSolver& component_;
    std::vector<ActuatorCommand> commands_;
    std::vector<fem::ActuatorLimits> limits_;
    std::shared_ptr<ConstraintSpace> space_ = std::make_shared<ConstraintSpace>();
    int effectorRows_ = 0;
    long sampleIndex_ = 0;
    Eigen::VectorXd externalLoad_;  // setExternalLoad (3n, mN); empty: none
    Eigen::VectorXd effectorLoad_;  // setEffectorLoad as a nodal load H_e^T f (3n, mN); empty: none
    bool hasSparseStiffness_ = false;       // an actuator with a sparse stiffness (a cavity)
    Eigen::VectorXd sparseX_, sparseLambda_;  // where the last factor took it in (empty: not in it)
    mutable fem::NodeBlockCache sparseStiffnessSlots_;  // addSparseStiffness's slots (a workspace)
};

}  // namespace soro
