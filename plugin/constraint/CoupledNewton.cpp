#include "constraint/CoupledNewton.h"

#include "fem/Continuation.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace soro {

namespace {

// Armijo's sufficient decrease, and the step sizes tried (1, 1/2, ..., 1/512).
constexpr double kArmijo = 1e-4;
constexpr int kTrials = 10;

// A Newton solve that did not converge (solveWithContinuation words the message).
struct NotConverged {};

std::string formatList(const std::vector<double>& values) {
    std::string text;
    for (double h : values) text += (text.empty() ? "" : ", ") + formatValue(h);
    return text;
}

}  // namespace

void CoupledNewton::solveWithContinuation(Eigen::VectorXd& x, Eigen::VectorXd& lambda, const Eigen::VectorXd& deltaAPrev,
                                          const SampleInfo& sample) {
    const ConstraintSolver& component = step_.getComponent();
    std::vector<ActuatorCommand>& commands = step_.updCommands();
    const std::vector<ActuatorCommand> finalCommands = commands;
    const std::vector<fem::ActuatorLimits>& limits = step_.getLimits();
    const Eigen::VectorXd lambdaStart = lambda;
    fem::ContinuationSettings settings;
    settings.maxPieces = component.continuationPieces.get();
    fem::AdaptiveContinuation continuation(settings);
    Eigen::VectorXd xConverged = x, lambdaConverged = lambda;
    // The loads are walked with the commands: piece t solves with f_ext - (1 - t) r_0, r_0 the
    // residual at (x_k, lambda_k), so that t = 0 is the start state's own equilibrium (a sample
    // that starts from rest under the whole gravity load, as the first one, is walked to it too).
    loadOffset_.resize(0);
    Eigen::VectorXd startResidual;
    calcResidual(x, lambda, startResidual);
    std::vector<double> history;
    std::string indefinite;  // the last piece failed with W_aa indefinite at an iterate: its message
    while (!continuation.isDone()) {
        if (continuation.isExhausted()) {
            commands = finalCommands;
            x = xConverged;
            lambda = lambdaConverged;
            if (!indefinite.empty()) throw StepFailure(indefinite);
            char pieces[200] = "";
            if (continuation.getPiecesTried() > 1)
                std::snprintf(pieces, sizeof pieces, ", also in pieces: the commands reached %.4g %% of the way after %d pieces (%d converged, %d failed, the smallest %.3g of the way)",
                              100.0 * continuation.getFraction(), continuation.getPiecesTried(), continuation.getPiecesTaken(),
                              continuation.getPiecesRejected(), continuation.getSmallestPieceTried());
            throw StepFailure(component.describe() + ": the constrained Newton iterations did not converge at sample " +
                              std::to_string(sample.index) + pieces + " (corrections" +
                              (continuation.getPiecesTried() > 1 ? " of the last piece" : "") + ", mm: " + formatList(history) + ")");
        }
        // The commands of this piece, interpolated from the state at x_k (the last piece keeps the
        // commands themselves: their clamping is reported as usual).
        const double s = continuation.getNextFraction();
        for (size_t i = 0; i < finalCommands.size(); ++i) {
            const ActuatorCommand& c = finalCommands[i];
            const Eigen::Index k = static_cast<Eigen::Index>(i);
            if (c.kind == ActuatorCommand::Kind::Displacement) {
                const double target = fem::clampDisplacementTarget(c.value, limits[i], deltaAPrev[k]);
                commands[i].value = s == 1.0 ? c.value : deltaAPrev[k] + s * (target - deltaAPrev[k]);
            } else if (c.kind == ActuatorCommand::Kind::Force) {
                commands[i].value = s == 1.0 ? c.value : lambdaStart[k] + s * (c.value - lambdaStart[k]);
            }
        }
        loadOffset_ = -(1.0 - s) * startResidual;
        // Newton from the last converged piece.
        x = xConverged;
        lambda = lambdaConverged;
        try {
            history.clear();
            solveCoupled(x, lambda, deltaAPrev, history);
            continuation.accept();
            xConverged = x;
            lambdaConverged = lambda;
        } catch (const NotConverged&) {
            indefinite.clear();
            continuation.reject();
        } catch (const StepFailure& failure) {
            indefinite = failure.what();
            continuation.reject();
        }
    }
    commands = finalCommands;
    loadOffset_.resize(0);
}

