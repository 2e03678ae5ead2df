#include "fem/StaticNewton.h"

#include "fem/TetForceField.h"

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
    if (settings_.maxIterations < 1 || settings_.loadSteps < 1)
        throw std::invalid_argument("StaticNewton: maxIterations and loadSteps must be >= 1");
}

double StaticNewton::calcPotential(const Eigen::VectorXd& x, const Eigen::VectorXd& fext) const {
    return model_.calcStrainEnergy(x) - fext.dot(x);
}

void StaticNewton::factor(const Eigen::VectorXd& x, int iteration, const NewtonReport& report) {
    try {
        model_.assembleStiffness(x, 1.0, K_);
        try {
            solver_.factorize(K_);
        } catch (const NotPositiveDefiniteError&) {
            // The exact tangent is indefinite here (e.g. corotational elements under strong
            // compression): Newton goes on with the force fields' positive approximations.
            ++positiveTangentFactorizations_;
            model_.assembleStiffness(x, 1.0, K_, true);
            solver_.factorize(K_);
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

NewtonReport StaticNewton::solve(Eigen::VectorXd& x, const Eigen::VectorXd& externalForce) {
    NewtonReport report;
    try {
        return solveFrom(x, externalForce, report);
    } catch (const InvertedElementError& e) {
        throw NewtonError(std::string("Newton iteration ") + std::to_string(report.iterations) + ": " + e.what() +
                              " (residual history, mN: " + formatResidualHistory(report.residualHistory) + ")",
                          report);
    }
}

NewtonReport StaticNewton::solveFrom(Eigen::VectorXd& x, const Eigen::VectorXd& externalForce, NewtonReport& report) {
    Eigen::VectorXd current = x;
    const int steps = settings_.loadSteps;
    const bool potential = model_.hasPotential();
    for (int step = 1; step <= steps; ++step) {
        Eigen::VectorXd fext = externalForce * (static_cast<double>(step) / steps);
        model_.zeroFixed(fext);
        // Residual scale: the load, or the internal forces of the start state, at least 1 mN.
        model_.calcInternalForce(current, r_);
        model_.zeroFixed(r_);
        const double scale = std::max({fext.norm(), r_.norm(), 1.0});
        bool converged = false;
        for (int iteration = 0; iteration <= settings_.maxIterations; ++iteration) {
            // r = f_ext + f_int(x) on the free DOFs.
            model_.calcInternalForce(current, r_);
            r_ += fext;
            model_.zeroFixed(r_);
            const double residual = r_.norm();
            report.residualHistory.push_back(residual);
            if (!std::isfinite(residual)) break;
            if (residual <= settings_.residualTolerance * scale) {
                converged = true;
                break;
            }
            // Round-off floor: near the tolerance, a Newton iteration that no longer halves the
            // residual has reached the precision of the force evaluation.
            const size_t h = report.residualHistory.size();
            if (h >= 2 && residual <= 1e3 * settings_.residualTolerance * scale && residual > 0.5 * report.residualHistory[h - 2]) {
                converged = true;
                break;
            }
            if (iteration == settings_.maxIterations) break;
            ++report.iterations;
            // Newton direction K dx = r. A full step below the correction tolerance is converged:
            // the residual is then at round-off level.
            factor(current, report.iterations, report);
            dx_ = solver_.solve(r_);
            if (dx_.lpNorm<Eigen::Infinity>() <= settings_.correctionTolerance) {
                current += dx_;
                model_.calcInternalForce(current, r_);
                r_ += fext;
                model_.zeroFixed(r_);
                report.residualHistory.push_back(r_.norm());
                converged = std::isfinite(r_.norm());
                break;
            }
            // Backtracking on the total potential. Where the forces have no potential
            // (SoftBodyModel::hasPotential() false: SOFA's corotational "large") Pi is no merit
            // function and the step is taken in full, as SOFA does.
            double alpha = 1.0;
            if (settings_.lineSearch && potential) {
                const double pi0 = calcPotential(current, fext);
                const double slope = r_.dot(dx_);
                for (int halving = 0; halving < 10; ++halving) {
                    trial_ = current + alpha * dx_;
                    double pi = calcPotential(trial_, fext);
                    if (std::isfinite(pi) && pi <= pi0 - 1e-4 * alpha * slope) break;
                    alpha *= 0.5;
                }
            }
            current += alpha * dx_;
        }
        if (!converged) {
            std::string where = steps > 1 ? " in load step " + std::to_string(step) + "/" + std::to_string(steps) : "";
            throw NewtonError("Newton did not converge" + where + " after " + std::to_string(report.iterations) +
                                  " iterations (residual history, mN: " + formatResidualHistory(report.residualHistory) + ")",
                              report);
        }
    }
    x = current;
    return report;
}

}  // namespace soro::fem
