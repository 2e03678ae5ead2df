#include "fem/Actuation.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace soro::fem {

double clampDisplacementTarget(double value, const ActuatorLimits& limits, double deltaAPrev) {
    const double target = std::clamp(value, limits.minDisplacement, limits.maxDisplacement);
    return std::clamp(target, deltaAPrev - limits.maxDisplacementVariation, deltaAPrev + limits.maxDisplacementVariation);
}

ActuationProblem setUpActuation(const Eigen::MatrixXd& Waa, const Eigen::VectorXd& deltaAFree, const Eigen::VectorXd& lambdaPrev,
                                const Eigen::VectorXd& deltaAPrev, const std::vector<ActuatorCommand>& commands,
                                const std::vector<ActuatorLimits>& limits) {
    const auto m = static_cast<Eigen::Index>(commands.size());
    if (Waa.rows() != m || Waa.cols() != m || deltaAFree.size() != m || lambdaPrev.size() != m || deltaAPrev.size() != m ||
        static_cast<Eigen::Index>(limits.size()) != m)
        throw std::invalid_argument("setUpActuation: sizes do not match " + std::to_string(m) + " actuators");
    ActuationProblem p;
    p.b = Eigen::VectorXd::Zero(m);
    p.lo.resize(m);
    p.hi.resize(m);
    p.clamped.assign(static_cast<size_t>(m), false);
    p.displacement.assign(static_cast<size_t>(m), false);
    for (Eigen::Index i = 0; i < m; ++i) {
        const ActuatorLimits& l = limits[static_cast<size_t>(i)];
        const ActuatorCommand& command = commands[static_cast<size_t>(i)];
        if (command.kind == ActuatorCommand::Kind::Displacement) {
            // A target: W_aa lambda = b where the tension stays inside its bounds.
            const double target = clampDisplacementTarget(command.value, l, deltaAPrev[i]);
            p.clamped[static_cast<size_t>(i)] = target != command.value;
            p.displacement[static_cast<size_t>(i)] = true;
            p.b[i] = target - deltaAFree[i] + Waa.row(i).dot(lambdaPrev);
            p.lo[i] = l.minForce;
            p.hi[i] = l.maxForce;
        } else {
            // A force (imposed or held): a fixed component of the QP.
            const double force = command.kind == ActuatorCommand::Kind::Force ? command.value : lambdaPrev[i];
            const double clamped = std::clamp(force, l.minForce, l.maxForce);
            p.clamped[static_cast<size_t>(i)] = clamped != force;
            p.lo[i] = p.hi[i] = clamped;
        }
    }
    return p;
}

TargetDependence findDependentTargets(const Eigen::MatrixXd& Waa, const ActuationProblem& problem) {
    TargetDependence d;
    std::vector<int> driven;
    for (int i = 0; i < static_cast<int>(problem.displacement.size()); ++i)
        if (problem.displacement[static_cast<size_t>(i)] && problem.lo[i] < problem.hi[i]) driven.push_back(i);
    if (driven.empty()) return d;
    // The eigenvalues of W_aa on the driven actuators.
    const auto t = static_cast<Eigen::Index>(driven.size());
    Eigen::MatrixXd block(t, t);
    for (Eigen::Index r = 0; r < t; ++r)
        for (Eigen::Index c = 0; c < t; ++c) block(r, c) = Waa(driven[r], driven[c]);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(block);
    const Eigen::VectorXd values = eigen.eigenvalues();  // ascending
    d.smallest = values[0];
    d.largest = values.cwiseAbs().maxCoeff();
    if (values[0] > 1e-10 * d.largest) return d;
    // The actuators along the weakest mode.
    d.dependent = true;
    d.indefinite = values[0] < -1e-10 * d.largest;
    const Eigen::VectorXd mode = eigen.eigenvectors().col(0);
    for (Eigen::Index r = 0; r < t; ++r)
        if (std::abs(mode[r]) > 0.1) d.along.push_back(driven[r]);
    return d;
}

Actuation solveActuation(const Eigen::MatrixXd& Waa, const ActuationProblem& problem, const Eigen::VectorXd& lambdaPrev,
                         int maxIterations) {
    BoxQPOptions options;
    options.maxIterations = maxIterations;
    options.initialGuess = lambdaPrev;
    Actuation a;
    a.qp = solveBoxQP(Waa, problem.b, problem.lo, problem.hi, options);
    a.lambda = a.qp.lambda;
    // Saturated: a clamped command, or a target whose tension ended at a bound.
    const size_t m = problem.clamped.size();
    a.saturated.assign(m, false);
    for (size_t i = 0; i < m; ++i) {
        const bool atBound = a.qp.bounds[i] == BoxQPBound::Lower || a.qp.bounds[i] == BoxQPBound::Upper;
        a.saturated[i] = problem.clamped[i] || (problem.displacement[i] && atBound);
    }
    return a;
}

}  // namespace soro::fem