void CoupledNewton::calcResidual(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, Eigen::VectorXd& r) const {
    PhaseTimer timer(step_.updSpace().timing.freeMotion);
    Eigen::VectorXd load = step_.calcExternalForce();
    if (loadOffset_.size()) load += loadOffset_;
    if (step_.getActuatorCount() > 0) load += step_.calcActuatorRows(x).transpose() * lambda;
    stepper_.calcResidual(x, load, r);
}

double CoupledNewton::calcMerit(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, const Eigen::VectorXd& r,
                                const Eigen::VectorXd& deltaAPrev, double w) const {
    // The actuator conditions at (x, lambda), in mm.
    const std::vector<ActuatorCommand>& commands = step_.updCommands();
    const std::vector<fem::ActuatorLimits>& limits = step_.getLimits();
    double conditions = 0;
    Eigen::VectorXd deltaA;
    for (size_t i = 0; i < commands.size(); ++i) {
        if (commands[i].kind != ActuatorCommand::Kind::Displacement) continue;
        if (!deltaA.size()) deltaA = step_.calcShortening(x);
        const Eigen::Index k = static_cast<Eigen::Index>(i);
        const double error = deltaA[k] - fem::clampDisplacementTarget(commands[i].value, limits[i], deltaAPrev[k]);
        double c = std::abs(error);
        if (lambda[k] <= limits[i].minForce) c = std::max(0.0, -error);
        else if (lambda[k] >= limits[i].maxForce) c = std::max(0.0, error);
        conditions += c * c;
    }
    return std::sqrt(r.squaredNorm() + (w > 0 ? conditions / (w * w) : 0.0));
}

void CoupledNewton::solveCoupled(Eigen::VectorXd& x, Eigen::VectorXd& lambda, const Eigen::VectorXd& deltaAPrev, std::vector<double>& history) {
    const ConstraintSolver& component = step_.getComponent();
    ConstraintSpace& space = step_.updSpace();
    const int m = step_.getActuatorCount();
    Eigen::VectorXd r, z, rTrial;
    bool haveResidual = false;  // r is the residual at (x, lambda) (from the line search)
    for (int iteration = 1; iteration <= component.newtonIterations.get(); ++iteration) {
        // The force residual with the tensions held.
        if (!haveResidual) calcResidual(x, lambda, r);
        haveResidual = false;
        // The linearization at x (refactored every newtonRefactorEvery iterations) and the tensions.
        const bool refactor = (iteration - 1) % component.newtonRefactorEvery.get() == 0;
        Eigen::MatrixXd Y = step_.linearize(stepper_, x, &r, &z, &lambda, refactor);
        Eigen::VectorXd lambdaNew = lambda;
        if (m > 0) {
            PhaseTimer timer(space.timing.actuation);
            lambdaNew = step_.solveTensions(lambda, deltaAPrev);
        }
        const Eigen::VectorXd dLambda = lambdaNew - lambda;
        const Eigen::VectorXd dx = z + Y * dLambda;
        const double correction = dx.lpNorm<Eigen::Infinity>();
        ++space.newtonIterations;
        // A correction larger than the previous one (the approximate corotational tangent
        // overshooting: corrections alternating instead of shrinking): the line search on the
        // merit of the coupled problem chooses the step; otherwise the full step.
        double a = 1;
        if (std::isfinite(correction) && !history.empty() && correction > history.back() && correction > component.tolerance.get()) {
            const double w = m > 0 ? space.Waa.diagonal().maxCoeff() : 0.0;
            const double merit = calcMerit(x, lambda, r, deltaAPrev, w);
            bool accepted = false;
            for (int trial = 0; trial < kTrials && !accepted; ++trial, a *= 0.5) {
                calcResidual(x + a * dx, lambda + a * dLambda, rTrial);
                accepted = calcMerit(x + a * dx, lambda + a * dLambda, rTrial, deltaAPrev, w) <= (1 - kArmijo * a) * merit;
                if (accepted) break;
            }
            // The residual of the accepted point is the next iteration's; none decreased the merit
            // (round-off, or no descent along an approximate tangent): half the step.
            if (accepted) {
                r.swap(rTrial);
                haveResidual = true;
            } else {
                a = 0.5;
            }
        }
        x += a * dx;
        lambda += a * dLambda;
        history.push_back(a * correction);
        if (!std::isfinite(history.back())) break;
        // Diverging (corrections 100x the first): stop early and report it.
        if (history.size() > 1 && history.back() > 100 * history.front()) break;
        if (a >= 0.5 && history.back() <= component.tolerance.get()) return;
    }
    throw NotConverged{};
}

}  // namespace soro
