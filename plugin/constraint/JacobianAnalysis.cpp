#include "constraint/JacobianAnalysis.h"

#include "constraint/ConstraintSolver.h"
#include "core/Scene.h"
#include "fem/PseudoInverse.h"

#include <Eigen/SVD>

#include <cstdio>
#include <stdexcept>

namespace soro {

// ---- The linear algebra ----

SingularValueReport analyzeSingularValues(const Eigen::MatrixXd& A, double rankTolerance) {
    SingularValueReport report;
    if (A.size() == 0) return report;
    report.singularValues = Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues();
    // Rank relative to the largest singular value; condition number from the extreme ones.
    const double cutoff = rankTolerance * report.largest();
    for (Eigen::Index i = 0; i < report.singularValues.size(); ++i)
        if (report.singularValues[i] > cutoff) ++report.rank;
    report.condition = report.smallest() > 0 ? report.largest() / report.smallest() : std::numeric_limits<double>::infinity();
    return report;
}

JacobianReport analyzeJacobian(const Eigen::MatrixXd& Wea, const Eigen::MatrixXd& Waa, double rankTolerance) {
    if (Waa.rows() != Waa.cols() || Wea.cols() != Waa.rows())
        throw std::invalid_argument("analyzeJacobian: expected W_ea (e x m) and W_aa (m x m), got " + std::to_string(Wea.rows()) + " x " +
                                    std::to_string(Wea.cols()) + " and " + std::to_string(Waa.rows()) + " x " + std::to_string(Waa.cols()));
    if (!(rankTolerance >= 0)) throw std::invalid_argument("analyzeJacobian: rankTolerance must be >= 0");
    JacobianReport report;
    report.effectorRows = static_cast<int>(Wea.rows());
    report.actuators = static_cast<int>(Wea.cols());
    report.Wea = analyzeSingularValues(Wea, rankTolerance);
    report.Waa = analyzeSingularValues(Waa, rankTolerance);

    // J = W_ea W_aa^+ (Eq. 12), W_aa^+ the pseudo-inverse dropping the same singular values.
    const Eigen::MatrixXd WaaPlus = fem::calcPseudoInverse(Waa, rankTolerance);
    report.J = Wea * WaaPlus;
    report.Jac = analyzeSingularValues(report.J, rankTolerance);
    return report;
}

// ---- Helpers shared with ConstraintMonitor ----

const ConstraintSolver& findConstraintSolver(const Component& user, const AttributeBase& link, ConstraintSolver* linked) {
    const ConstraintSolver* solver = linked;
    // Default: the ConstraintSolver of the user's node.
    if (!solver)
        for (const auto& c : user.getNode()->getComponents())
            if (auto* s = dynamic_cast<const ConstraintSolver*>(c.get())) solver = s;
    if (!solver) user.fail(link, "found no ConstraintSolver in " + user.getNode()->getPath() + " (link one with solver=\"@...\")");
    return *solver;
}

void checkConstraintSolver(const Component& user, const AttributeBase& link, const ConstraintSolver& solver) {
    if (solver.getActuators().empty() || solver.getEffectors().empty())
        user.fail(link, solver.describe() + " has " + std::to_string(solver.getActuators().size()) + " actuators and " +
                            std::to_string(solver.getEffectors().size()) + " effectors: W_ea needs at least one of each");
}

const ConstraintSolverTask& findConstraintSolverTask(const Component& user, const RunContext& context, const ConstraintSolver& solver) {
    auto* task = dynamic_cast<const ConstraintSolverTask*>(context.findTask(solver));
    if (!task) throw std::runtime_error(user.describe() + ": " + solver.describe() + " has no task in this run");
    return *task;
}

// ---- JacobianAnalysis ----

void JacobianAnalysis::init(Scene&) { solver_ = &findConstraintSolver(*this, solver, solver.get()); }

void JacobianAnalysis::addToSystem(SystemBuilder&) { checkConstraintSolver(*this, solver, *solver_); }

std::unique_ptr<SampleTask> JacobianAnalysis::makeSampleTask(const RunContext& context) const {
    return std::make_unique<JacobianAnalysisTask>(*this, context);
}

JacobianAnalysisTask::JacobianAnalysisTask(const JacobianAnalysis& component, const RunContext& context)
    : component_(component), context_(context) {}

void JacobianAnalysisTask::atSample(const SampleInfo& sample, SimTK::State&) {
    if (!solverTask_) solverTask_ = &findConstraintSolverTask(component_, context_, component_.getSolver());
    const ConstraintSpace& space = solverTask_->getConstraintSpace();

    // Analyse this sample's W_ea, W_aa.
    last_.sample = sample.index;
    last_.time = sample.time;
    last_.report = analyzeJacobian(space.Wea, space.Waa, component_.rankTolerance.get());
    const SingularValueReport& wea = last_.report.Wea;
    last_.nearSingular = wea.smallest() < component_.threshold.get();

    // Counters.
    ++statistics_.samples;
    if (last_.nearSingular) ++statistics_.nearSingular;
    if (wea.smallest() < statistics_.minSingularValue) {
        statistics_.minSingularValue = wea.smallest();
        statistics_.minSample = sample.index;
    }

    // The first near-singular sample is warned about.
    if (last_.nearSingular && !warned_ && !context_.quiet) {
        warned_ = true;
        std::fprintf(stderr,
                     "soro: warning: %s: near-singular at sample %ld (t = %.6g s): smallest singular value of W_ea %.3g mm/mN < threshold %.3g "
                     "(rank %d of %d)\n",
                     component_.describe().c_str(), sample.index, sample.time, wea.smallest(), component_.threshold.get(), wea.rank,
                     static_cast<int>(wea.singularValues.size()));
    }
}

void JacobianAnalysisTask::finish(const SampleInfo&, const SimTK::State&) {
    if (statistics_.samples == 0 || context_.quiet) return;
    // One line: samples, near-singular count, smallest singular value seen, and the paper's
    // n < 3 case (fewer actuators than effector rows) when it applies.
    const JacobianReport& r = last_.report;
    std::string deficient = r.actuators < r.effectorRows ? "; " + std::to_string(r.actuators) + " actuators for " +
                                                               std::to_string(r.effectorRows) + " effector rows: rank(W_ea) < " +
                                                               std::to_string(r.effectorRows) + " everywhere (Sec. II.B, n < 3)"
                                                         : "";
    std::fprintf(stderr,
                 "soro: %s: %ld samples analysed, %ld near-singular (threshold %.3g mm/mN), smallest singular value of W_ea %.3g mm/mN "
                 "(sample %ld)%s\n",
                 component_.describe().c_str(), statistics_.samples, statistics_.nearSingular, component_.threshold.get(),
                 statistics_.minSingularValue, statistics_.minSample, deficient.c_str());
}

}  // namespace soro
