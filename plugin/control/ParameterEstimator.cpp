#include "control/ParameterEstimator.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace soro {

ParameterEstimator::ParameterEstimator(ParameterEstimatorSettings settings) : settings_(std::move(settings)) {
    const Eigen::Index p = settings_.initial.size();
    if (p == 0) throw std::invalid_argument("parameter estimator: no parameter");
    if (settings_.uncertainty.size() != p || settings_.lower.size() != p || settings_.upper.size() != p)
        throw std::invalid_argument("parameter estimator: " + std::to_string(p) + " parameters, but the uncertainties or bounds have another size");
    if ((settings_.uncertainty.array() <= 0).any()) throw std::invalid_argument("parameter estimator: a prior uncertainty is not positive");
    if ((settings_.lower.array() > settings_.upper.array()).any())
        throw std::invalid_argument("parameter estimator: a lower bound is above its upper bound");
    if (!(settings_.forgetting > 0 && settings_.forgetting <= 1)) throw std::invalid_argument("parameter estimator: forgetting not in (0, 1]");
    if (!(settings_.maxStep > 0)) throw std::invalid_argument("parameter estimator: maxStep not positive");
    if (!(settings_.measurementNoise > 0)) throw std::invalid_argument("parameter estimator: measurement noise not positive");
    theta_ = settings_.initial.cwiseMax(settings_.lower).cwiseMin(settings_.upper);
    P_ = settings_.uncertainty.array().square().matrix().asDiagonal();
    Omega_ = Eigen::MatrixXd::Zero(p, p);
}

