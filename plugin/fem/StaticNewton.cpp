#include "fem/StaticNewton.h"

#include "fem/Continuation.h"
#include "fem/TetForceField.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace soro::fem {

std::string formatResidualHistory(const std::vector<double>& history) {
    std::string text;
    char buffer[32];
    for (double r : history) {
        std::snprintf(buffer, sizeof buffer, "%s%.3g", text.empty() ? "" : ", ", r);
        text += buffer;
    }
    return text;
}

StaticNewton::StaticNewton(const SoftBodyModel& model, NewtonSettings settings)
    : model_(model), settings_(settings), K_(model.makeAssembler()) {
    if (settings_.maxIterations < 1 || settings_.loadSteps < 1 || settings_.maxLoadPieces < 1)
        throw std::invalid_argument("StaticNewton: maxIterations, loadSteps and maxLoadPieces must be >= 1");
    if (!(settings_.minLoadPiece > 0 && settings_.minLoadPiece <= 1))
        throw std::invalid_argument("StaticNewton: minLoadPiece must be in (0, 1]");
}

// r(x) = f + f_int(x) under the load f of one piece; the merit Pi = W - f.x.
class StaticNewton::System : public NewtonSystem {
public:
    System(StaticNewton& newton, const Eigen::VectorXd& load, const NewtonReport& report)
        : newton_(newton), load_(load), report_(report) {}
    void calcResidual(const Eigen::VectorXd& x, Eigen::VectorXd& r) override {
        newton_.model_.calcInternalForce(x, r);
        r += load_;
        newton_.model_.zeroFixed(r);
    }
    bool hasPotential() const override { return newton_.model_.hasPotential(); }
    double calcPotential(const Eigen::VectorXd& x, double& magnitude) override {
        const double W = newton_.model_.calcStrainEnergy(x);
        magnitude = std::abs(W) + load_.cwiseAbs().dot(x.cwiseAbs());
        return W - load_.dot(x);
    }
    void factorTangent(const Eigen::VectorXd& x, int iteration) override { newton_.factor(x, iteration, report_); }
    void solveTangent(const Eigen::VectorXd& r, Eigen::VectorXd& dx) override { dx = newton_.solver_.solve(r); }
    bool applyJacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& v, Eigen::VectorXd& Jv) override {
        newton_.model_.calcForceDerivative(x, v, Jv);
        Jv = -Jv;
        newton_.model_.zeroFixed(Jv);
        return true;
    }

private:
    StaticNewton& newton_;
    const Eigen::VectorXd& load_;
    const NewtonReport& report_;
};

void StaticNewton::factor(const Eigen::VectorXd& x, int iteration, const NewtonReport& report) {
    try {
        model_.assembleNewtonStiffness(x, K_);
        try {
            solver_.factorize(K_);
        } catch (const NotPositiveDefiniteError&) {
            // The exact tangent is indefinite here (e.g. corotational elements under strong
            // compression): Newton goes on with its element-wise projection onto the positive
            // semi-definite blocks (closest to it: a good preconditioner for the exact Jacobian),
            // or, where that is singular, with the force fields' positive approximations.
            ++positiveTangentFactorizations_;
            // (Forces with a potential keep the positive approximations: their Newton and line
            // search were tuned on those; with the projection the constraint test beam converged
            // linearly.)
            bool factored = false;
            if (!model_.hasPotential()) {
                try {
                    model_.assembleNewtonStiffness(x, K_, true);
                    solver_.factorize(K_);
                    factored = true;
                } catch (const NotPositiveDefiniteError&) {
                }
            }
            if (!factored) {
                model_.assembleStiffness(x, 1.0, K_, true);
                solver_.factorize(K_);
            }
        }
    } catch (const NotPositiveDefiniteError& e) {
        // A node that no element holds has no stiffness at all: say so, it is a mesh problem.
        const int node = e.getDof() / 3;
        bool inElement = false;
        for (const Tet& t : model_.tetrahedra)
            inElement = inElement || t[0] == node || t[1] == node || t[2] == node || t[3] == node;
        const std::string hint = inElement ? "is the body held by enough fixed nodes?"
                                           : "node " + std::to_string(node) + " belongs to no tetrahedron and is not fixed: remove it "
                                             "from the mesh or fix it";
        throw NewtonError("the tangent stiffness is not positive definite at Newton iteration " + std::to_string(iteration) +
                              " (" + e.what() + "); " + hint,
                          report);
    } catch (const InvertedElementError& e) {
        throw NewtonError(std::string("Newton iteration ") + std::to_string(iteration) + ": " + e.what(), report);
    }
}

