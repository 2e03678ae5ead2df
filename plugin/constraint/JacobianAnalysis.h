#pragma once
// The soft-robot Jacobian and its singularities (Sec. II.B, Eq. 12-14 of the seed paper).
//
//   J = W_ea W_aa^+   (e x m, mm/mm: effector motion per cable shortening, Eq. 12)
//
// with W_ea (e x m, mm/mN) and W_aa (m x m, mm/mN) from the ConstraintSolver (ConstraintSpace.h),
// W_aa^+ the pseudo-inverse of W_aa (its inverse when W_aa is SPD, i.e. the actuator rows H_a are
// independent). The robot is singular where rank(W_ea) = rank(J) < e (Eq. 13-14); with m < e
// actuators (the paper's n < 3 case) that rank is at most m: the effector cannot move freely in 3D
// whatever the controller. soro reports the singular values (never just a flag): a matrix has
// min(rows, cols) of them, in decreasing order; its rank is the number of singular values above
// rankTolerance * (largest singular value); its condition number is largest / smallest (infinite
// when the smallest is 0).
//
// analyzeJacobian() is the pure linear algebra (no scene, e.g. for batch sweeps at rest); the
// JacobianAnalysis component applies it at every sample and warns about near-singular samples.
#include "core/Component.h"
#include "core/Sample.h"

#include <Eigen/Core>

#include <limits>

namespace soro {

class ConstraintSolver;
class ConstraintSolverTask;

// The singular-value analysis of one matrix.
struct SingularValueReport {
    Eigen::VectorXd singularValues;  // min(rows, cols) values, decreasing (the matrix's unit)
    int rank = 0;                    // count of singular values > rankTolerance * largest
    double condition = 0;            // largest / smallest (+inf when the smallest is 0; 0 for an empty matrix)
    double smallest() const { return singularValues.size() ? singularValues[singularValues.size() - 1] : 0.0; }
    double largest() const { return singularValues.size() ? singularValues[0] : 0.0; }
};

struct JacobianReport {
    Eigen::MatrixXd J;        // W_ea W_aa^+ (e x m, mm/mm)
    SingularValueReport Wea;  // mm/mN
    SingularValueReport Waa;  // mm/mN (rank < m: the actuators are linearly dependent)
    SingularValueReport Jac;  // mm/mm
    int effectorRows = 0;     // e
    int actuators = 0;        // m
};

// Singular values, rank and condition number of A (Eigen::JacobiSVD).
SingularValueReport analyzeSingularValues(const Eigen::MatrixXd& A, double rankTolerance);

// J = W_ea W_aa^+ and the analysis of W_ea, W_aa and J. W_aa^+ is the SVD pseudo-inverse that
// drops the singular values of W_aa at or below rankTolerance * its largest (so a singular W_aa
// gives a finite J). Throws std::invalid_argument when the sizes do not match (Wea e x m, Waa m x m)
// or rankTolerance is negative.
JacobianReport analyzeJacobian(const Eigen::MatrixXd& Wea, const Eigen::MatrixXd& Waa, double rankTolerance = 1e-9);

// Helpers shared with ConstraintMonitor.
// In init(): the ConstraintSolver `link` names, or the one of the user's node; fails (SceneError
// at the user) when there is none. It is not initialised here: the node's soft-body solver
// initialises the user while the ConstraintSolver waits for that solver (a cycle).
const ConstraintSolver& findConstraintSolver(const Component& user, const AttributeBase& link, ConstraintSolver* linked);
// In addToSystem() (every component initialised): fails unless the solver has at least one
// actuator and one effector.
void checkConstraintSolver(const Component& user, const AttributeBase& link, const ConstraintSolver& solver);
// The solver's task of this run; throws std::runtime_error naming `user` when it has none.
const ConstraintSolverTask& findConstraintSolverTask(const Component& user, const RunContext& context, const ConstraintSolver& solver);

// At every sample (after the solvers and controllers, Phase::Output): analyzeJacobian on the
// ConstraintSolver's W_ea and W_aa. A sample is near-singular when the smallest singular value of
// W_ea is below `threshold`; the first one is warned about on stderr, all are counted, and the run
// ends with a one-line summary on stderr.
class JacobianAnalysis : public Component {
public:
    Link<ConstraintSolver> solver{this, "solver", "ConstraintSolver", "The ConstraintSolver analysed (default: the one of this node)"};
    Attr<double> threshold{this, "threshold", 1e-6, "mm/mN",
                           "A sample is near-singular when the smallest singular value of W_ea is below this (1e-6: 1 um of effector motion per N "
                           "of tension in the weakest direction)",
                           Check().nonNegative()};
    Attr<double> rankTolerance{this, "rankTolerance", 1e-9, "",
                               "Singular values at or below rankTolerance * the largest one do not count in the rank (and in W_aa^+)",
                               Check().range(0, 1)};

    void init(Scene& scene) override;
    void addToSystem(SystemBuilder& builder) override;
    std::unique_ptr<SampleTask> makeSampleTask(const RunContext& context) const override;
    const ConstraintSolver& getSolver() const { return *solver_; }

private:
    const ConstraintSolver* solver_ = nullptr;
};

// The analysis of one sample.
struct JacobianSample {
    long sample = -1;
    double time = 0;              // s
    bool nearSingular = false;    // Wea.smallest() < threshold
    JacobianReport report;
};

// Counters over a run.
struct JacobianStatistics {
    long samples = 0;             // samples analysed
    long nearSingular = 0;        // near-singular samples
    double minSingularValue = std::numeric_limits<double>::infinity();  // smallest singular value of W_ea seen (mm/mN)
    long minSample = -1;          // the sample where it was seen
};

class JacobianAnalysisTask final : public SampleTask {
public:
    JacobianAnalysisTask(const JacobianAnalysis& component, const RunContext& context);
    Phase getPhase() const override { return Phase::Output; }
    void atSample(const SampleInfo& sample, SimTK::State& state) override;
    void finish(const SampleInfo& lastSample, const SimTK::State& state) override;

    const JacobianSample& getLast() const { return last_; }
    long getNearSingularCount() const { return statistics_.nearSingular; }
    const JacobianStatistics& getStatistics() const { return statistics_; }

private:
    const JacobianAnalysis& component_;
    const RunContext& context_;
    const ConstraintSolverTask* solverTask_ = nullptr;  // found at the first sample
    JacobianSample last_;
    JacobianStatistics statistics_;
    bool warned_ = false;
};

}  // namespace soro
