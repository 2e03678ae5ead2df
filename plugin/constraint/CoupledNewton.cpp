#include "constraint/CoupledNewton.h"

#include <cmath>

namespace soro {

void CoupledNewton::solveWithContinuation(Eigen::VectorXd& x, Eigen::VectorXd& lambda, const Eigen::VectorXd& deltaAPrev,
                                          const SampleInfo& sample) {
    const ConstraintSolver& component = step_.getComponent();
    std::vector<ActuatorCommand>& commands = step_.updCommands();
    const Eigen::VectorXd xStart = x, lambdaStart = lambda;
    const std::vector<ActuatorCommand> finalCommands = commands;
    const std::vector<fem::ActuatorLimits>& limits = step_.getLimits();
    for (int pieces = 1;; pieces *= 2) {
        try {
            x = xStart;
            lambda = lambdaStart;
            for (int piece = 1; piece <= pieces; ++piece) {
                // The commands of this piece, interpolated from the state at x_k.
                const double s = static_cast<double>(piece) / pieces;
                for (size_t i = 0; i < finalCommands.size(); ++i) {
                    const ActuatorCommand& c = finalCommands[i];
                    const Eigen::Index k = static_cast<Eigen::Index>(i);
                    if (c.kind == ActuatorCommand::Kind::Displacement) {
                        const double target = fem::clampDisplacementTarget(c.value, limits[i], deltaAPrev[k]);
                        // The last piece keeps the command itself (its clamping is reported as usual).
                        commands[i].value = piece == pieces ? c.value : deltaAPrev[k] + s * (target - deltaAPrev[k]);
                    } else if (c.kind == ActuatorCommand::Kind::Force) {
                        commands[i].value = piece == pieces ? c.value : lambdaStart[k] + s * (c.value - lambdaStart[k]);
                    }
                }
                solveCoupled(x, lambda, deltaAPrev, sample);
            }
            commands = finalCommands;
            return;
        } catch (const StepFailure&) {
            commands = finalCommands;
            if (pieces >= (1 << component.newtonSubdivisions.get())) throw;
        }
    }
}

void CoupledNewton::solveCoupled(Eigen::VectorXd& x, Eigen::VectorXd& lambda, const Eigen::VectorXd& deltaAPrev, const SampleInfo& sample) {
    const ConstraintSolver& component = step_.getComponent();
    ConstraintSpace& space = step_.updSpace();
    const int m = step_.getActuatorCount();
    const Eigen::VectorXd& fext = step_.calcExternalForce();
    std::vector<double> history;
    Eigen::VectorXd r, z;
    for (int iteration = 1; iteration <= component.newtonIterations.get(); ++iteration) {
        // The force residual with the tensions held.
        {
            PhaseTimer timer(space.timing.freeMotion);
            Eigen::VectorXd load = fext;
            if (m > 0) load += step_.calcActuatorRows(x).transpose() * lambda;
            stepper_.calcResidual(x, load, r);
        }
        // The linearization at x (refactored every newtonRefactorEvery iterations) and the tensions.
        const bool refactor = (iteration - 1) % component.newtonRefactorEvery.get() == 0;
        Eigen::MatrixXd Y = step_.linearize(stepper_, x, &r, &z, &lambda, refactor);
        Eigen::VectorXd lambdaNew = lambda;
        if (m > 0) {
            PhaseTimer timer(space.timing.actuation);
            lambdaNew = step_.solveTensions(lambda, deltaAPrev);
        }
        Eigen::VectorXd dx = z + Y * (lambdaNew - lambda);
        // Damping: a correction larger than the previous one (the approximate corotational
        // tangent overshooting: corrections alternating instead of shrinking) is halved, the
        // tension change with it.
        double stepLength = 1.0;
        if (!history.empty() && dx.lpNorm<Eigen::Infinity>() > history.back()) stepLength = 0.5;
        x += stepLength * dx;
        lambda += stepLength * (lambdaNew - lambda);
        dx *= stepLength;
        ++space.newtonIterations;
        history.push_back(dx.lpNorm<Eigen::Infinity>());
        if (!std::isfinite(history.back())) break;
        // Diverging (corrections 100x the first): stop early and report it.
        if (history.size() > 1 && history.back() > 100 * history.front()) break;
        if (history.back() <= component.tolerance.get()) return;
    }
    std::string text;
    for (double h : history) text += (text.empty() ? "" : ", ") + formatValue(h);
    throw StepFailure(component.describe() + ": the constrained Newton iterations did not converge at sample " +
                      std::to_string(sample.index) +
                      (component.newtonSubdivisions.get() > 0 ? ", also in " + std::to_string(1 << component.newtonSubdivisions.get()) + " pieces"
                                                              : std::string()) +
                      " (corrections, mm: " + text + ")");
}

}  // namespace soro