void StaticNewton::factorAt(const Eigen::VectorXd& x) { factor(x, 0, NewtonReport{}); }

bool StaticNewton::factorAt(const Eigen::VectorXd& x, const std::function<void(SparseAssembler&)>& addExtra) {
    try {
        model_.assembleNewtonStiffness(x, K_);
        addExtra(K_);
        solver_.factorize(K_);
        return true;
    } catch (const NotPositiveDefiniteError&) {
    } catch (const InvertedElementError& e) {
        throw NewtonError(std::string("Newton iteration 0: ") + e.what(), NewtonReport{});
    }
    factor(x, 0, NewtonReport{});
    return false;
}

NewtonReport StaticNewton::solve(Eigen::VectorXd& x, const Eigen::VectorXd& externalForce) {
    NewtonReport report;
    Eigen::VectorXd fext = externalForce, fstart;
    model_.zeroFixed(fext);
    // The equilibrium this solver converged to last, under the same load: converged at once.
    if (x.size() == lastSolution_.size() && x == lastSolution_ && fext == lastLoad_) {
        report.residualHistory.push_back(lastResidual_);
        report.loadFraction = 1;
        return report;
    }
    const auto remember = [&](const Eigen::VectorXd& solution) {
        lastSolution_ = solution;
        lastLoad_ = fext;
        lastResidual_ = report.residualHistory.back();
    };
    // The load that holds the start state: f_start = -f_int(x_start) on the free DOFs.
    try {
        model_.calcInternalForce(x, fstart);
    } catch (const InvertedElementError& e) {
        throw NewtonError(std::string("Newton iteration 0: ") + e.what(), report);
    }
    fstart = -fstart;
    model_.zeroFixed(fstart);

    // Already in equilibrium under f_ext: converged at iteration 0.
    const double startResidual = (fext - fstart).norm();
    report.residualHistory.push_back(startResidual);
    if (startResidual <= settings_.residualTolerance * std::max({fext.norm(), fstart.norm(), 1.0})) {
        report.loadFraction = 1;
        remember(x);
        return report;
    }
    report.residualHistory.clear();

    // Load pieces f(t) = f_start + t (f_ext - f_start), each solved from the last converged state.
    AdaptiveContinuation continuation({settings_.loadSteps, settings_.maxLoadPieces, settings_.minLoadPiece});
    Eigen::VectorXd current = x, trial, load;
    NewtonIterationResult last;
    double lastTarget = 0, startLoadNorm = fstart.norm();
    while (!continuation.isDone()) {
        if (continuation.isExhausted()) {
            char target[40];
            std::snprintf(target, sizeof target, "%.6g", lastTarget);
            throw NewtonError("Newton did not converge: " + continuation.describe() + "; the last piece, to t = " + target + ": " +
                                  last.message + " (residual history, mN: " + formatResidualHistory(last.residualHistory) + ")",
                              report);
        }
        lastTarget = continuation.getNextFraction();
        if (lastTarget >= 1.0) load = fext;
        else load = fstart + lastTarget * (fext - fstart);
        // Residual scale: the load of the piece, or the one of its start state, at least 1 mN.
        NewtonIterationSettings iteration;
        iteration.maxIterations = settings_.maxIterations;
        iteration.tolerance = settings_.residualTolerance * std::max({load.norm(), startLoadNorm, 1.0});
        iteration.correctionTolerance = settings_.correctionTolerance;
        iteration.lineSearch = settings_.lineSearch;
        trial = current;
        System system(*this, load, report);
        last = iterateNewton(system, trial, iteration);
        report.iterations += last.iterations;
        report.residualHistory.insert(report.residualHistory.end(), last.residualHistory.begin(), last.residualHistory.end());
        if (last.converged()) {
            current.swap(trial);
            startLoadNorm = load.norm();
            continuation.accept();
        } else {
            continuation.reject();
        }
        report.pieces = continuation.getPiecesTaken();
        report.rejectedPieces = continuation.getPiecesRejected();
        report.loadFraction = continuation.getFraction();
    }
    x = current;
    remember(x);
    return report;
}

}  // namespace soro::fem
