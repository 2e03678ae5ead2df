#include "constraint/CoupledNewton.h"

#include "fem/Continuation.h"
#include "fem/Gmres.h"

#include <Eigen/LU>

#include <cmath>
#include <cstdio>
#include <limits>

namespace soro {

namespace {

// Armijo's sufficient decrease, and the step sizes tried (1, 1/2, ..., 1/512).
constexpr double kArmijo = 1e-4;
constexpr int kTrials = 10;
// Newton on the exact Jacobian once a correction shrinks by less than this factor, to this
// relative residual of the linearization.
constexpr double kLinearRate = 0.1;
constexpr double kForcing = 1e-3;

// A Newton solve that did not converge (solveWithContinuation words the message).
struct NotConverged {};

std::string formatList(const std::vector<double>& values) {
    std::string text;
    for (double h : values) text += (text.empty() ? "" : ", ") + formatValue(h);
    return text;
}

}  // namespace

// The coupled linearization at (x, lambda) for the active set of the QP's tensions lambdaNew
// (CoupledNewton.h, "Exact Jacobian"): its right-hand side -R at any (x', lambda'), its exact
// Jacobian and the approximate step as a linear map (the preconditioner).
class ExactLinearization {
public:
    ExactLinearization(const ConstraintStep& step, QuasiStaticStepper& stepper, const fem::Compliance& compliance, const Eigen::VectorXd& x,
                       const Eigen::VectorXd& lambdaNew, const Eigen::VectorXd& deltaAPrev, const std::vector<ActuatorCommand>& commands)
        : step_(step), stepper_(stepper), compliance_(compliance), x_(x), lambdaNew_(lambdaNew), Waa_(step.getSpace().Waa),
          factor_(stepper.updLastFactor()) {
        const ConstraintSpace& space = step.getSpace();
        const std::vector<fem::ActuatorLimits>& limits = step.getLimits();
        n_ = x.size();
        m_ = lambdaNew.size();
        // Targets met (free) or tensions held at lambdaNew.
        isFree_.assign(static_cast<size_t>(m_), false);
        target_ = Eigen::VectorXd::Zero(m_);
        for (Eigen::Index k = 0; k < m_; ++k) {
            const size_t i = static_cast<size_t>(k);
            if (commands[i].kind == ActuatorCommand::Kind::Displacement && lambdaNew[k] > limits[i].minForce && lambdaNew[k] < limits[i].maxForce) {
                free_.push_back(k);
                isFree_[i] = true;
                target_[k] = fem::clampDisplacementTarget(commands[i].value, limits[i], deltaAPrev[k]);
            }
        }
        w_ = m_ > 0 ? space.Waa.diagonal().maxCoeff() : 1.0;  // mm/mN: conditions / w are forces
        Ha_ = m_ > 0 ? step.calcActuatorRows(x) : Eigen::MatrixXd(0, n_);
        const Eigen::Index f = static_cast<Eigen::Index>(free_.size());
        Eigen::MatrixXd WFF(f, f);
        for (Eigen::Index a = 0; a < f; ++a)
            for (Eigen::Index b = 0; b < f; ++b) WFF(a, b) = Waa_(free_[a], free_[b]);
        if (f > 0) WFFlu_.compute(WFF);
    }
    Eigen::Index size() const { return n_ + m_; }

