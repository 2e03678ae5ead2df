#include "fem/Continuation.h"

#include "fem/Gmres.h"
#include "fem/StaticNewton.h"
#include "fem/TetForceField.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace soro::fem {

namespace {
// A t this close to 1 is 1 (sums of pieces such as 1/10 do not add up to 1 exactly).
constexpr double kEndSlack = 1e-12;
// Armijo's sufficient decrease, and the number of step sizes tried (1, 1/2, ..., 1/512).
constexpr double kArmijo = 1e-4;
constexpr int kTrials = 10;
// Round-off of a potential summed from terms of total size `magnitude`.
constexpr double kPotentialRoundoff = 1e3 * std::numeric_limits<double>::epsilon();
// The round-off floor: within this factor of the tolerance, a residual that no longer halves is converged.
constexpr double kFloorFactor = 1e3;
// The inexact Newton directions: ||G - J dx|| <= kForcing ||G|| (or a tenth of the tolerance).
constexpr double kForcing = 1e-3;

// dx solving J_exact dx = G by GMRES from the tangent's solution dx (see the header); false (dx
// unchanged) when the system has no exact product. products: the products taken.
bool refineOnExactJacobian(NewtonSystem& system, const Eigen::VectorXd& x, const Eigen::VectorXd& G, double tolerance, Eigen::VectorXd& dx,
                           int& products) {
    // J dx, which also tells whether the system has the product; then J d = G - J dx from d = 0
    // (GMRES takes no product for that start) and dx + d.
    Eigen::VectorXd Jdx;
    if (!system.applyJacobian(x, dx, Jdx)) return false;
    const LinearOperator jacobian = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) { system.applyJacobian(x, v, out); };
    const LinearOperator tangent = [&](const Eigen::VectorXd& in, Eigen::VectorXd& out) { system.solveTangent(in, out); };
    const Eigen::VectorXd miss = G - Jdx;
    const double norm = G.norm(), missNorm = miss.norm();
    // ||G - J (dx + d)|| <= max(kForcing ||G||, tolerance / 10)
    GmresSettings settings;
    settings.tolerance = missNorm > 0 ? std::max(kForcing * norm, 0.1 * tolerance) / missNorm : 0.0;
    Eigen::VectorXd d;
    const GmresResult result = solveGmres(jacobian, tangent, miss, d, settings);
    products += result.products + 1;
    // Not converged within its budget: still the better direction where the residual is below ||G||.
    if (result.converged || result.relativeResidual * missNorm < norm) dx += d;
    return true;
}
}  // namespace

AdaptiveContinuation::AdaptiveContinuation(ContinuationSettings settings) : settings_(settings) {
    if (settings_.firstPieces < 1 || settings_.maxPieces < 1 || !(settings_.minPiece > 0 && settings_.minPiece <= 1))
        throw std::invalid_argument("AdaptiveContinuation: firstPieces and maxPieces must be >= 1 and minPiece in (0, 1]");
    piece_ = 1.0 / settings_.firstPieces;
    smallestTried_ = piece_;
}

double AdaptiveContinuation::getNextFraction() const {
    const double next = fraction_ + piece_;
    return next >= 1.0 - kEndSlack ? 1.0 : next;
}

bool AdaptiveContinuation::isExhausted() const {
    return !isDone() && (getPiecesTried() >= settings_.maxPieces || piece_ < settings_.minPiece);
}

void AdaptiveContinuation::accept() {
    smallestTried_ = std::min(smallestTried_, getNextFraction() - fraction_);
    fraction_ = getNextFraction();
    ++taken_;
    // Twice as large, never past the end.
    piece_ = std::min(2.0 * piece_, 1.0 - fraction_);
}

void AdaptiveContinuation::reject() {
    smallestTried_ = std::min(smallestTried_, getNextFraction() - fraction_);
    ++rejected_;
    piece_ *= 0.5;
}

std::string AdaptiveContinuation::describe() const {
    char buffer[200];
    std::snprintf(buffer, sizeof buffer, "the load reached %.4g %% (t = %.6g) after %d pieces (%d converged, %d failed, the smallest %.3g of the way)",
                  100.0 * fraction_, fraction_, getPiecesTried(), taken_, rejected_, smallestTried_);
    return buffer;
}