ParameterUpdate ParameterEstimator::update(const Eigen::VectorXd& y, const Eigen::VectorXd& predicted, const Eigen::MatrixXd& Phi) {
    const Eigen::Index p = theta_.size(), r = y.size();
    if (predicted.size() != r || Phi.rows() != r || Phi.cols() != p)
        throw std::invalid_argument("parameter estimator: " + std::to_string(r) + " measured rows, " + std::to_string(predicted.size()) +
                                    " predicted, a sensitivity of " + std::to_string(Phi.rows()) + " x " + std::to_string(Phi.cols()) +
                                    " for " + std::to_string(p) + " parameters");
    ParameterUpdate out;
    const double sigma2 = settings_.measurementNoise * settings_.measurementNoise;
    out.innovation = y - predicted;
    if (!out.innovation.allFinite() || !Phi.allFinite()) throw std::invalid_argument("parameter estimator: a measurement, prediction or sensitivity is not finite");

    // Gating on the normalized innovation.
    Eigen::MatrixXd S = Phi * P_ * Phi.transpose();
    S.diagonal().array() += sigma2;
    const Eigen::LDLT<Eigen::MatrixXd> Sfactor(S);
    Eigen::VectorXd eps = out.innovation;
    out.normalizedInnovation = std::sqrt(std::max(0.0, eps.dot(Sfactor.solve(eps))));
    const double gate = settings_.outlierGate * std::max(1.0, typicalInnovation_);
    if (out.normalizedInnovation > gate) {
        out.outlier = true;
        eps *= gate / out.normalizedInnovation;
    }
    const double used = std::min(out.normalizedInnovation, gate);
    const double lambda = settings_.forgetting;
    // d_typ: exponentially weighted over the window, a running mean while fewer samples than it were seen.
    const double weight = std::max(1 - lambda, 1.0 / static_cast<double>(++updates_));
    typicalInnovation_ = std::sqrt((1 - weight) * typicalInnovation_ * typicalInnovation_ + weight * used * used);

    // The information of the window and the directions it determines, relative to the prior.
    Omega_ = settings_.forgetting * Omega_ + Phi.transpose() * Phi / sigma2;
    const Eigen::VectorXd D = settings_.uncertainty;
    const Eigen::MatrixXd scaled = D.asDiagonal() * Omega_ * D.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (scaled + scaled.transpose()));
    std::vector<Eigen::Index> excited;
    for (Eigen::Index i = 0; i < p; ++i)
        if (eigen.eigenvalues()[i] >= settings_.minExcitation) excited.push_back(i);
    out.excitedDirections = static_cast<int>(excited.size());
    out.atBound.assign(static_cast<size_t>(p), false);

    if (!excited.empty()) {
        const Eigen::MatrixXd K = P_ * Phi.transpose() * Sfactor.solve(Eigen::MatrixXd::Identity(r, r));
        Eigen::VectorXd step = K * eps;
        if (out.excitedDirections < p) {
            Eigen::MatrixXd V(p, out.excitedDirections);
            for (size_t j = 0; j < excited.size(); ++j) V.col(static_cast<Eigen::Index>(j)) = eigen.eigenvectors().col(excited[j]);
            step = D.asDiagonal() * (V * (V.transpose() * (D.cwiseInverse().asDiagonal() * step)));
        }
        const double largest = (D.cwiseInverse().asDiagonal() * step).cwiseAbs().maxCoeff();
        if (largest > settings_.maxStep) {
            out.stepLimited = true;
            step *= settings_.maxStep / largest;
        }
        theta_ += step;
        // A parameter beyond its bound is held there, and the others take their best fit given
        // it (the conditional mean: theta_f -= P_fC P_CC^-1 (theta_C - bound_C)); P is kept, so
        // that the parameter can leave the bound when the data say so.
        std::vector<Eigen::Index> clampedSet;
        Eigen::VectorXd excess(p);
        for (Eigen::Index i = 0; i < p; ++i) {
            const double clamped = std::clamp(theta_[i], settings_.lower[i], settings_.upper[i]);
            excess[i] = theta_[i] - clamped;
            if (clamped != theta_[i]) clampedSet.push_back(i);
        }
        if (!clampedSet.empty()) {
            const Eigen::Index c = static_cast<Eigen::Index>(clampedSet.size());
            Eigen::MatrixXd Pcc(c, c), Pxc(p, c);
            Eigen::VectorXd delta(c);
            for (Eigen::Index a = 0; a < c; ++a) {
                delta[a] = excess[clampedSet[a]];
                Pxc.col(a) = P_.col(clampedSet[a]);
                for (Eigen::Index b = 0; b < c; ++b) Pcc(a, b) = P_(clampedSet[a], clampedSet[b]);
            }
            theta_ -= Pxc * Pcc.ldlt().solve(delta);  // the clamped ones land on their bounds
        }
        for (Eigen::Index i = 0; i < p; ++i) {
            const double clamped = std::clamp(theta_[i], settings_.lower[i], settings_.upper[i]);  // round-off
            out.atBound[static_cast<size_t>(i)] = clamped == settings_.lower[i] || clamped == settings_.upper[i];
            theta_[i] = clamped;
        }
        P_ = (P_ - K * Phi * P_) / lambda;
        // Capped at the prior: eigenvalues of D^-1 P D^-1 at most 1.
        const Eigen::MatrixXd relative = D.cwiseInverse().asDiagonal() * P_ * D.cwiseInverse().asDiagonal();
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> pe(0.5 * (relative + relative.transpose()));
        const Eigen::VectorXd capped = pe.eigenvalues().cwiseMax(0.0).cwiseMin(1.0);
        P_ = D.asDiagonal() * (pe.eigenvectors() * capped.asDiagonal() * pe.eigenvectors().transpose()) * D.asDiagonal();
    } else {
        for (Eigen::Index i = 0; i < p; ++i)
            out.atBound[static_cast<size_t>(i)] = theta_[i] <= settings_.lower[i] || theta_[i] >= settings_.upper[i];
    }
    out.theta = theta_;
    out.sigma = P_.diagonal().cwiseMax(0.0).cwiseSqrt();
    return out;
}

}  // namespace soro