    // -R at (x', lambda') with r the force residual there: r, the targets' misses / w, the held
    // tensions' changes.
    Eigen::VectorXd calcRightHandSide(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, const Eigen::VectorXd& r) const {
        Eigen::VectorXd b(n_ + m_);
        b.head(n_) = r;
        const Eigen::VectorXd deltaA = m_ > 0 ? step_.calcShortening(x) : Eigen::VectorXd();
        for (Eigen::Index k = 0; k < m_; ++k)
            b[n_ + k] = isFree_[static_cast<size_t>(k)] ? (target_[k] - deltaA[k]) / w_ : lambdaNew_[k] - lambda[k];
        return b;
    }
    // The exact Jacobian at (x, lambda), rows as the right-hand side: -(df/dx) u_x + J^T G J u_x -
    // H^T u_lambda (by which r decreases), H_F u_x / w, u_lambda,B.
    void applyJacobian(const Eigen::VectorXd& u, Eigen::VectorXd& out) const {
        const Eigen::VectorXd ux = u.head(n_), ul = u.tail(m_);
        Eigen::VectorXd top;
        stepper_.calcResidualDerivative(x_, ux, top);
        top = -top;
        if (compliance_.J.rows() > 0) top += compliance_.J.transpose() * (compliance_.GJ * ux);
        step_.addSparseStiffnessProduct(ux, top);  // the cavities' stiffness, in the factor rather than in J, G
        if (m_ > 0) top -= Ha_.transpose() * ul;
        stepper_.zeroFixed(top);
        out.resize(n_ + m_);
        out.head(n_) = top;
        const Eigen::VectorXd Hu = Ha_ * ux;
        for (Eigen::Index k = 0; k < m_; ++k) out[n_ + k] = isFree_[static_cast<size_t>(k)] ? Hu[k] / w_ : ul[k];
    }
    // The approximate step for a right-hand side q: z = A^-1 q_x, the held tensions' changes, the
    // free ones from W_FF dlambda_F = w q_F - H_F z - W_FB dlambda_B, dx = z + Y dlambda.
    void applyStep(const Eigen::VectorXd& q, Eigen::VectorXd& out) const {
        const Eigen::VectorXd z = compliance_.solve(factor_, q.head(n_));
        Eigen::VectorXd dl(m_);
        for (Eigen::Index k = 0; k < m_; ++k) dl[k] = isFree_[static_cast<size_t>(k)] ? 0.0 : q[n_ + k];
        const Eigen::Index f = static_cast<Eigen::Index>(free_.size());
        if (f > 0) {
            const Eigen::VectorXd Hz = Ha_ * z, Wdl = Waa_ * dl;
            Eigen::VectorXd rhs(f);
            for (Eigen::Index a = 0; a < f; ++a) rhs[a] = w_ * q[n_ + free_[a]] - Hz[free_[a]] - Wdl[free_[a]];
            const Eigen::VectorXd dlF = WFFlu_.solve(rhs);
            for (Eigen::Index a = 0; a < f; ++a) dl[free_[a]] = dlF[a];
        }
        out.resize(n_ + m_);
        out.head(n_) = z;
        if (m_ > 0) out.head(n_) += compliance_.Y * dl;
        out.tail(m_) = dl;
    }

private:
    const ConstraintStep& step_;
    QuasiStaticStepper& stepper_;
    const fem::Compliance& compliance_;
    const Eigen::VectorXd& x_;
    const Eigen::VectorXd lambdaNew_;
    const Eigen::MatrixXd& Waa_;  // the space's, of this linearization
    fem::CholmodSolver& factor_;
    Eigen::Index n_ = 0, m_ = 0;
    std::vector<Eigen::Index> free_;
    std::vector<bool> isFree_;
    Eigen::VectorXd target_;
    double w_ = 1;
    Eigen::MatrixXd Ha_;
    Eigen::PartialPivLU<Eigen::MatrixXd> WFFlu_;
};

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
    bool exactJacobian = false;  // refine the steps on the exact Jacobian (see the header)
    for (int iteration = 1; iteration <= component.newtonIterations.get(); ++iteration) {
        // The force residual with the tensions held.
        if (!haveResidual) calcResidual(x, lambda, r);
        haveResidual = false;
        // The linearization at x (refactored every newtonRefactorEvery iterations) and the tensions.
        const bool refactor = (iteration - 1) % component.newtonRefactorEvery.get() == 0;
        const fem::Compliance compliance = step_.linearize(stepper_, x, &r, &z, &lambda, refactor);
        Eigen::VectorXd lambdaNew = lambda;
        if (m > 0) {
            PhaseTimer timer(space.timing.actuation);
            lambdaNew = step_.solveTensions(lambda, deltaAPrev);
        }
        Eigen::VectorXd dLambda = lambdaNew - lambda;
        Eigen::VectorXd dx = z + compliance.Y * dLambda;
        // The first a = 1, 1/2, ..., 1/512 whose trial (x + a dx, lambda + a dLambda) `accepts`
        // (given the trial's force residual in rTrial, which becomes the next iteration's r);
        // 1/2 when none does (round-off, or no descent along an approximate tangent).
        const auto backtrack = [&](const auto& accepts) {
            double t = 1;
            for (int trial = 0; trial < kTrials; ++trial, t *= 0.5) {
                const Eigen::VectorXd xTrial = x + t * dx, lambdaTrial = lambda + t * dLambda;
                calcResidual(xTrial, lambdaTrial, rTrial);
                if (accepts(t, xTrial, lambdaTrial)) {
                    r.swap(rTrial);
                    haveResidual = true;
                    return t;
                }
            }
            return 0.5;
        };
        // Converging linearly: the exact Jacobian from now on.
        if (!stepper_.hasPotential() && history.size() >= 2 && history.back() > kLinearRate * history[history.size() - 2]) exactJacobian = true;
        double a = 1;
        if (exactJacobian) {
            // GMRES on the exact linearization from the approximate step, then the natural
            // monotonicity test with the approximate step as the simplified correction.
            const ExactLinearization linearization(step_, stepper_, compliance, x, lambdaNew, deltaAPrev, step_.updCommands());
            const fem::LinearOperator jacobian = [&](const Eigen::VectorXd& u, Eigen::VectorXd& out) { linearization.applyJacobian(u, out); };
            const fem::LinearOperator approximate = [&](const Eigen::VectorXd& q, Eigen::VectorXd& out) { linearization.applyStep(q, out); };
            Eigen::VectorXd u(linearization.size());
            u << dx, dLambda;
            fem::GmresSettings settings;
            settings.tolerance = kForcing;
            const fem::GmresResult result = fem::solveGmres(jacobian, approximate, linearization.calcRightHandSide(x, lambda, r), u, settings);
            space.jacobianProducts += result.products;
            const double reference = dx.norm();
            if (result.converged || result.relativeResidual < 1) {
                dx = u.head(x.size());
                dLambda = u.tail(m);
            }
            Eigen::VectorXd simplified;
            a = backtrack([&](double t, const Eigen::VectorXd& xTrial, const Eigen::VectorXd& lambdaTrial) {
                linearization.applyStep(linearization.calcRightHandSide(xTrial, lambdaTrial, rTrial), simplified);
                const double size = simplified.head(x.size()).norm();
                return std::isfinite(size) && size <= (1 - 0.25 * t) * reference;
            });
        }
        const double correction = dx.lpNorm<Eigen::Infinity>();
        ++space.newtonIterations;
        // A correction larger than the previous one (the approximate corotational tangent
        // overshooting: corrections alternating instead of shrinking): the line search on the
        // merit of the coupled problem chooses the step; otherwise the full step.
        if (!exactJacobian && std::isfinite(correction) && !history.empty() && correction > history.back() && correction > component.tolerance.get()) {
            const double w = m > 0 ? space.Waa.diagonal().maxCoeff() : 0.0;
            const double merit = calcMerit(x, lambda, r, deltaAPrev, w);
            a = backtrack([&](double t, const Eigen::VectorXd& xTrial, const Eigen::VectorXd& lambdaTrial) {
                return calcMerit(xTrial, lambdaTrial, rTrial, deltaAPrev, w) <= (1 - kArmijo * t) * merit;
            });
        }
        x += a * dx;
        lambda += a * dLambda;
        history.push_back(a * correction);
        space.newtonCorrections.push_back(a * correction);
        if (!std::isfinite(history.back())) break;
        // Diverging (corrections 100x the first): stop early and report it.
        if (history.size() > 1 && history.back() > 100 * history.front()) break;
        if (a >= 0.5 && history.back() <= component.tolerance.get()) return;
    }
    throw NotConverged{};
}

}  // namespace soro