NewtonIterationResult iterateNewton(NewtonSystem& system, Eigen::VectorXd& x, const NewtonIterationSettings& settings) {
    NewtonIterationResult result;
    Eigen::VectorXd G, dx, trial, trialG, simplified;
    const auto fail = [&](NewtonOutcome outcome, std::string message) {
        result.outcome = outcome;
        result.message = std::move(message);
        return result;
    };
    const auto iterationText = [&] { return "Newton iteration " + std::to_string(result.iterations) + ": "; };
    try {
        system.calcResidual(x, G);
    } catch (const InvertedElementError& e) {
        return fail(NewtonOutcome::Undefined, iterationText() + e.what());
    }
    const bool potential = system.hasPotential();
    for (int iteration = 0;; ++iteration) {
        const double norm = G.norm();
        result.residualHistory.push_back(norm);
        if (!std::isfinite(norm)) return fail(NewtonOutcome::NotFinite, iterationText() + "the residual is not finite");
        // Converged, or at the round-off floor: near the tolerance, an iteration that no longer
        // halves the residual has reached the precision of the force evaluation.
        const size_t h = result.residualHistory.size();
        if (iteration >= settings.minIterations &&
            (norm <= settings.tolerance ||
             (h >= 2 && norm <= kFloorFactor * settings.tolerance && norm > 0.5 * result.residualHistory[h - 2])))
            return result;
        if (iteration == settings.maxIterations)
            return fail(NewtonOutcome::IterationsExhausted, "not converged in " + std::to_string(iteration) + " iterations");
        ++result.iterations;

        // Newton direction J dx = G.
        try {
            system.factorTangent(x, result.iterations);
        } catch (const NewtonError& e) {
            if (iteration == 0) throw;
            return fail(NewtonOutcome::TangentFailed, e.what());
        } catch (const InvertedElementError& e) {
            return fail(NewtonOutcome::Undefined, iterationText() + e.what());
        }
        system.solveTangent(G, dx);
        const double tangentCorrection = dx.norm();  // ||J_tangent^-1 G||, the monotonicity test's reference
        if (!potential && settings.krylov) refineOnExactJacobian(system, x, G, settings.tolerance, dx, result.jacobianProducts);

        // A full step below the correction tolerance is converged: the residual is then at round-off level.
        if (dx.lpNorm<Eigen::Infinity>() <= settings.correctionTolerance) {
            x += dx;
            try {
                system.calcResidual(x, G);
            } catch (const InvertedElementError& e) {
                return fail(NewtonOutcome::Undefined, iterationText() + e.what());
            }
            result.residualHistory.push_back(G.norm());
            if (!std::isfinite(G.norm())) return fail(NewtonOutcome::NotFinite, iterationText() + "the residual is not finite");
            return result;
        }

        // Without a line search: the full step.
        if (!settings.lineSearch) {
            x += dx;
            try {
                system.calcResidual(x, G);
            } catch (const InvertedElementError& e) {
                return fail(NewtonOutcome::Undefined, iterationText() + e.what());
            }
            continue;
        }

        // Backtracking: halve the step until the merit decreases enough; undefined trials are backed off.
        bool accepted = false;
        double alpha = 1.0;
        if (potential) {
            double magnitude0 = 0;
            const double phi0 = system.calcPotential(x, magnitude0);
            const double slope = G.dot(dx);  // -dPhi/da at a = 0
            for (int k = 0; k < kTrials && !accepted; ++k, alpha *= 0.5) {
                trial = x + alpha * dx;
                double magnitude = 0;
                const double phi = system.calcPotential(trial, magnitude);
                accepted = std::isfinite(phi) &&
                           phi <= phi0 - kArmijo * alpha * slope + kPotentialRoundoff * std::max(magnitude0, magnitude);
            }
            if (accepted) {
                x.swap(trial);
                try {
                    system.calcResidual(x, G);
                } catch (const InvertedElementError& e) {
                    return fail(NewtonOutcome::Undefined, iterationText() + e.what());
                }
            }
        } else {
            // Natural monotonicity (Deuflhard): the simplified Newton correction J(x_i)^-1 G(trial),
            // with the factor at hand, shrinks. Unlike ||G||, it lets a good full step through
            // whose residual grows on the way (large rotations).
            const double correction = tangentCorrection;
            for (int k = 0; k < kTrials && !accepted; ++k, alpha *= 0.5) {
                trial = x + alpha * dx;
                try {
                    system.calcResidual(trial, trialG);
                } catch (const InvertedElementError&) {
                    continue;
                }
                const double trialNorm = trialG.norm();
                if (!std::isfinite(trialNorm)) continue;
                if (trialNorm <= settings.tolerance) {
                    accepted = true;
                    break;
                }
                system.solveTangent(trialG, simplified);
                accepted = simplified.norm() <= (1.0 - 0.25 * alpha) * correction;
            }
            if (accepted) {
                x.swap(trial);
                G.swap(trialG);
            }
        }
        if (!accepted) {
            // At the round-off floor no merit can tell the steps apart: converged.
            if (iteration >= settings.minIterations && norm <= kFloorFactor * settings.tolerance) return result;
            return fail(NewtonOutcome::LineSearchFailed,
                        iterationText() + "no step along the Newton direction decreases the " +
                            (potential ? "potential" : "simplified Newton correction") + " (line search, down to 1/512 of the step)");
        }
    }
}

}  // namespace soro::fem
